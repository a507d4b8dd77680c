#include "ctp/problems/solve.h"

#include <algorithm>
#include <map>
#include <charconv>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "ctp/common/json_strict.h"
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/common/error.h"
#include "ctp/common/stats.h"
#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/arena_allocator.h"
#include "ctp/pomdp/pomcp.h"
#include "ctp/pomdp/rng.h"
#include "ctp/problems/rocksample.h"
#include "ctp/problems/tag.h"
#include "ctp/problems/tiger.h"

namespace ctp::problems {
namespace {

enum class ProblemKind { kTiger, kRockSample, kTag };
inline constexpr NamedValue<ProblemKind> kProblemKindNames[] = {
    {ProblemKind::kTiger, "tiger"}, {ProblemKind::kRockSample, "rocksample"}, {ProblemKind::kTag, "tag"}};
constexpr std::span<const NamedValue<ProblemKind>> enum_names(ProblemKind) { return kProblemKindNames; }

struct ProblemSpec {
  ProblemKind kind = ProblemKind::kTag;
  int n = 7;
  int k = 8;
};

int parse_int(std::string_view s, const std::string& what) {
  int v = 0;
  const auto* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end) throw InvalidInputError(what + ": '" + std::string(s) + "' is not an integer");
  return v;
}

/// "tiger", "tag", "rocksample" (7:8) or "rocksample:N:K".
ProblemSpec parse_problem(const std::string& name) {
  const auto colon = name.find(':');
  const auto kind = find_named<ProblemKind>(std::string_view(name).substr(0, colon));
  if (!kind || (colon != std::string::npos && *kind != ProblemKind::kRockSample)) {
    throw InvalidInputError("unknown problem '" + name + "' (expected tiger, rocksample:N:K or tag)");
  }
  ProblemSpec spec;
  spec.kind = *kind;
  if (colon != std::string::npos) {
    const std::string_view rest = std::string_view(name).substr(colon + 1);
    const auto second = rest.find(':');
    if (second == std::string_view::npos)
      throw InvalidInputError("--problem " + name + ": expected rocksample:N:K (e.g. rocksample:7:8)");
    spec.n = parse_int(rest.substr(0, second), "--problem rocksample N");
    spec.k = parse_int(rest.substr(second + 1), "--problem rocksample K");
    RockSample::Params{spec.n, spec.k}.validate();
  }
  return spec;
}

/// The RockSample leaf values that need RockSampleKnowledge's node data.
bool belief_leaf(RockSampleHeuristic h) {
  return h == RockSampleHeuristic::kBelief || h == RockSampleHeuristic::kBeliefMix ||
         h == RockSampleHeuristic::kBeliefCheck;
}

SolveOptions resolve(const SolveOptions& in) {
  in.validate();
  SolveOptions o = in;
  const ProblemSpec spec = parse_problem(o.problem);
  if (o.max_steps <= 0) o.max_steps = spec.kind == ProblemKind::kRockSample ? 150 : 90;
  if (o.ucb_c < 0.0)
    o.ucb_c = spec.kind == ProblemKind::kTiger ? 110.0 : spec.kind == ProblemKind::kRockSample ? 5.0 : 10.0;
  if (o.min_particles <= 0) o.min_particles = spec.kind == ProblemKind::kTag ? 5000 : 1000;
  if (!o.leaf) o.leaf = o.solver == Solver::kAbt ? pomdp::LeafEvaluation::kHeuristic : pomdp::LeafEvaluation::kRollout;
  if (o.tag_heuristic == TagHeuristic::kBelief && o.tag_policy_steps < 0) o.tag_policy_steps = kDefaultTagPolicySteps;
  return o;
}

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t run, std::uint64_t stream) {
  std::uint64_t x = seed ^ (run * 0x9e3779b97f4a7c15ULL) ^ (stream << 56U);
  pomdp::splitmix64(x);
  return pomdp::splitmix64(x);
}

