// Decision latency and quality of the left-turn planner against its time budget (issue: "The
// left-turn planner"). Not a Google Benchmark: each figure is a closed-loop episode.
//
// For each scenario, a reference planner with a 1000 ms budget drives the episode; at every step
// planners with 10, 20, 50, 100, 200 and 500 ms budgets (each with its own kept tree, told the
// executed action) decide on the same input. Printed per budget: latency median and 99th
// percentile, iterations per decision, and how often the decision (acceleration and turn flag)
// equals the reference's, how often its kind does (turn flag, and braking / holding / speeding
// up), and how often it moves the ego alike (same_motion: commands the vehicle cannot carry out,
// such as braking at a standstill, count as what it does). A twin of the reference (same budget, another seed) shows how repeatable the reference
// itself is; --ceiling K estimates how often any planner can agree with it at most. Then ABT
// against POMCP at equal budgets over the shipped scenarios.
//
//   build/release/bench/bench_planner [--quick] [--agreement-only] [--ceiling K] [--scenario NAME]
//                                     [--hysteresis H] [--ucb-c C] [--estimator max|mean]
//                                     [--recommendation best-mean|most-visited] [--huge-pages] [SOURCE_DIR]
//
// --quick: budgets 10 and 50 ms against a 200 ms reference, one seed. --agreement-only: skip the
// repair and ABT-against-POMCP parts. --ceiling K: K more planners with the reference's budget
// decide at every step too, and the share of the most common of these K + 1 decisions is printed:
// the most any planner can agree with a reference that is itself random (struct Ceiling). K = 9
// makes the agreement study about six times as long. --scenario NAME: only default or only
// four_vehicles (to run the two side by side, one per core). --hysteresis H sets PlannerParams::accel_hysteresis (reward
// units), --ucb-c, --estimator and --recommendation ABT's parameters, for every planner of the
// agreement study. --huge-pages: the arenas on transparent huge pages (docs/solvers.md, "Page
// size"). Bad options exit with status 2.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/common/stats.h"
#include "ctp/io/scenario_file.h"
#include "ctp/pomdp/arena_allocator.h"
#include "ctp/sim/episode.h"

using namespace ctp;

