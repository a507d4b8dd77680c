// Profiles: the declarations' defaults are the comfort profile (one thing, not two kept in step),
// and `paper` sets the paper's planner over any parameters.
#include "ctp/leftturn/profile.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "ctp/common/params.h"

namespace ctp::leftturn {
namespace {

/// Every declared field as `path=value`, nested groups included (lists item by item).
class Values {
 public:
  template <typename T>
  void field(const T& v, const params::Spec& spec) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict) on some chains of operator+.
    std::string key = prefix_;
    key.append(spec.name);
    if constexpr (params::is_vector<T>::value) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        std::string index = "[";
        index.append(std::to_string(i)).append("]");
        add(key, index, params::value_text(v[i]));
      }
      add(key, ".size", std::to_string(v.size()));
    } else if constexpr (params::is_optional<T>::value) {
      add(key, "", v ? params::value_text(*v) : std::string("unset"));
    } else {
      add(key, "", params::value_text(v));
    }
  }
  template <typename S>
  void group(S& sub, const params::Spec& spec) {
    const std::string outer = prefix_;
    prefix_.append(spec.name).append(".");
    sub.describe(*this);
    prefix_ = outer;
  }
  template <typename S>
  void flatten(S& sub) {
    sub.describe(*this);
  }
  std::vector<std::string> out;

 private:
  void add(const std::string& key, const std::string& suffix, const std::string& value) {
    std::string line = key;
    line.append(suffix).append("=").append(value);
    out.push_back(std::move(line));
  }
  std::string prefix_;
};

template <typename S>
std::vector<std::string> values_of(S p) {
  Values v;
  p.describe(v);
  return v.out;
}

/// Parameters with every field a profile sets moved off its default (and a few it does not set).
void scramble(PlannerParams& p, intersection::PathParams& paths) {
  p.model.accelerations_mps2 = {-6, -1, 0, 3};
  p.model.jerk_mps3 = 9.0;
  p.model.emergency_brake_mps2 = 5.0;
  p.model.emergency_jerk_mps3 = 20.0;
  p.model.yaw_rate_max_rps = 2.0;
  p.model.yaw_accel_max_rps2 = 3.0;
  p.model.lateral_jerk_max_mps3 = 11.0;
  p.shield.observed_accel_max_mps2 = 7.0;
  p.shield.move_off_below_mps = 9.0;
  p.shield.keep_options_brake_mps2 = 4.0;
  p.shield.clear_region = !p.shield.clear_region;
  p.commit.road_geometry_margin_s = 1.5;
  paths.transition_m = 7.0;
  paths.road_geometry_path = !paths.road_geometry_path;
}

TEST(Profile, TheDefaultsAreTheComfortProfileFromAnyStart) {
  const PlannerParams defaults{};
  const intersection::PathParams default_paths{};
  for (const Profile from : {Profile::comfort, Profile::paper}) {
    PlannerParams p;
    intersection::PathParams paths;
    apply_profile(from, p, paths);
    apply_profile(Profile::comfort, p, paths);
    EXPECT_EQ(values_of(p), values_of(defaults)) << "from " << name_of(from);
    EXPECT_EQ(values_of(paths), values_of(default_paths)) << "from " << name_of(from);
  }
  PlannerParams p;
  intersection::PathParams paths;
  scramble(p, paths);
  apply_profile(Profile::comfort, p, paths);
  EXPECT_EQ(values_of(p), values_of(defaults));
  EXPECT_EQ(values_of(paths), values_of(default_paths));
  EXPECT_EQ(values_of(comfort_model()), values_of(ModelParams{}));
}

TEST(Profile, PaperSetsThePapersPlannerWhateverItStartsFrom) {
  PlannerParams from_defaults;
  intersection::PathParams paths_from_defaults;
  apply_profile(Profile::paper, from_defaults, paths_from_defaults);
  PlannerParams from_scrambled;
  intersection::PathParams paths_from_scrambled;
  scramble(from_scrambled, paths_from_scrambled);
  apply_profile(Profile::paper, from_scrambled, paths_from_scrambled);
  from_scrambled.model.emergency_jerk_mps3 = from_defaults.model.emergency_jerk_mps3;  // no emergency braking to shape
  EXPECT_EQ(values_of(from_scrambled), values_of(from_defaults));
  EXPECT_EQ(values_of(paths_from_scrambled), values_of(paths_from_defaults));

  // The paper's action set, applied at once, on line-arc-line paths at the ratios alone.
  const ModelParams& m = from_defaults.model;
  EXPECT_EQ(m.accelerations_mps2, (std::vector<double>{-4, -3, -2, -1, 0, 1, 2, 3, 4}));
  EXPECT_EQ(m.jerk_mps3, 0.0);
  EXPECT_EQ(m.emergency_brake_mps2, 0.0);
  EXPECT_EQ(m.yaw_rate_max_rps, 0.0);
  EXPECT_EQ(m.yaw_accel_max_rps2, 0.0);
  EXPECT_EQ(m.lateral_jerk_max_mps3, 0.0);
  EXPECT_EQ(values_of(paper_model()), values_of(m));
  EXPECT_EQ(paths_from_defaults.transition_m, 0.0);
  EXPECT_FALSE(paths_from_defaults.road_geometry_path);
  EXPECT_EQ(paths_from_defaults.candidate_ratios(), paths_from_defaults.ratios);
  EXPECT_FALSE(from_defaults.commit.road_geometry_margin_s.has_value());
  EXPECT_FALSE(from_defaults.shield.clear_region);
  EXPECT_EQ(from_defaults.shield.keep_options_brake_mps2, 0.0);
  // Nothing else moves: the paper profile differs from the defaults only in what it sets.
  PlannerParams back = from_defaults;
  intersection::PathParams back_paths = paths_from_defaults;
  apply_profile(Profile::comfort, back, back_paths);
  EXPECT_EQ(values_of(back), values_of(PlannerParams{}));
}

}  // namespace
}  // namespace ctp::leftturn