struct Accumulator {
  std::vector<double> step_ms;
  std::vector<double> update_ms;
  double search_s = 0.0;
  double iterations = 0.0;
  double steps = 0.0;
  double bytes_sum = 0.0;
  double bytes_max = 0.0;
  double peak_memory = 0.0;
};

template <class M, class Solver>
EpisodeResult run_episode(const M& model, Solver& solver, std::uint64_t env_seed, const SolveOptions& o,
                          Accumulator& acc) {
  pomdp::Rng env(env_seed);
  auto s = model.sample_initial(env);
  EpisodeResult r;
  double disc = 1.0;
  // A real step runs from the observation to the next action: the belief update of the previous
  // step's observation, then the search. With a time budget the search gets only what the update
  // left of the step, so the step's total stays within --step-ms.
  bool pending = false;
  double overrun_ms = 0.0;
  pomdp::Action last_action = pomdp::kNoAction;
  typename M::Observation last_obs{};
  for (int t = 0; t < o.max_steps; ++t) {
    const auto t0 = std::chrono::steady_clock::now();
    if (pending) {
      const pomdp::UpdateStats us = solver.update(last_action, last_obs);
      acc.update_ms.push_back(us.time_ms);
      if (us.status == pomdp::BeliefStatus::kDepleted) {
        r.lost_belief = true;
        break;
      }
    }
    pomdp::Budget budget{o.iterations, o.step_ms};
    if (o.step_ms > 0.0) {
      const double used = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      // The search also ends earlier by how much the searches (with the bookkeeping after them)
      // have overrun their time so far (running mean), and gets at least a sliver, so that an
      // update that overran still yields a decision.
      budget.time_ms = std::max(o.step_ms - used - overrun_ms, 0.01);
    }
    const auto t_search = std::chrono::steady_clock::now();
    const pomdp::Decision d = solver.search(budget);
    if (d.status != pomdp::SearchStatus::kOk) {
      r.lost_belief = true;
      break;
    }
    acc.search_s += d.stats.time_ms * 1e-3;
    acc.iterations += static_cast<double>(d.stats.iterations);
    acc.bytes_sum += d.stats.bytes_per_history_step;
    acc.bytes_max = std::max(acc.bytes_max, d.stats.bytes_per_history_step);
    acc.peak_memory = std::max(acc.peak_memory, static_cast<double>(d.stats.memory_bytes));
    const auto t_end = std::chrono::steady_clock::now();
    acc.step_ms.push_back(std::chrono::duration<double, std::milli>(t_end - t0).count());
    if (o.step_ms > 0.0) {
      // How far the search and what follows it overran the time the search was given (the
      // update's own overruns are not carried over to later steps).
      const double over = std::chrono::duration<double, std::milli>(t_end - t_search).count() - budget.time_ms;
      overrun_ms = std::max(0.0, 0.8 * overrun_ms + 0.2 * over);
    }
    acc.steps += 1.0;
    const auto st = model.step(s, d.action, env);
    r.discounted_return += disc * st.reward;
    r.undiscounted_return += st.reward;
    disc *= model.discount();
    ++r.steps;
    if (st.terminal) break;
    s = st.next;
    pending = true;
    last_action = d.action;
    last_obs = st.observation;
  }
  return r;
}

/// The parameters ABT and POMCP share, from resolved options.
template <class Params>
Params search_params(const SolveOptions& o) {
  Params p;
  p.ucb_c = o.ucb_c;
  p.max_depth = static_cast<std::uint32_t>(o.max_depth);
  p.min_particles = static_cast<std::uint32_t>(o.min_particles);
  p.leaf = o.leaf.value_or(pomdp::LeafEvaluation::kHeuristic);  // resolved
  p.recommendation = o.recommendation;
  return p;
}

