#include "ctp/replay/summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "ctp/common/stats.h"
#include "ctp/pomdp/rng.h"

namespace ctp::replay {

namespace {

/// A 95 % percentile-bootstrap interval of the median (fixed seed: the same rows, the same interval).
std::pair<double, double> median_interval(const std::vector<double>& d) {
  constexpr int kResamples = 2000;
  pomdp::Rng rng(20260101);
  std::vector<double> medians, sample(d.size());
  for (int b = 0; b < kResamples; ++b) {
    for (double& x : sample) x = d[rng.below(static_cast<std::uint32_t>(d.size()))];
    medians.push_back(percentile(sample, 0.5));
  }
  return {percentile(medians, 0.025), percentile(medians, 0.975)};
}

ReplaySummary summarize_one(const std::string& planner, const std::string& movement, const std::string& kind,
                            const std::vector<const ReplayRow*>& rows, const std::map<std::size_t, double>& oracle_ttp) {
  ReplaySummary s;
  s.planner = planner;
  s.movement = movement;
  s.episode_kind = kind;
  std::vector<double> ttp, diff, ratio, stop_s, stopped_diff;
  std::size_t comfortable = 0, drivable = 0;
  for (const ReplayRow* r : rows) {
    const ReplayMetrics& m = r->metrics;
    ++s.episodes;
    if (m.stopped) {
      ++s.stop_required;
      s.stopped += *m.stopped;
      if (*m.stopped) stop_s.push_back(m.stop_s);
    }
    const bool recorded = r->episode_kind == EpisodeKind::recorded_turn;  // only a recorded turn has a human to pair with
    if (recorded && m.time_to_pass_s && r->human_time_to_pass_s && r->human_stopped.value_or(false)) {
      stopped_diff.push_back(*m.time_to_pass_s - *r->human_time_to_pass_s);
    }
    s.goals += m.outcome == sim::Outcome::goal;
    s.timeouts += m.outcome == sim::Outcome::timeout;
    s.at_fault += m.collision == CollisionKind::at_fault;
    s.not_at_fault += m.collision != CollisionKind::none && m.collision != CollisionKind::at_fault;
    s.too_close += m.too_close;
    comfortable += r->comfortable;
    drivable += m.offroad_samples == 0;
    s.planning_max_ms = std::max(s.planning_max_ms, r->planning_max_ms);
    if (m.time_to_pass_s) ttp.push_back(*m.time_to_pass_s);
    if (recorded && m.time_to_pass_s && r->human_time_to_pass_s) diff.push_back(*m.time_to_pass_s - *r->human_time_to_pass_s);
    if (const auto o = oracle_ttp.find(r->replay_episode); m.time_to_pass_s && o != oracle_ttp.end() && o->second > 0.0) {
      ratio.push_back(*m.time_to_pass_s / o->second - 1.0);
    }
  }
  if (!ttp.empty()) s.time_to_pass_median_s = percentile(ttp, 0.5);
  s.pairs = diff.size();
  if (!diff.empty()) {
    s.vs_human_median_s = percentile(diff, 0.5);
    const auto [lo, hi] = median_interval(diff);
    s.vs_human_lo_s = lo;
    s.vs_human_hi_s = hi;
  }
  if (!ratio.empty()) s.vs_oracle_median = percentile(ratio, 0.5);
  if (!stop_s.empty()) s.stop_median_s = percentile(stop_s, 0.5);
  s.stopped_pairs = stopped_diff.size();
  if (!stopped_diff.empty()) s.vs_stopped_human_median_s = percentile(stopped_diff, 0.5);
  if (s.episodes > 0) {
    s.comfortable_share = static_cast<double>(comfortable) / static_cast<double>(s.episodes);
    s.drivable_share = static_cast<double>(drivable) / static_cast<double>(s.episodes);
  }
  return s;
}

/// The human reference: one row per recorded turn, the driver's own time.
ReplaySummary human_summary(const std::string& movement, const std::string& kind, const std::vector<const ReplayRow*>& rows) {
  ReplaySummary s;
  s.planner = "human";
  s.movement = movement;
  s.episode_kind = kind;
  std::set<std::size_t> seen;
  std::vector<double> ttp, stop_s;
  for (const ReplayRow* r : rows) {
    if (r->episode_kind != EpisodeKind::recorded_turn || !seen.insert(r->replay_episode).second) continue;
    ++s.episodes;
    if (r->human_time_to_pass_s) ttp.push_back(*r->human_time_to_pass_s);
    if (r->human_stopped) {
      ++s.stop_required;
      s.stopped += *r->human_stopped;
      if (*r->human_stopped) stop_s.push_back(r->human_stop_s);
    }
  }
  s.goals = ttp.size();
  if (!ttp.empty()) s.time_to_pass_median_s = percentile(ttp, 0.5);
  if (!stop_s.empty()) s.stop_median_s = percentile(stop_s, 0.5);
  return s;
}

}  // namespace

std::vector<ReplaySummary> summarize_replay(const std::vector<ReplayRow>& rows) {
  std::vector<std::string> planners, movements{"all"};
  std::map<std::string, std::set<EpisodeKind>> present;  // per movement ("all": every one)
  std::map<std::size_t, double> oracle_ttp;
  for (const ReplayRow& r : rows) {
    if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
    if (std::find(movements.begin(), movements.end(), r.movement) == movements.end()) movements.push_back(r.movement);
    if (r.oracle && r.metrics.time_to_pass_s) oracle_ttp[r.replay_episode] = *r.metrics.time_to_pass_s;
    present["all"].insert(r.episode_kind);
    present[r.movement].insert(r.episode_kind);
  }
  std::vector<ReplaySummary> out;
  for (const std::string& mv : movements) {
    // Both kinds together first where the movement has both, then each kind alone.
    std::vector<std::optional<EpisodeKind>> kinds;
    if (present[mv].size() > 1) kinds.push_back(std::nullopt);
    for (EpisodeKind k : present[mv]) kinds.push_back(k);
    if (kinds.empty()) kinds.push_back(EpisodeKind::recorded_turn);
    for (const std::optional<EpisodeKind>& kind : kinds) {
      const std::string kind_name = kind ? std::string(name_of(*kind)) : "all";
      std::vector<const ReplayRow*> sel;
      for (const ReplayRow& r : rows) {
        if ((mv == "all" || r.movement == mv) && (!kind || r.episode_kind == *kind)) sel.push_back(&r);
      }
      if (sel.empty() && mv != "all") continue;
      if (kind != EpisodeKind::inserted) {
        ReplaySummary human = human_summary(mv, kind_name, sel);
        if (human.episodes > 0 || mv == "all") out.push_back(std::move(human));
      }
      for (const std::string& p : planners) {
        std::vector<const ReplayRow*> of_planner;
        for (const ReplayRow* r : sel) {
          if (r->planner == p) of_planner.push_back(r);
        }
        out.push_back(summarize_one(p, mv, kind_name, of_planner, oracle_ttp));
      }
    }
  }
  return out;
}

namespace {

std::string num(const std::optional<double>& v, const char* fmt_spec = "{:.2f}") {
  return v ? fmt::format(fmt::runtime(fmt_spec), *v) : "";
}

}  // namespace

std::string replay_summary_csv(const std::vector<ReplaySummary>& s) {
  std::string out =
      "planner,movement,episode_kind,episodes,goals,at_fault,not_at_fault,timeouts,too_close,time_to_pass_median_s,pairs,vs_human_median_s,"
      "vs_human_lo_s,vs_human_hi_s,vs_oracle_median,comfortable_share,drivable_share,planning_max_ms,stop_required,stopped,"
      "stop_median_s,stopped_pairs,vs_stopped_human_median_s\n";
  for (const ReplaySummary& r : s) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.4f},{:.4f},{:.2f},{},{},{},{},{}\n", r.planner, r.movement, r.episode_kind, r.episodes,
                       r.goals, r.at_fault, r.not_at_fault, r.timeouts, r.too_close, num(r.time_to_pass_median_s, "{:.3f}"), r.pairs,
                       num(r.vs_human_median_s, "{:.3f}"), num(r.vs_human_lo_s, "{:.3f}"), num(r.vs_human_hi_s, "{:.3f}"),
                       num(r.vs_oracle_median, "{:.4f}"), r.comfortable_share, r.drivable_share, r.planning_max_ms, r.stop_required,
                       r.stopped, num(r.stop_median_s, "{:.3f}"), r.stopped_pairs, num(r.vs_stopped_human_median_s, "{:.3f}"));
  }
  return out;
}