namespace {

struct BudgetStats {
  std::vector<double> ms;
  std::vector<double> iterations;
  int agree = 0;
  int agree_kind = 0;  ///< same turn flag and same kind of acceleration: brake, hold or speed up
  int agree_motion = 0;  ///< same turn flag and the same ego motion over the step (see same_motion)
  int total = 0;
};

/// What any planner can reach against a reference that is itself random (`--ceiling K`): at each
/// step, K more planners with the reference's budget (other seeds, each with its own kept tree)
/// decide on the same input, and the share of the most common decision among these K + 1 is
/// recorded. A planner whose decisions do not depend on the reference's random stream agrees with
/// it, at a step, with probability sum_a q_a p_a <= max_a p_a, p the reference's decision
/// distribution; the mean of the per-step shares estimates the mean of max_a p_a, biased upwards
/// for a finite K (the largest of K + 1 frequencies tends to exceed the largest probability), so
/// it is an upper bound on the agreement reachable, on average, not a lower one.
struct Ceiling {
  double decision = 0.0;  ///< summed over steps: the most common decision's share
  double kind = 0.0;      ///< the same for the turn flag and brake / hold / speed up
  int steps = 0;
  int k = 0;
};

int accel_kind(double a) { return a < 0.0 ? -1 : (a > 0.0 ? 1 : 0); }

/// True if two decisions move the ego alike over the next step (Model::ego_motion: after the
/// speed caps of the path each commits to, and stopping at a standstill): the same turn flag, and
/// the same distance and end speed within 2 cm and 0.02 m/s. Commands that differ only where the
/// vehicle cannot carry them out (braking at a standstill, more than a cap allows) count as one.
bool same_motion(const leftturn::Model& m, const scene::Perception& in, const leftturn::PlannerDecision& x,
                 const leftturn::PlannerDecision& y) {
  leftturn::State s;
  s.ego_s_m = in.ego_s_m;
  s.ego_v_mps = in.ego_v_mps;
  s.path = static_cast<std::int8_t>(in.ego_path);
  auto motion = [&](const leftturn::PlannerDecision& d) { return m.ego_motion(s, m.encode(m.accel_index(d.accel_mps2), d.turn)); };
  const leftturn::Model::EgoMotion a = motion(x);
  const leftturn::Model::EgoMotion b = motion(y);
  return x.turn == y.turn && std::abs(a.ds_m - b.ds_m) < 0.02 && std::abs(a.v_mps - b.v_mps) < 0.02;
}

void agreement(const eval::Scenario& base, const std::vector<double>& budgets, double ref_ms,
               std::map<double, BudgetStats>& out, int ceiling_k, Ceiling& ceiling) {
  const intersection::Intersection x{base.intersection};
  leftturn::PlannerParams pp = base.planner;
  pp.seed = base.seed;
  leftturn::Planner reference(x, pp);
  // The last planner is the reference's twin: the same budget, another seed. How often the two
  // agree shows how repeatable the reference is (the bound on any planner's agreement is the
  // share of its most likely decision: struct Ceiling).
  std::vector<double> all = budgets;
  all.push_back(ref_ms);
  std::vector<std::unique_ptr<leftturn::Planner>> others;
  for (std::size_t i = 0; i < all.size(); ++i) {
    leftturn::PlannerParams q = pp;
    q.seed = base.seed + 100 + i;
    others.push_back(std::make_unique<leftturn::Planner>(x, q));
  }
  std::vector<std::unique_ptr<leftturn::Planner>> extra;
  for (int j = 0; j < ceiling_k; ++j) {
    leftturn::PlannerParams q = pp;
    q.seed = base.seed + 200 + static_cast<std::uint64_t>(j);
    extra.push_back(std::make_unique<leftturn::Planner>(x, q));
  }
  ceiling.k = ceiling_k;
  sim::World world(x, pp.paths, base.ego, base.oncoming, base.world, base.seed, leftturn::ego_limits(pp.model));
  while (world.outcome() == sim::Outcome::running) {
    const scene::Perception in = world.perceive();
    const leftturn::PlannerDecision ref = reference.step(in, {0, ref_ms});
    for (std::size_t i = 0; i < all.size(); ++i) {
      const leftturn::PlannerDecision d = others[i]->step(in, {0, all[i]});
      BudgetStats& st = out[all[i]];
      st.ms.push_back(d.planning_ms);
      st.iterations.push_back(static_cast<double>(d.stats.iterations));
      st.agree += (d.accel_mps2 == ref.accel_mps2 && d.turn == ref.turn) ? 1 : 0;
      st.agree_motion += same_motion(reference.model(), in, d, ref) ? 1 : 0;
      st.agree_kind += (accel_kind(d.accel_mps2) == accel_kind(ref.accel_mps2) && d.turn == ref.turn) ? 1 : 0;
      ++st.total;
      others[i]->set_executed(ref.accel_mps2, ref.turn);
    }
    if (ceiling_k > 0) {
      std::vector<leftturn::PlannerDecision> ds{ref};
      for (auto& e : extra) {
        ds.push_back(e->step(in, {0, ref_ms}));
        e->set_executed(ref.accel_mps2, ref.turn);
      }
      auto share = [&](auto same) {
        int best = 0;
        for (const auto& a : ds) {
          int n = 0;
          for (const auto& b : ds) n += same(a, b) ? 1 : 0;
          best = std::max(best, n);
        }
        return static_cast<double>(best) / static_cast<double>(ds.size());
      };
      ceiling.decision += share([](const leftturn::PlannerDecision& a, const leftturn::PlannerDecision& b) {
        return a.accel_mps2 == b.accel_mps2 && a.turn == b.turn;
      });
      ceiling.kind += share([](const leftturn::PlannerDecision& a, const leftturn::PlannerDecision& b) {
        return accel_kind(a.accel_mps2) == accel_kind(b.accel_mps2) && a.turn == b.turn;
      });
      ++ceiling.steps;
    }
    world.advance(ref.accel_mps2, ref.turn, ref.path, pp.model.step_s);
  }
}

constexpr const char* kUsage =
    "usage: bench_planner [--quick] [--agreement-only] [--ceiling K] [--scenario NAME] [--hysteresis H] [--ucb-c C]\n"
    "                     [--estimator max|mean] [--recommendation best-mean|most-visited] [--huge-pages] [SOURCE_DIR]\n"
    "SOURCE_DIR: the repository, whose data/scenarios are read (default: the one built from)\n";

struct BenchOptions {
  bool quick = false;
  bool agreement_only = false;
  double hysteresis = 0.0;
  double ucb_c = 0.0;                                   ///< 0: the planner's default
  std::optional<pomdp::ValueEstimator> estimator;       ///< unset: the planner's default
  std::optional<pomdp::Recommendation> recommendation;  ///< unset: the planner's default
  std::string root = CTP_SOURCE_DIR;
  int ceiling_k = 0;
  std::vector<std::string> scenarios{"default", "four_vehicles"};

