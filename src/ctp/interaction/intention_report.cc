// The files of `ctp intentions`: intentions.csv, scores.csv and the Markdown summary
// (declared in intention_eval.h).

#include <fmt/format.h>

#include <filesystem>

#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"
#include "ctp/interaction/intention_eval.h"

namespace ctp::interaction {

void write_atomically(const std::string& path, const std::string& text) { write_file_atomic(path, text); }

namespace {

std::string probs_text(const IntentionProbs& p) { return fmt::format("{:.6g},{:.6g},{:.6g}", p[0], p[1], p[2]); }

std::string top_name(const IntentionProbs& p, const std::array<bool, scene::kNumIntentions>& possible) {
  std::size_t best = 3;
  for (std::size_t k = 0; k < scene::kNumIntentions; ++k) {
    if (possible[k] && (best == 3 || p[k] > p[best])) best = k;
  }
  return std::string(intersection::to_string(intersection::kIntentions[best]));
}

const CheckpointScore* score_at(const IntentionEvaluation& e, CheckpointAxis axis, double at) {
  for (const CheckpointScore& s : e.scores) {
    if (s.checkpoint.axis == axis && s.checkpoint.at == at) return &s;
  }
  return nullptr;
}

std::string scores_table(const IntentionEvaluation& e, CheckpointAxis axis) {
  const bool dist = axis == CheckpointAxis::distance;
  std::string md = fmt::format("| {} | vehicles | accuracy: filter | prior | nearest route | log loss (nats): filter | prior | nearest route "
                               "| calibration error: filter | prior | nearest route |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
                               dist ? "distance before the stop line, m (negative: past it)" : "time before crossing the stop line, s");
  for (const CheckpointScore& s : e.scores) {
    if (s.checkpoint.axis != axis) continue;
    if (s.vehicles == 0) {
      md += fmt::format("| {:g} | 0 | | | | | | | | | |\n", s.checkpoint.at);
      continue;
    }
    const auto& f = s.score[0];
    const auto& p = s.score[1];
    const auto& n = s.score[2];
    md += fmt::format("| {:g} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |\n", s.checkpoint.at,
                      s.vehicles, f.accuracy, p.accuracy, n.accuracy, f.log_loss, p.log_loss, n.log_loss, f.calibration_error,
                      p.calibration_error, n.calibration_error);
  }
  return md;
}

std::string reliability_table(const IntentionEvaluation& e, const Checkpoint& c) {
  std::string md = "| predicted probability | filter: n | mean p | observed | prior: n | mean p | observed | nearest route: n | mean p | observed |\n"
                   "|---|---|---|---|---|---|---|---|---|---|\n";
  std::array<std::vector<ReliabilityBin>, kNumPredictors> bins;
  for (int q = 0; q < kNumPredictors; ++q) {
    bins[static_cast<std::size_t>(q)] = reliability_bins(outcomes_at(e.vehicles, c, static_cast<Predictor>(q)), 10);
  }
  for (std::size_t b = 0; b < bins[0].size(); ++b) {
    md += fmt::format("| {:.1f} to {:.1f} |", bins[0][b].p_lo, bins[0][b].p_hi);
    for (const auto& pb : bins) {
      const ReliabilityBin& r = pb[b];
      md += r.count == 0 ? " 0 | | |" : fmt::format(" {} | {:.3f} | {:.3f} |", r.count, r.mean_p, r.frequency);
    }
    md += "\n";
  }
  return md;
}

/// Per approach: its exits and the three predictors' accuracy at the stop line and 10 m past it.
std::string approaches_table(const IntentionEvaluation& e) {
  std::string md = "| junction | approach | observed on the site of | arm | oncoming | vehicles | left / straight / right "
                   "| accuracy at the stop line: filter / prior / nearest | 10 m past it: filter / prior / nearest |\n"
                   "|---|---|---|---|---|---|---|---|---|\n";
  for (const ApproachSite& a : e.approaches) {
    std::vector<EvaluatedVehicle> mine;
    std::array<int, scene::kNumIntentions> exits{};
    for (const EvaluatedVehicle& v : e.vehicles) {
      if (v.movement != a.movement || v.arm != a.arm) continue;
      mine.push_back(v);
      ++exits[static_cast<std::size_t>(v.truth)];
    }
    auto acc = [&](double at) {
      const CheckpointScore s = score_checkpoint(mine, {CheckpointAxis::distance, at});
      if (s.vehicles == 0) return std::string("no vehicle");
      return fmt::format("{:.3f} / {:.3f} / {:.3f} ({})", s.score[0].accuracy, s.score[1].accuracy, s.score[2].accuracy, s.vehicles);
    };
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} / {} / {} | {} | {} |\n", a.junction, a.approach, a.movement,
                      intersection::to_string(a.arm), a.oncoming ? "yes" : "no", a.vehicles, exits[0], exits[1], exits[2], acc(0.0),
                      acc(-10.0));
  }
  return md;
}

