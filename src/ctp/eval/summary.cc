#include "ctp/eval/summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "ctp/common/stats.h"
#include "ctp/eval/paired.h"

namespace ctp::eval {

Interval wilson(std::size_t successes, std::size_t n, double z) {
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

struct MeanCi {
  double mean = 0.0;
  Interval ci;
};

MeanCi mean_ci(const std::vector<double>& v) {
  MeanCi m;
  if (v.empty()) return m;
  m.mean = mean(v);
  double ss = 0.0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  const double half = 1.96 * sd / std::sqrt(static_cast<double>(v.size()));
  m.ci = {m.mean - half, m.mean + half};
  return m;
}

Rate rate_of(std::size_t count, std::size_t n) {
  return {count, n ? static_cast<double>(count) / static_cast<double>(n) : 0.0, wilson(count, n)};
}

/// The per-episode values one planner's summary is computed from.
struct Samples {
  std::size_t goal = 0, collision = 0, timeout = 0, too_close = 0, comfortable = 0;
  std::vector<double> ttp, regret, mine, theirs, brake, jerk, pmean, p99;
};

/// Adds one episode's row: its values to `x`, its counts to `s`. `oracle_ttp`: scenario -> the
/// oracle's time to pass.
void add_row(const EpisodeRow& r, const std::map<std::size_t, double>& oracle_ttp, Samples& x, PlannerSummary& s) {
  const sim::EpisodeMetrics& m = r.metrics;
  x.goal += m.outcome == sim::Outcome::goal;
  x.collision += m.outcome == sim::Outcome::collision;
  x.timeout += m.outcome == sim::Outcome::timeout;
  x.too_close += m.too_close;
  if (m.outcome == sim::Outcome::goal && m.time_to_pass_s) {
    x.ttp.push_back(*m.time_to_pass_s);
    const auto it = oracle_ttp.find(r.scenario);
    if (it != oracle_ttp.end()) {
      x.regret.push_back(*m.time_to_pass_s - it->second);
      x.mine.push_back(*m.time_to_pass_s);
      x.theirs.push_back(it->second);
    }
  }
  s.min_distance_m = std::min(s.min_distance_m, m.min_distance_m.value_or(1e3));
  x.brake.push_back(-m.comfort.min_lon_accel_mps2);
  x.jerk.push_back(m.comfort.max_abs_lon_jerk_mps3);
  x.comfortable += m.comfort.comfortable ? 1 : 0;
  s.emergency_brakes += static_cast<std::size_t>(m.emergency_brakes);
  for (std::size_t k = 0; k < s.overrides.size(); ++k) s.overrides[k] += static_cast<std::size_t>(m.overrides[k]);
  s.decisions += m.decisions;
  if (m.avoidability) {
    const bool hit = m.outcome == sim::Outcome::collision;
    ++(hit ? (m.avoidability->avoidable ? s.collisions_avoidable : s.collisions_unavoidable)
           : (m.avoidability->avoidable ? s.too_close_avoidable : s.too_close_unavoidable));
  }
  x.pmean.push_back(m.planning_mean_ms);
  x.p99.push_back(m.planning_p99_ms);
}

/// One planner's summary from its rows.
PlannerSummary summarize_planner(const std::string& name, const std::vector<const EpisodeRow*>& rs, bool is_oracle,
                                 const std::map<std::size_t, double>& oracle_ttp) {
  PlannerSummary s;
  s.planner = name;
  s.kind = rs.front()->kind;
  s.oracle = is_oracle;
  s.episodes = rs.size();
  s.min_distance_m = std::numeric_limits<double>::infinity();
  Samples x;
  for (const EpisodeRow* r : rs) add_row(*r, oracle_ttp, x, s);
  s.goal = rate_of(x.goal, rs.size());
  s.collision = rate_of(x.collision, rs.size());
  s.timeout = rate_of(x.timeout, rs.size());
  s.too_close = rate_of(x.too_close, rs.size());
  s.comfortable = rate_of(x.comfortable, rs.size());
  s.passed = x.ttp.size();
  if (!x.ttp.empty()) {
    const MeanCi m = mean_ci(x.ttp);
    s.ttp_mean_s = m.mean;
    s.ttp_ci = m.ci;
    s.ttp_p10_s = percentile(x.ttp, 0.1);
    s.ttp_p50_s = percentile(x.ttp, 0.5);
    s.ttp_p90_s = percentile(x.ttp, 0.9);
  }
  s.paired = x.regret.size();
  if (!x.regret.empty()) {
    const MeanCi m = mean_ci(x.regret);
    s.regret_mean_s = m.mean;
    s.regret_ci = m.ci;
    s.regret_ratio = mean_ci(x.mine).mean / mean_ci(x.theirs).mean - 1.0;
  }
  s.hardest_braking_p90_mps2 = percentile(x.brake, 0.9);
  s.lon_jerk_p90_mps3 = percentile(x.jerk, 0.9);
  s.planning_mean_ms = mean_ci(x.pmean).mean;
  s.planning_p99_ms = percentile(x.p99, 0.99);
  return s;
}

}  // namespace

std::vector<PlannerSummary> summarize(const std::vector<EpisodeRow>& rows_in) {
  std::vector<EpisodeRow> rows = rows_in;
  std::sort(rows.begin(), rows.end(), [](const EpisodeRow& a, const EpisodeRow& b) { return a.episode < b.episode; });
  std::vector<std::string> order;
  std::map<std::string, std::vector<const EpisodeRow*>> by;
  std::string oracle;
  for (const EpisodeRow& r : rows) {
    if (!by.count(r.planner)) order.push_back(r.planner);
    by[r.planner].push_back(&r);
    if (r.oracle && oracle.empty()) oracle = r.planner;
  }
  std::map<std::size_t, double> oracle_ttp;  // scenario -> oracle's time to pass
  if (!oracle.empty()) {
    for (const EpisodeRow* r : by[oracle]) {
      if (r->metrics.outcome == sim::Outcome::goal && r->metrics.time_to_pass_s) oracle_ttp[r->scenario] = *r->metrics.time_to_pass_s;
    }
  }
  std::vector<PlannerSummary> out;
  for (const std::string& name : order) out.push_back(summarize_planner(name, by[name], name == oracle, oracle_ttp));
  return out;
}

namespace {
std::string num_or_empty(const std::optional<double>& v, int digits) {
  return v ? fmt::format("{:.{}f}", *v, digits) : std::string();
}
}  // namespace

std::string summary_csv(const std::vector<PlannerSummary>& ss, const std::vector<TwinPairing>* paired) {
  std::string out =
      "planner,kind,oracle,episodes,goal_rate,goal_lo,goal_hi,collision_rate,collision_lo,collision_hi,timeout_rate,"
      "timeout_lo,timeout_hi,too_close_rate,passed,ttp_mean_s,ttp_lo_s,ttp_hi_s,ttp_p10_s,ttp_p50_s,ttp_p90_s,paired,"
      "regret_mean_s,regret_lo_s,regret_hi_s,regret_ratio,min_distance_m,comfortable_rate,comfortable_lo,comfortable_hi,"
      "hardest_braking_p90_mps2,lon_jerk_p90_mps3,emergency_brakes,planning_mean_ms,planning_p99_ms,decisions";
  for (const auto& [rule, name] : scene::kOverrideNames) {
    if (rule != scene::Override::none) out += fmt::format(",overrides_{}", name);
  }
  out += ",collisions_avoidable,collisions_unavoidable,too_close_avoidable,too_close_unavoidable";
  if (paired) out += fmt::format(",{}", paired_csv_header());
  out += "\n";
  for (const PlannerSummary& s : ss) {
    out += fmt::format("{},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},", s.planner,
                       s.kind, s.oracle ? 1 : 0, s.episodes, s.goal.rate, s.goal.ci.lo, s.goal.ci.hi, s.collision.rate,
                       s.collision.ci.lo, s.collision.ci.hi, s.timeout.rate, s.timeout.ci.lo, s.timeout.ci.hi,
                       s.too_close.rate, s.passed);
    if (s.passed) {
      out += fmt::format("{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},", s.ttp_mean_s, s.ttp_ci.lo, s.ttp_ci.hi, s.ttp_p10_s,
                         s.ttp_p50_s, s.ttp_p90_s);
    } else {
      out += ",,,,,,";
    }
    out += fmt::format("{},{},{},{},{},{:.3f},{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{},{:.3f},{:.3f}", s.paired,
                       num_or_empty(s.regret_mean_s, 3), s.regret_ci ? fmt::format("{:.3f}", s.regret_ci->lo) : "",
                       s.regret_ci ? fmt::format("{:.3f}", s.regret_ci->hi) : "", num_or_empty(s.regret_ratio, 4),
                       s.min_distance_m, s.comfortable.rate, s.comfortable.ci.lo, s.comfortable.ci.hi,
                       s.hardest_braking_p90_mps2, s.lon_jerk_p90_mps3, s.emergency_brakes, s.planning_mean_ms,
                       s.planning_p99_ms);
    out += fmt::format(",{}", s.decisions);
    for (std::size_t k = 1; k < s.overrides.size(); ++k) out += fmt::format(",{}", s.overrides[k]);
    out += fmt::format(",{},{},{},{}", s.collisions_avoidable, s.collisions_unavoidable, s.too_close_avoidable, s.too_close_unavoidable);
    if (paired) out += fmt::format(",{}", paired_csv_cells(s.planner, *paired));
    out += "\n";
  }
  return out;
}

namespace {

/// How often each rule of the safety layer changed the search's decision, per planner with one.
std::string overrides_markdown(const std::vector<PlannerSummary>& ss) {
  std::string out = "\nDecisions the safety layer changed, by rule (docs/planner.md), of all decisions:\n\n| planner | decisions |";
  std::string rule_line = "|---|---:|";
  for (const auto& [rule, name] : scene::kOverrideNames) {
    if (rule == scene::Override::none) continue;
    out += fmt::format(" {} |", name);
    rule_line += "---:|";
  }
  out += "\n" + rule_line + "\n";
  bool any = false;
  for (const PlannerSummary& s : ss) {
    if (s.kind != "pomdp") continue;
    any = true;
    out += fmt::format("| {} | {} |", s.planner, s.decisions);
    for (std::size_t k = 1; k < s.overrides.size(); ++k) out += fmt::format(" {} |", s.overrides[k]);
    out += "\n";
  }
  return any ? out : std::string();
}

/// The avoidability check's verdicts, per planner, when any episode had a collision or a close call.
std::string avoidability_markdown(const std::vector<PlannerSummary>& ss) {
  std::string out =
      "\nCollisions and close calls (closer than the safe distance, no collision) by the omniscient avoidability check "
      "(docs/evaluation.md): avoidable when some ego motion within the physical limits, from the moment the vehicle "
      "became visible, kept clear of every vehicle's true motion.\n\n"
      "| planner | collisions avoidable | collisions unavoidable | too close, avoidable | too close, unavoidable |\n"
      "|---|---:|---:|---:|---:|\n";
  bool any = false;
  for (const PlannerSummary& s : ss) {
    any = any || s.collisions_avoidable + s.collisions_unavoidable + s.too_close_avoidable + s.too_close_unavoidable > 0;
    out += fmt::format("| {} | {} | {} | {} | {} |\n", s.planner, s.collisions_avoidable, s.collisions_unavoidable,
                       s.too_close_avoidable, s.too_close_unavoidable);
  }
  return any ? out : std::string();
}

}  // namespace

std::string summary_markdown(const std::vector<PlannerSummary>& ss, const std::string& title, std::size_t expected) {
  std::size_t n = 0;
  for (const auto& s : ss) n += s.episodes;
  std::string out = fmt::format("# {}\n\n", title);
  out += fmt::format("{} episodes", n);
  if (expected > 0) out += fmt::format(" of {}", expected);
  out += ". Rates with Wilson 95% intervals; time to pass (TTP) over the episodes that reached the goal, mean with a "
         "95% interval; regret: TTP minus the oracle's on the scenarios both passed.\n\n";
  out += "| planner | episodes | success % | collision % | timeout % | TTP mean s [95% CI] | TTP p10 / p50 / p90 s | "
         "regret vs oracle s (%) | min distance m | comfortable % | braking p90 m/s² | emergency brakes | planning mean / p99 ms |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto pct = [](const Rate& r) {
    return fmt::format("{:.1f} [{:.1f}, {:.1f}]", 100 * r.rate, 100 * r.ci.lo, 100 * r.ci.hi);
  };
  for (const PlannerSummary& s : ss) {
    std::string ttp = s.passed ? fmt::format("{:.2f} [{:.2f}, {:.2f}]", s.ttp_mean_s, s.ttp_ci.lo, s.ttp_ci.hi) : "–";
    std::string perc = s.passed ? fmt::format("{:.2f} / {:.2f} / {:.2f}", s.ttp_p10_s, s.ttp_p50_s, s.ttp_p90_s) : "–";
    std::string reg = s.oracle ? "(reference)"
                      : s.regret_mean_s ? fmt::format("{:+.2f} ({:+.1f}%)", *s.regret_mean_s, 100 * s.regret_ratio.value_or(0.0))
                                        : "–";
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} | {} | {:.2f} | {} | {:.2f} / {:.2f} |\n", s.planner,
                       s.episodes, pct(s.goal), pct(s.collision), pct(s.timeout), ttp, perc, reg, s.min_distance_m,
                       pct(s.comfortable), s.hardest_braking_p90_mps2, s.emergency_brakes, s.planning_mean_ms,
                       s.planning_p99_ms);
  }
  // Where a planner falls short of the targets (docs/evaluation.md).
  std::string notes;
  for (const PlannerSummary& s : ss) {
    if (s.collision.count > 0) {
      notes += fmt::format("- {}: {} collision(s) in {} episodes ({} avoidable).\n", s.planner, s.collision.count, s.episodes,
                           s.collisions_avoidable);
    }
    if (s.goal.rate < 0.99) notes += fmt::format("- {}: success {:.1f}% is below 99%.\n", s.planner, 100 * s.goal.rate);
    if (s.comfortable.rate < 0.95) {
      notes += fmt::format("- {}: {:.1f}% of the episodes within every comfort bound (below 95%).\n", s.planner, 100 * s.comfortable.rate);
    }
    if (s.regret_ratio && *s.regret_ratio > 0.15 && !s.oracle) {
      notes += fmt::format("- {}: time to pass {:.1f}% above the oracle's on {} paired scenarios (more than 15%).\n",
                           s.planner, 100 * *s.regret_ratio, s.paired);
    }
  }
  out += overrides_markdown(ss);
  out += avoidability_markdown(ss);
  if (!notes.empty()) out += "\nShort of the targets (zero collisions, success above 99%, 95% comfortable, TTP within 15% of the oracle):\n\n" + notes;
  return out;
}