std::string replay_summary_markdown(const std::vector<ReplaySummary>& s, const std::vector<ReplayRow>& rows, const std::string& title,
                                    std::size_t unclassified) {
  std::set<std::size_t> recorded, inserted;
  for (const ReplayRow& r : rows) (r.episode_kind == EpisodeKind::inserted ? inserted : recorded).insert(r.replay_episode);
  std::string out = fmt::format("# {}\n\n{} episodes ({} recorded left turns replaced by the ego, {} with the ego inserted among the "
                                "recorded traffic); {} recorded tracks without a movement or an episode (unclassified.csv, with the "
                                "reason). Inserted episodes have no human to compare with: the paired columns use the recorded turns.\n\n",
                                title, rows.size(), recorded.size(), inserted.size(), unclassified);
  out += "| planner | movement | episodes of | episodes | goal | at-fault collisions | other collisions | timeouts | too close | time to pass median, s "
         "| minus the human's, median s [95 % interval] (pairs) | vs oracle, median | comfortable | drivable | slowest decision, ms "
         "| full stop at the line: made / required (median stopped, s) | minus the human's where it stopped, median s (pairs) |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ReplaySummary& r : s) {
    const bool human = r.planner == "human";
    const std::string stops = r.stop_required == 0 ? std::string("no stop required")
                                                   : fmt::format("{} / {} ({})", r.stopped, r.stop_required, num(r.stop_median_s));
    const std::string vs_stopped =
        r.vs_stopped_human_median_s ? fmt::format("{:+.2f} ({})", *r.vs_stopped_human_median_s, r.stopped_pairs) : "";
    const std::string paired = r.vs_human_median_s ? fmt::format("{:+.2f} [{:+.2f}, {:+.2f}] ({})", *r.vs_human_median_s, *r.vs_human_lo_s,
                                                                 *r.vs_human_hi_s, r.pairs)
                                                   : "";
    const std::string oracle = r.vs_oracle_median ? fmt::format("{:+.1f} %", 100.0 * *r.vs_oracle_median) : "";
    if (human) {
      out += fmt::format("| human (recorded) | {} | {} | {} | {} | | | | | {} | | | | | | {} | |\n", r.movement, r.episode_kind, r.episodes, r.goals,
                         num(r.time_to_pass_median_s), stops);
      continue;
    }
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1f} % | {:.1f} % | {:.1f} | {} | {} |\n", r.planner,
                       r.movement, r.episode_kind, r.episodes, r.goals, r.at_fault, r.not_at_fault, r.timeouts, r.too_close, num(r.time_to_pass_median_s),
                       paired, oracle, 100.0 * r.comfortable_share, 100.0 * r.drivable_share, r.planning_max_ms, stops, vs_stopped);
  }
  return out;
}

}  // namespace ctp::replay