  std::vector<double> budgets() const {
    return quick ? std::vector<double>{10, 50} : std::vector<double>{10, 20, 50, 100, 200, 500};
  }
  double ref_ms() const { return quick ? 200.0 : 1000.0; }
  std::vector<std::uint64_t> seeds() const {
    return quick ? std::vector<std::uint64_t>{1} : std::vector<std::uint64_t>{1, 2, 3};
  }
  std::string scenario_file(const std::string& name) const { return root + "/data/scenarios/" + name + ".yaml"; }
};

/// False after --help; throws InvalidInputError naming a bad option.
bool parse_args(int argc, char** argv, BenchOptions& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--quick") {
      o.quick = true;
    } else if (arg == "--agreement-only") {
      o.agreement_only = true;
    } else if (arg == "--ceiling" && has_value) {
      o.ceiling_k = std::atoi(argv[++i]);
      if (o.ceiling_k < 1 || o.ceiling_k > 100)
        throw InvalidInputError(std::string("--ceiling: expected 1 to 100 more reference planners, got ") + argv[i]);
    } else if (arg == "--scenario" && has_value) {
      const std::string name = argv[++i];
      if (name != "default" && name != "four_vehicles")
        throw InvalidInputError("--scenario: expected default or four_vehicles, got " + name);
      o.scenarios = {name};
    } else if (arg == "--hysteresis" && has_value) {
      o.hysteresis = std::atof(argv[++i]);
    } else if (arg == "--ucb-c" && has_value) {
      o.ucb_c = std::atof(argv[++i]);
    } else if (arg == "--estimator" && has_value) {
      o.estimator = parse_named<pomdp::ValueEstimator>(argv[++i], "--estimator");
    } else if (arg == "--recommendation" && has_value) {
      o.recommendation = parse_named<pomdp::Recommendation>(argv[++i], "--recommendation");
    } else if (arg == "--huge-pages") {
      pomdp::BlockCache::instance().set_pages(pomdp::ArenaPages::kHuge);
    } else if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return false;
    } else if (arg[0] == '-') {
      throw InvalidInputError("unknown option or missing value: " + arg + "\n" + kUsage);
    } else {
      o.root = arg;
    }
  }
  return true;
}