std::string breakdown_markdown(const std::vector<EpisodeRow>& rows, const std::vector<PlannerSummary>& all) {
  const bool has_oracle = std::any_of(all.begin(), all.end(), [](const PlannerSummary& s) { return s.oracle; });
  std::string out;
  auto table = [&](const std::string& what, auto key) {
    std::map<std::string, std::vector<EpisodeRow>> groups;
    for (const EpisodeRow& r : rows) groups[key(r)].push_back(r);
    if (groups.size() < 2) return;
    std::vector<std::pair<std::string, std::vector<PlannerSummary>>> sums;
    for (const auto& [k, g] : groups) sums.emplace_back(k, summarize(g));
    out += fmt::format("\n### By {}\n\nTime to pass mean s{}; collisions after the slash when there are any.\n\n| planner |", what,
                       has_oracle ? " (regret against the oracle on the scenarios both passed in the group)" : "");
    for (const auto& [k, g] : sums) out += fmt::format(" {} |", k);
    out += "\n|---|";
    for (std::size_t i = 0; i < sums.size(); ++i) out += "---:|";
    out += "\n";
    for (const PlannerSummary& p : all) {
      out += fmt::format("| {} |", p.planner);
      for (const auto& [k, g] : sums) {
        const auto it = std::find_if(g.begin(), g.end(), [&](const PlannerSummary& s) { return s.planner == p.planner; });
        if (it == g.end()) {
          out += " – |";
          continue;
        }
        std::string cell = it->passed ? fmt::format("{:.2f}", it->ttp_mean_s) : "–";
        if (!it->oracle && it->regret_ratio) cell += fmt::format(" ({:+.1f}%)", 100 * *it->regret_ratio);
        if (it->collision.count > 0) cell += fmt::format(" / {}", it->collision.count);
        out += " " + cell + " |";
      }
      out += "\n";
    }
  };
  table("number of oncoming vehicles", [](const EpisodeRow& r) { return std::to_string(r.oncoming); });
  table("behaviour", [](const EpisodeRow& r) { return r.behaviour; });
  return out;
}

}  // namespace ctp::eval
