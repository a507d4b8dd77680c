#include "ctp/interaction/onset.h"

#include <gtest/gtest.h>

#include <numbers>

#include "ctp/common/error.h"
#include "ctp/interaction/test_fixtures.h"

namespace ctp::interaction {
namespace {

using maps::testing::FourWaySpec;

TEST(Onset, FindsTheStartOfAConstantYawRateTurn) {
  const FourWaySpec spec;
  for (double onset_y : {-7.0, -5.0, -3.0}) {
    testing::LeftTurnTrack lt;
    lt.onset_y_m = onset_y;
    lt.speed_mps = 4.0;
    const Track t = testing::left_turn_track(spec, lt, 1);
    // With the threshold at half the turn's yaw rate the smoothed ramp crosses it at the kink.
    const double yaw_rate = lt.speed_mps / (1.75 - onset_y);
    OnsetParams p;
    p.yaw_rate_threshold_radps = yaw_rate / 2.0;
    const auto o = detect_onset(t, 0, t.samples.size() - 1, true, p);
    ASSERT_TRUE(o.has_value());
    EXPECT_NEAR(geometry::distance(o->position, maps::testing::to_map(spec, {1.75, onset_y})), 0.0, 0.1) << onset_y;
    EXPECT_NEAR(o->peak_signal, yaw_rate, 0.02);
    // The default threshold finds it within the smoothing blur (half a window of travel).
    const auto d = detect_onset(t, 0, t.samples.size() - 1, true, OnsetParams{});
    ASSERT_TRUE(d.has_value());
    EXPECT_NEAR(d->position.y, 1000.0 + onset_y, 0.5 * 0.5 * lt.speed_mps) << onset_y;
    // A threshold below half the yaw rate triggers before the kink, one above it after.
    if (OnsetParams{}.yaw_rate_threshold_radps < yaw_rate / 2.0) {
      EXPECT_LE(d->position.y, 1000.0 + onset_y + 0.05) << onset_y;
    } else {
      EXPECT_GE(d->position.y, 1000.0 + onset_y - 0.05) << onset_y;
    }
    // The curvature signal: 1 / R at the peak.
    OnsetParams c;
    c.signal = OnsetSignal::kCurvature;
    c.curvature_threshold_1pm = 0.5 / (1.75 - onset_y);
    const auto oc = detect_onset(t, 0, t.samples.size() - 1, true, c);
    ASSERT_TRUE(oc.has_value());
    EXPECT_NEAR(oc->position.y, 1000.0 + onset_y, 0.15);
    EXPECT_NEAR(oc->peak_signal, 1.0 / (1.75 - onset_y), 0.02);
  }
}

TEST(Onset, NoneForStraightTracksOrTheWrongDirection) {
  const FourWaySpec spec;
  const Track s = testing::straight_track(spec, 5.0, 1);
  EXPECT_FALSE(detect_onset(s, 0, s.samples.size() - 1, true, {}).has_value());
  const Track t = testing::left_turn_track(spec, {}, 2);
  EXPECT_FALSE(detect_onset(t, 0, t.samples.size() - 1, /*left=*/false, {}).has_value());
  // A window that ends before the turn finds nothing.
  EXPECT_FALSE(detect_onset(t, 0, 20, true, {}).has_value());
}

TEST(Onset, PeakIsSearchedInsideTheIntersectionOnly) {
  // An S-bend upstream (a lane change: left then right) and then the real left turn.
  const FourWaySpec spec;
  Track t = testing::left_turn_track(spec, {}, 1);
  const std::size_t bend = 30;  // 1.2 s of a sharper left swerve well before the turn
  for (std::size_t i = bend; i < t.samples.size(); ++i) {
    const double extra = i < bend + 6 ? 0.12 * static_cast<double>(i - bend) : (i < bend + 12 ? 0.12 * static_cast<double>(bend + 12 - i) : 0.0);
    t.samples[i].psi_rad = geometry::wrap_angle(t.samples[i].psi_rad + extra);
  }
  const auto whole = detect_onset(t, 0, t.samples.size() - 1, true, {});
  ASSERT_TRUE(whole.has_value());
  EXPECT_LT(whole->sample, static_cast<double>(bend + 6));  // the swerve's peak wins over the whole window
  const std::size_t entry = 75;  // samples of the straight part before the kink at y = -5: 35 m at 0.4 m
  const auto inside = detect_onset(t, 0, entry, t.samples.size() - 1, true, {});
  ASSERT_TRUE(inside.has_value());
  EXPECT_NEAR(inside->position.y, 1000.0 - 5.0, 1.0);
}

TEST(Onset, HeadingIsUnwrappedAcrossPi) {
  // A left turn from heading north to west passes through +-pi only if rotated: rotate by 100 deg.
  FourWaySpec spec;
  spec.rotation_rad = 100.0 * std::numbers::pi / 180.0;
  const Track t = testing::left_turn_track(spec, {}, 1);
  const YawProfile p = yaw_profile(t, 0.5);
  double max_abs = 0.0;
  for (double y : p.yaw_rate_radps) max_abs = std::max(max_abs, std::abs(y));
  EXPECT_LT(max_abs, 4.0 / (1.75 + 5.0) + 0.05);  // no spike from the wrap
  EXPECT_NEAR(p.heading_rad.back() - p.heading_rad.front(), std::numbers::pi / 2, 0.01);
}

TEST(Onset, SampleBefore) {
  const Track s = testing::straight_track(FourWaySpec{}, 5.0, 1);  // 0.5 m per sample
  EXPECT_EQ(sample_before(s, 100, 10.0), 80U);
  EXPECT_EQ(sample_before(s, 10, 100.0), 0U);
}

TEST(OnsetParams, ValidateNamesTheField) {
  OnsetParams p;
  p.yaw_rate_threshold_radps = 0.0;
  try {
    p.validate();
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("onset.yaw_rate_threshold_radps"), std::string::npos);
  }
}

}  // namespace
}  // namespace ctp::interaction