void print_agreement(const std::string& name, std::size_t oncoming, const BenchOptions& o,
                     const std::map<double, BudgetStats>& stats, const Ceiling& ceiling) {
  const double ref_ms = o.ref_ms();
  std::printf("\n%s (%zu oncoming), reference budget %.0f ms, %zu episodes\n", name.c_str(), oncoming, ref_ms,
              o.seeds().size());
  std::printf(
      "| budget ms | decisions | latency median ms | latency p99 ms | iterations median | same decision as reference | "
      "same turn flag and brake / hold / speed up | same motion |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [b, st] : stats) {
    const std::string label =
        b == ref_ms ? std::to_string(static_cast<int>(b)) + " (another seed)" : std::to_string(static_cast<int>(b));
    std::printf("| %s | %d | %.1f | %.1f | %.0f | %.1f %% | %.1f %% | %.1f %% |\n", label.c_str(), st.total,
                percentile_nearest_rank(st.ms, 0.5), percentile_nearest_rank(st.ms, 0.99),
                percentile_nearest_rank(st.iterations, 0.5), 100.0 * st.agree / std::max(1, st.total),
                100.0 * st.agree_kind / std::max(1, st.total), 100.0 * st.agree_motion / std::max(1, st.total));
  }
  if (ceiling.steps > 0) {
    std::printf(
        "Ceiling (--ceiling %d): over %d steps, the most common of %d decisions at %.0f ms (the reference and %d more "
        "seeds) "
        "takes on average %.1f %% of them (same turn flag and brake / hold / speed up: %.1f %%); no planner "
        "independent of "
        "the reference's random stream can be expected to agree with it more often (an estimate biased upwards)\n",
        ceiling.k, ceiling.steps, ceiling.k + 1, ref_ms, ceiling.k, 100.0 * ceiling.decision / ceiling.steps,
        100.0 * ceiling.kind / ceiling.steps);
  }
  std::fflush(stdout);
}

/// Planners with smaller budgets against the reference, per scenario.
void agreement_study(const BenchOptions& o) {
  for (const std::string& name : o.scenarios) {
    std::map<double, BudgetStats> stats;
    Ceiling ceiling;
    for (std::uint64_t seed : o.seeds()) {
      eval::Scenario s = io::load_scenario_file(o.scenario_file(name));
      s.seed = seed;
      s.planner.accel_hysteresis = o.hysteresis;
      if (o.ucb_c > 0.0) s.planner.abt.ucb_c = o.ucb_c;
      if (o.estimator) s.planner.abt.estimator = *o.estimator;
      if (o.recommendation) s.planner.abt.recommendation = *o.recommendation;
      agreement(s, o.budgets(), o.ref_ms(), stats, o.ceiling_k, ceiling);
    }
    print_agreement(name, io::load_scenario_file(o.scenario_file(name)).oncoming.size(), o, stats, ceiling);
  }
}

/// What the repair of one episode's kept tree did when the late vehicle appeared.
struct RepairRow {
  double repair_ms = 0.0;
  std::uint64_t checked = 0, revised = 0, truncated = 0, kept = 0;
  sim::Outcome outcome = sim::Outcome::running;
  double time_to_pass_s = 0.0;
};

RepairRow late_vehicle_episode(const BenchOptions& o, bool repair, std::uint64_t seed) {
  eval::Scenario s = io::load_scenario_file(o.scenario_file("late_vehicle"));
  s.seed = seed;
  s.budget = {0, 50.0};
  s.planner.repair_on_new_vehicle = repair;
  const intersection::Intersection x{s.intersection};
  leftturn::PlannerParams pp = s.planner;
  pp.seed = seed;
  leftturn::Planner planner(x, pp);
  sim::World world(x, pp.paths, s.ego, s.oncoming, s.world, seed, leftturn::ego_limits(pp.model));
  RepairRow row;
  std::size_t seen = 0;
  while (world.outcome() == sim::Outcome::running) {
    const scene::Perception in = world.perceive();
    const bool appears = in.others.size() > seen && seen > 0;
    seen = in.others.size();
    const leftturn::PlannerDecision d = planner.step(in, s.budget);
    if (appears) {
      row.repair_ms = d.repair_ms;
      if (d.repair) {
        row.checked = d.repair->histories_checked;
        row.revised = d.repair->histories_affected;
        row.truncated = d.repair->histories_truncated;
      }
      row.kept = d.repair ? d.repair->histories_checked - d.repair->histories_truncated : 0;
    }
    world.advance(d.accel_mps2, d.turn, d.path, pp.model.step_s);
  }
  row.outcome = world.outcome();
  row.time_to_pass_s = world.time_to_pass_s().value_or(0.0);
  return row;
}