template <class M>
void run_all(const M& model, const SolveOptions& o, SolveReport& rep, Accumulator& acc,
             const std::function<void(int, const EpisodeResult&)>& progress) {
  for (int run = 0; run < o.runs; ++run) {
    const auto ru = static_cast<std::uint64_t>(run);
    EpisodeResult r;
    if (o.solver == Solver::kAbt) {
      pomdp::AbtParams p = search_params<pomdp::AbtParams>(o);
      p.estimator = o.estimator;
      p.max_root_histories = static_cast<std::uint32_t>(o.max_root_histories);
      p.prune = o.prune;
      pomdp::Abt<M> solver(model, p, derive_seed(o.seed, ru, 1));
      r = run_episode(model, solver, derive_seed(o.seed, ru, 2), o, acc);
    } else {
      const auto p = search_params<pomdp::PomcpParams>(o);
      pomdp::Pomcp<M> solver(model, p, derive_seed(o.seed, ru, 1));
      r = run_episode(model, solver, derive_seed(o.seed, ru, 2), o, acc);
    }
    rep.episodes.push_back(r);
    if (progress) progress(run, r);
  }
}

/// Mean of the per-episode returns and its standard error (sample standard deviation / sqrt n).
std::pair<double, double> mean_and_stderr(const std::vector<double>& x) {
  const auto n = static_cast<double>(x.size());
  double sum = 0.0;
  for (double v : x) sum += v;
  const double mean = sum / n;
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return {mean, x.size() > 1 ? std::sqrt(ss / (n - 1.0)) / std::sqrt(n) : 0.0};
}

/// Runs the episodes on the model the options choose.
void run_problem(const ProblemSpec& spec, const SolveOptions& o, SolveReport& rep, Accumulator& acc,
                 const std::function<void(int, const EpisodeResult&)>& progress) {
  switch (spec.kind) {
    case ProblemKind::kTiger:
      run_all(Tiger{}, o, rep, acc, progress);
      break;
    case ProblemKind::kRockSample: {
      RockSample::Params rp{spec.n, spec.k};
      if (o.rocksample_heuristic == RockSampleHeuristic::kExit) rp.heuristic = RockSample::Params::Heuristic::kExitEast;
      if (o.rocksample_actions != RockSampleActions::kLegal || belief_leaf(o.rocksample_heuristic)) {
        RockSampleKnowledge::Knowledge kn;
        kn.preferred_actions = o.rocksample_actions != RockSampleActions::kLegal;
        kn.check_here = o.rocksample_actions == RockSampleActions::kPreferredCheck;
        kn.belief_heuristic = belief_leaf(o.rocksample_heuristic);
        if (o.rocksample_heuristic == RockSampleHeuristic::kBeliefMix) kn.upper_weight = 0.5;
        kn.check_on_arrival = o.rocksample_heuristic == RockSampleHeuristic::kBeliefCheck;
        run_all(RockSampleKnowledge(rp, kn), o, rep, acc, progress);
      } else {
        run_all(RockSample(rp), o, rep, acc, progress);
      }
      break;
    }
    case ProblemKind::kTag: {
      Tag::Params tp;
      if (o.tag_heuristic_steps >= 0.0) tp.heuristic_steps_per_cell = o.tag_heuristic_steps;
      if (o.tag_heuristic == TagHeuristic::kMdp) tp.heuristic = Tag::Params::Heuristic::kMdp;
      if (o.tag_heuristic == TagHeuristic::kBelief) {
        TagBelief::Knowledge kn;
        kn.preferred_actions = o.tag_actions == TagActions::kPreferred;
        kn.policy_steps = o.tag_policy_steps;  // resolved: the default filled in
        run_all(TagBelief(tp, kn), o, rep, acc, progress);
      } else if (o.tag_actions == TagActions::kPreferred) {
        run_all(TagKnowledge(tp), o, rep, acc, progress);
      } else {
        run_all(Tag(tp), o, rep, acc, progress);
      }
      break;
    }
  }
}