/// The target: at the stop line the true exit most probable for >= 90 % of vehicles, and the
/// filter more accurate than both baselines at every distance.
std::string verdict(const IntentionEvaluation& e) {
  const CheckpointScore* line = score_at(e, CheckpointAxis::distance, 0.0);
  if (line == nullptr || line->vehicles == 0) return "Target: not measurable (no vehicle reached its stop line).\n";
  const double acc = line->score[0].accuracy;
  std::string worse;
  for (const CheckpointScore& s : e.scores) {
    if (s.checkpoint.axis != CheckpointAxis::distance || s.vehicles == 0) continue;
    if (!(s.score[0].accuracy > s.score[1].accuracy && s.score[0].accuracy > s.score[2].accuracy)) {
      worse += fmt::format("{}{:g} m", worse.empty() ? "" : ", ", s.checkpoint.at);
    }
  }
  return fmt::format("Target (at the stop line the true exit most probable for >= 90 % of vehicles; better than both baselines at every "
                     "distance): at the stop line {:.1f} % ({}), {}; {}.\n",
                     100.0 * acc, acc >= 0.9 ? "met" : "missed", line->vehicles == 1 ? "1 vehicle" : fmt::format("{} vehicles", line->vehicles),
                     worse.empty() ? "better than both baselines at every distance (met)"
                                   : "not better than both baselines at " + worse + " (missed)");
}

}  // namespace

void write_intentions_csv(const std::string& path, const IntentionEvaluation& e, const std::vector<Track>& tracks) {
  std::string csv =
      "file,track_id,movement,arm,passage,truth,axis,at,sample,distance_m,time_to_line_s,speed_mps,"
      "filter_left,filter_straight,filter_right,prior_left,prior_straight,prior_right,nearest_left,nearest_straight,nearest_right,"
      "p_true_filter,p_true_prior,p_true_nearest,top_filter,top_prior,top_nearest\n";
  const std::vector<Checkpoint> checkpoints = default_checkpoints();
  for (const EvaluatedVehicle& v : e.vehicles) {
    const Track& t = tracks.at(v.track);
    for (const Checkpoint& c : checkpoints) {
      const auto k = snapshot_at(v.snapshots, c);
      if (!k) continue;
      const IntentionSnapshot& s = v.snapshots[*k];
      const auto truth = static_cast<std::size_t>(v.truth);
      csv += fmt::format("{},{},{},{},{},{},{},{:g},{},{:.3f},{:.2f},{:.3f},{},{},{},{:.6g},{:.6g},{:.6g},{},{},{}\n", t.file, t.track_id,
                         v.movement, intersection::to_string(v.arm), v.passage, intersection::to_string(intersection::kIntentions[truth]),
                         name_of(c.axis), c.at, s.sample, s.distance_m, s.time_to_line_s, s.speed_mps, probs_text(s.p[0]),
                         probs_text(s.p[1]), probs_text(s.p[2]), s.p[0][truth], s.p[1][truth], s.p[2][truth], top_name(s.p[0], v.possible),
                         top_name(s.p[1], v.possible), top_name(s.p[2], v.possible));
    }
  }
  write_atomically(path, csv);
}

void write_scores_csv(const std::string& path, const IntentionEvaluation& e) {
  std::string csv = "axis,at,vehicles";
  for (const auto& n : kPredictorNames) csv += fmt::format(",{0}_accuracy,{0}_log_loss,{0}_calibration_error", n.name);
  csv += "\n";
  for (const CheckpointScore& s : e.scores) {
    csv += fmt::format("{},{:g},{}", name_of(s.checkpoint.axis), s.checkpoint.at, s.vehicles);
    for (const PredictorScore& p : s.score) csv += fmt::format(",{:.6f},{:.6f},{:.6f}", p.accuracy, p.log_loss, p.calibration_error);
    csv += "\n";
  }
  write_atomically(path, csv);
}

std::string intentions_summary_md(const IntentionEvaluation& e, const leftturn::FilterParams& filter,
                                  const IntentionEvalParams& params, const std::string& map_file) {
  std::string md = fmt::format("# Intention prediction on recorded drivers: {}\n\n", map_file);
  md += fmt::format("Routes: {}. ", params.routes == RouteSource::site ? "the map site's (the planner's: one entry pose per arm)"
                                                                          : "per entry lane: each vehicle on the routes of the lane it is in where first observed");
  md += fmt::format("{} tracks, {} vehicles observed. Filter: lateral_sigma_m {:g}, switch_prob {:g}, min_prob {:g}, prior weights "
                    "left / straight / right {:g} / {:g} / {:g}; observed every {:g} s "
                    "from {:g} m before the stop line; nearest route: lateral sigma {:g} m, heading sigma {:g} rad; prior: recorded "
                    "exit frequencies per approach + {:g}.\n\n",
                    e.tracks, e.vehicles.size(), filter.lateral_sigma_m, filter.switch_prob, filter.min_prob, params.filter_prior_left,
                    params.filter_prior_straight, params.filter_prior_right, params.observe_step_s,
                    params.start_distance_m, params.nearest_lateral_sigma_m, params.nearest_heading_sigma_rad, params.prior_pseudo_count);
  md += verdict(e) + "\n";
  md += "## By distance to the stop line\n\nEach vehicle counted once per row, when it first reaches that distance.\n\n";
  md += scores_table(e, CheckpointAxis::distance);
  md += "\n## By time before the stop line\n\n" + scores_table(e, CheckpointAxis::time);
  md += "\n## Reliability at the stop line (every vehicle and possible exit)\n\n";
  md += reliability_table(e, {CheckpointAxis::distance, 0.0});
  md += "\n## Approaches\n\n" + approaches_table(e);
  md += "\n## Left out\n\n";
  for (const auto& [why, n] : e.skipped) md += fmt::format("- {}: {}\n", why, n);
  for (const std::string& n : e.notes) md += "- " + n + "\n";
  return md;
}

}  // namespace ctp::interaction