/// A vehicle that appears mid-run: ABT's repair of the kept tree against discarding it.
void repair_study(const BenchOptions& o) {
  std::printf(
      "\nA vehicle appearing mid-run (late_vehicle.yaml): repair of the kept tree against a rebuild, 50 ms per "
      "decision\n");
  std::printf(
      "| mode | seed | repair ms | histories checked | histories revised | truncated | histories kept for the next "
      "search | outcome | time to pass s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---|---:|\n");
  for (bool repair : {true, false}) {
    for (std::uint64_t seed : o.seeds()) {
      const RepairRow r = late_vehicle_episode(o, repair, seed);
      std::printf("| %s | %llu | %.2f | %llu | %llu | %llu | %llu | %s | %.2f |\n", repair ? "repair" : "rebuild",
                  static_cast<unsigned long long>(seed), r.repair_ms, static_cast<unsigned long long>(r.checked),
                  static_cast<unsigned long long>(r.revised), static_cast<unsigned long long>(r.truncated),
                  static_cast<unsigned long long>(r.kept), std::string(sim::to_string(r.outcome)).c_str(),
                  r.time_to_pass_s);
    }
  }
}

/// ABT against POMCP at equal budgets over the shipped scenarios.
void solver_comparison(const BenchOptions& o) {
  const double eq_ms = o.quick ? 20.0 : 50.0;
  const std::vector<std::uint64_t> seeds = o.seeds();
  std::printf("\nABT against POMCP at %.0f ms per decision, shipped scenarios, seeds", eq_ms);
  for (auto sd : seeds) std::printf(" %llu", static_cast<unsigned long long>(sd));
  std::printf("\n| scenario | solver | goals | collisions | closer than safe distance | time to pass mean s |\n|---|---|---:|---:|---:|---:|\n");
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(o.root + "/data/scenarios")) {
    if (e.path().extension() == ".yaml" && e.path().stem() != "default") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    for (leftturn::SolverKind solver : {leftturn::SolverKind::abt, leftturn::SolverKind::pomcp}) {
      int goals = 0, collisions = 0, close = 0;
      double pass = 0.0;
      int passed = 0;
      for (std::uint64_t seed : seeds) {
        eval::Scenario s = io::load_scenario_file(f);
        s.seed = seed;
        s.budget = {0, eq_ms};
        s.planner.solver = solver;
        const sim::EpisodeResult r = eval::run_scenario(s);
        goals += r.metrics.outcome == sim::Outcome::goal ? 1 : 0;
        collisions += r.metrics.outcome == sim::Outcome::collision ? 1 : 0;
        close += r.metrics.too_close ? 1 : 0;
        if (r.metrics.time_to_pass_s) {
          pass += *r.metrics.time_to_pass_s;
          ++passed;
        }
      }
      std::printf("| %s | %s | %d | %d | %d | %.2f |\n", std::filesystem::path(f).stem().c_str(),
                  std::string(name_of(solver)).c_str(), goals, collisions, close, passed ? pass / passed : 0.0);
    }
  }
}

}  // namespace

int run(int argc, char** argv) {
  BenchOptions o;
  if (!parse_args(argc, argv, o)) return 0;
  agreement_study(o);
  if (o.agreement_only) return 0;
  repair_study(o);
  solver_comparison(o);
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const ctp::InvalidInputError& e) {
    std::fprintf(stderr, "bench_planner: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_planner: failed: %s\n", e.what());
    return 1;
  }
}