/// The report's figures from its episodes and what the searches measured.
void summarize(const Accumulator& acc, SolveReport& rep) {
  rep.runs = static_cast<int>(rep.episodes.size());
  const double n = static_cast<double>(rep.runs);
  std::vector<double> returns;
  double sum_u = 0.0;
  double steps = 0.0;
  for (const auto& e : rep.episodes) {
    returns.push_back(e.discounted_return);
    sum_u += e.undiscounted_return;
    steps += e.steps;
    rep.lost_belief_runs += e.lost_belief ? 1 : 0;
  }
  std::tie(rep.mean_discounted_return, rep.stderr_discounted_return) = mean_and_stderr(returns);
  rep.mean_undiscounted_return = sum_u / n;
  rep.mean_steps = steps / n;
  rep.iterations_per_second = acc.search_s > 0.0 ? acc.iterations / acc.search_s : 0.0;
  rep.mean_iterations_per_step = acc.steps > 0.0 ? acc.iterations / acc.steps : 0.0;
  rep.step_ms_mean = mean(acc.step_ms);
  rep.step_ms_p99 = percentile_nearest_rank(acc.step_ms, 0.99);
  rep.update_ms_mean = mean(acc.update_ms);
  rep.update_ms_p99 = percentile_nearest_rank(acc.update_ms, 0.99);
  rep.bytes_per_history_step_mean = acc.steps > 0.0 ? acc.bytes_sum / acc.steps : 0.0;
  rep.bytes_per_history_step_max = acc.bytes_max;
  rep.peak_memory_bytes = acc.peak_memory;
  rep.arena_pages = pomdp::BlockCache::instance().pages();
}

}  // namespace

void SolveOptions::validate() const {
  const ProblemSpec spec = parse_problem(problem);
  const bool pomcp = solver == Solver::kPomcp;
  const bool rocksample_default =
      rocksample_heuristic == RockSampleHeuristic::kMdp && rocksample_actions == RockSampleActions::kLegal;
  const bool tag_leaf_default =
      tag_heuristic == TagHeuristic::kTapir && !(tag_heuristic_steps >= 0.0) && tag_policy_steps < 0;
  // An option that the run would not use is refused rather than ignored: a figure measured with it
  // would be taken for one that depends on it.
  if (spec.kind != ProblemKind::kRockSample && !rocksample_default)
    throw InvalidInputError("--rocksample-heuristic and --rocksample-actions apply to --problem rocksample:N:K only");
  if (spec.kind != ProblemKind::kTag && !(tag_leaf_default && tag_actions == TagActions::kLegal))
    throw InvalidInputError(
        "--tag-heuristic, --tag-heuristic-steps, --tag-policy-steps and --tag-actions apply to --problem tag only");
  if (pomcp &&
      (estimator != pomdp::ValueEstimator::kMean || prune != pomdp::PruneMode::kIncremental || max_root_histories != 0))
    throw InvalidInputError(
        "--estimator, --prune and --max-root-histories are ABT's; --solver pomcp does not use them");
  if (pomcp && (rocksample_actions != RockSampleActions::kLegal || tag_actions != TagActions::kLegal))
    throw InvalidInputError(
        "--rocksample-actions and --tag-actions shape ABT's searched actions; --solver pomcp searches the legal "
        "actions");
  // The heuristic options choose the leaf value: they need heuristic leaves (ABT's default;
  // POMCP's leaves are rollouts unless --leaf heuristic), and the belief leaf values need ABT's
  // node data.
  const bool heuristic_leaves = leaf ? *leaf == pomdp::LeafEvaluation::kHeuristic : !pomcp;
  if (!heuristic_leaves && !(rocksample_heuristic == RockSampleHeuristic::kMdp && tag_leaf_default))
    throw InvalidInputError(
        "--rocksample-heuristic, --tag-heuristic, --tag-heuristic-steps and --tag-policy-steps set the "
        "leaf value, and this run's leaves are rollouts (add --leaf heuristic)");
  if (pomcp && belief_leaf(rocksample_heuristic))
    throw InvalidInputError("--rocksample-heuristic " + std::string(name_of(rocksample_heuristic)) +
                            " needs ABT's node data; with --solver pomcp use mdp or exit");
  if (pomcp && tag_heuristic == TagHeuristic::kBelief)
    throw InvalidInputError("--tag-heuristic belief needs ABT's node data; with --solver pomcp use tapir or mdp");
  if (spec.kind == ProblemKind::kTiger && leaf == pomdp::LeafEvaluation::kHeuristic)
    throw InvalidInputError("--leaf heuristic: Tiger has no heuristic (its leaves are rollouts)");
  if (std::isnan(step_ms) || step_ms < 0.0) throw InvalidInputError("--step-ms must be >= 0");
  if (iterations == 0 && step_ms == 0.0)
    throw InvalidInputError("a budget is required: --step-ms MS > 0 or --iterations N > 0");
  if (runs < 1 || runs > kMaxRuns) throw InvalidInputError("--runs must be 1 to " + std::to_string(kMaxRuns) + ", got " + std::to_string(runs));
  if (max_steps < 0 || max_steps > 100000)
    throw InvalidInputError("--max-steps must be 0 (the problem's default) to 100000");
  if (max_depth < 1 || max_depth > kMaxDepth) throw InvalidInputError("--max-depth must be 1 to " + std::to_string(kMaxDepth) + ", got " + std::to_string(max_depth));
  if (max_root_histories < 0) throw InvalidInputError("--max-root-histories must be >= 0");
  if (min_particles < 0 || min_particles > kMaxParticles) {
    throw InvalidInputError("--min-particles must be 0 to " + std::to_string(kMaxParticles) + ", got " + std::to_string(min_particles));
  }
  if (tag_policy_steps >= 0 && tag_heuristic != TagHeuristic::kBelief)
    throw InvalidInputError("--tag-policy-steps sets the belief leaf value: it needs --tag-heuristic belief");
  if (tag_policy_steps < -1 || tag_policy_steps > 1000)  // -1: not given
    throw InvalidInputError("--tag-policy-steps must be 0 to 1000, got " + std::to_string(tag_policy_steps));
}

SolveReport run_solve(const SolveOptions& options, const std::function<void(int, const EpisodeResult&)>& progress) {
  SolveReport rep;
  rep.options = resolve(options);
  Accumulator acc;
  run_problem(parse_problem(rep.options.problem), rep.options, rep, acc, progress);
  summarize(acc, rep);
  return rep;
}

std::string report_json(const SolveReport& r) {
  const SolveOptions& o = r.options;
  nlohmann::json j;
  j["problem"] = o.problem;
  j["solver"] = name_of(o.solver);
  j["budget"] = {{"step_ms", o.step_ms}, {"iterations", o.iterations}};
  j["options"] = {{"seed", o.seed},
                  {"max_steps", o.max_steps},
                  {"ucb_c", o.ucb_c},
                  {"max_depth", o.max_depth},
                  {"min_particles", o.min_particles},
                  {"leaf", o.leaf ? name_of(*o.leaf) : ""},
                  {"estimator", name_of(o.estimator)},
                  {"max_root_histories", o.max_root_histories},
                  {"recommendation", name_of(o.recommendation)},
                  {"tag_heuristic_steps", o.tag_heuristic_steps},
                  {"tag_heuristic", name_of(o.tag_heuristic)},
                  {"tag_actions", name_of(o.tag_actions)},
                  {"tag_policy_steps", o.tag_policy_steps},
                  {"prune", name_of(o.prune)},
                  {"rocksample_heuristic", name_of(o.rocksample_heuristic)},
                  {"rocksample_actions", name_of(o.rocksample_actions)}};
  j["runs"] = r.runs;
  j["mean_discounted_return"] = r.mean_discounted_return;
  j["stderr_discounted_return"] = r.stderr_discounted_return;
  j["mean_undiscounted_return"] = r.mean_undiscounted_return;
  j["mean_steps"] = r.mean_steps;
  j["iterations_per_second"] = r.iterations_per_second;
  j["mean_iterations_per_step"] = r.mean_iterations_per_step;
  j["step_ms"] = {{"mean", r.step_ms_mean}, {"p99", r.step_ms_p99}};
  j["update_ms"] = {{"mean", r.update_ms_mean}, {"p99", r.update_ms_p99}};
  j["bytes_per_history_step"] = {{"mean", r.bytes_per_history_step_mean}, {"max", r.bytes_per_history_step_max}};
  j["peak_memory_bytes"] = r.peak_memory_bytes;
  j["arena_pages"] = pomdp::to_string(r.arena_pages);
  j["lost_belief_runs"] = r.lost_belief_runs;
  nlohmann::json eps = nlohmann::json::array();
  for (const auto& e : r.episodes) {
    eps.push_back({{"discounted_return", e.discounted_return}, {"steps", e.steps}, {"lost_belief", e.lost_belief}});
  }
  j["episodes"] = eps;
  return j.dump(2);
}

namespace {
/// The seed of a report's runs (out of line: GCC 12's -Wnull-dereference misreads it inlined).
[[gnu::noinline]] std::uint64_t report_seed(const nlohmann::json& report) { return report.at("options").at("seed").get<std::uint64_t>(); }

/// One seed, one set of episodes (run k of seed S is the same episode in every report): the same
/// report given twice, or two of one seed, would count episodes twice.
void refuse_repeated_seeds(const std::vector<std::pair<std::uint64_t, std::string>>& seeds) {
  std::map<std::uint64_t, std::string> report_of_seed;
  for (const auto& [seed, name] : seeds) {
    if (const auto [it, fresh] = report_of_seed.try_emplace(seed, name); !fresh) {
      throw InvalidInputError(name + ": has seed " + std::to_string(seed) + ", as " + it->second +
                              " has: the same episodes would be pooled twice; give reports of different seeds");
    }
  }
}
}  // namespace

PooledReturns pool_reports(const std::vector<std::pair<std::string, std::string>>& documents) {
  if (documents.empty()) throw InvalidInputError("pool: expected at least one ctp solve --json report");
  PooledReturns out;
  std::vector<double> all;
  nlohmann::json first_config;
  std::vector<std::pair<std::uint64_t, std::string>> seeds;  // of each report
  for (const auto& [name, text] : documents) {
    nlohmann::json config;
    std::vector<double> returns;
    std::uint64_t seed = 0;
    try {
      const nlohmann::json j = parse_json_strict(text, name);
      config = j.at("options");
      config.erase("seed");
      for (const char* key : {"problem", "solver", "budget"}) config[key] = j.at(key);
      // Time-budget figures depend on the arenas' pages (iteration budgets do not); a report
      // without the field is from a build before the choice existed.
      if (j.at("budget").at("step_ms").get<double>() > 0.0) {
        config["arena_pages"] = j.value("arena_pages", std::string("unrecorded"));
      }
      for (const auto& e : j.at("episodes")) returns.push_back(e.at("discounted_return").get<double>());
      seed = report_seed(j);
    } catch (const nlohmann::json::exception& e) {
      throw InvalidInputError(name + ": expected a ctp solve --json report (" + e.what() + ")");
    }
    if (returns.empty()) throw InvalidInputError(name + ": the report has no episodes");
    if (out.parts.empty()) {
      first_config = config;
    } else if (config != first_config) {
      throw InvalidInputError(name + ": differs from " + out.parts.front().name +
                              " in more than its seed and run count (problem, solver, budget, options or arena pages); not pooled");
    }
    seeds.emplace_back(seed, name);
    out.parts.push_back({name, returns.size(), mean_and_stderr(returns).first});
    all.insert(all.end(), returns.begin(), returns.end());
  }
  refuse_repeated_seeds(seeds);
  out.runs = all.size();
  std::tie(out.mean_discounted_return, out.stderr_discounted_return) = mean_and_stderr(all);
  return out;
}

}  // namespace ctp::problems
