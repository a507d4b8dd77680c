#include "ctp/interaction/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "ctp/common/error.h"
#include "ctp/common/stats.h"

namespace ctp::interaction {

void AnalysisParams::validate() const {
  junction.validate();
  onset.validate();
  auto check = [](bool ok, const std::string& field, const std::string& expected, const std::string& got) {
    if (!ok) throw InvalidInputError("analysis." + field + ": expected " + expected + ", got " + got);
  };
  check(k >= 1 && k <= 20, "k", "an integer from 1 to 20", std::to_string(k));
  check(k_max >= k && k_max <= 20, "k_max", "an integer from k to 20", std::to_string(k_max));
  check(restarts >= 1 && restarts <= kMaxRestarts, "restarts", "an integer from 1 to " + std::to_string(kMaxRestarts), std::to_string(restarts));
  check(bootstrap_samples >= 0 && bootstrap_samples <= kMaxBootstrapSamples, "bootstrap_samples",
        "an integer from 0 to " + std::to_string(kMaxBootstrapSamples), std::to_string(bootstrap_samples));
  check(confidence > 0.0 && confidence < 1.0, "confidence", "a value in (0, 1)", std::to_string(confidence));
  check(evenness_tolerance > 0.0 && std::isfinite(evenness_tolerance), "evenness_tolerance", "a positive value",
        std::to_string(evenness_tolerance));
  check(min_onsets >= 1, "min_onsets", "an integer >= 1", std::to_string(min_onsets));
}

std::vector<LeftTurn> find_left_turns(const std::vector<maps::Junction>& junctions, const std::vector<Track>& tracks,
                                      const AnalysisParams& params) {
  params.validate();
  std::vector<LeftTurn> out;
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    for (const maps::Junction& junction : junctions) {
      const auto passage = find_passage(tracks[t], junction, params.junction);
      if (!passage) continue;
      const maps::Movement m = maps::make_movement(junction, passage->approach, passage->exit, params.junction);
      if (m.kind != maps::TurnKind::kLeft) continue;
      LeftTurn lt;
      lt.track = t;
      lt.junction = junction.index;
      lt.movement = m;
      lt.passage = *passage;
      const std::size_t begin = sample_before(tracks[t], passage->entry_sample, params.onset.search_before_entry_m);
      lt.onset = detect_onset(tracks[t], begin, passage->entry_sample, passage->exit_sample, /*left=*/true, params.onset);
      out.push_back(lt);
    }
  }
  return out;
}

std::vector<MovementCount> count_movements(const std::vector<maps::Junction>& junctions,
                                           const std::vector<Track>& tracks, const maps::JunctionParams& params) {
  std::map<std::string, MovementCount> counts;
  for (const Track& t : tracks) {
    for (const maps::Junction& junction : junctions) {
      const auto passage = find_passage(t, junction, params);
      if (!passage) continue;
      const maps::Movement m = maps::make_movement(junction, passage->approach, passage->exit, params);
      auto& c = counts[m.name];
      c.name = m.name;
      c.kind = m.kind;
      ++c.tracks;
    }
  }
  std::vector<MovementCount> out;
  for (auto& [name, c] : counts) out.push_back(c);
  return out;
}

TurnPoint measure_turn_point(const Track& track, const LeftTurn& turn, const MovementFrame& frame) {
  if (!turn.onset) throw InvalidInputError("measure_turn_point: the turn has no onset");
  TurnPoint p;
  p.file = track.file;
  p.track_id = track.track_id;
  p.movement = turn.movement.name;
  p.onset = turn.onset->position;
  p.distance_m = (p.onset - frame.A).dot(geometry::unit(frame.heading_rad));
  p.ratio = frame.L_m > 0.0 ? p.distance_m / frame.L_m : 0.0;
  p.time_s = turn.onset->time_s;
  p.peak_yaw_rate_radps = turn.onset->peak_signal;
  return p;
}

namespace {

PointSet features(const std::vector<TurnPoint>& pts, const std::vector<std::size_t>& idx, ClusterFeature f) {
  PointSet s;
  s.dim = f == ClusterFeature::kPosition ? 2 : 1;
  s.values.reserve(idx.size() * s.dim);
  for (std::size_t i : idx) {
    if (f == ClusterFeature::kPosition) {
      s.values.push_back(pts[i].onset.x);
      s.values.push_back(pts[i].onset.y);
    } else {
      s.values.push_back(pts[i].ratio);
    }
  }
  return s;
}

/// Centre ratios (mean member ratio) of a clustering, with the permutation that sorts them.
std::vector<double> sorted_centre_ratios(const std::vector<TurnPoint>& pts, const std::vector<std::size_t>& idx,
                                         const KMeansResult& r, std::vector<int>* order_out = nullptr) {
  const std::size_t k = r.centres.size();
  std::vector<double> sum(k, 0.0);
  std::vector<int> cnt(k, 0);
  for (std::size_t j = 0; j < idx.size(); ++j) {
    const auto c = static_cast<std::size_t>(r.labels[j]);
    sum[c] += pts[idx[j]].ratio;
    ++cnt[c];
  }
  std::vector<double> mean(k);
  for (std::size_t c = 0; c < k; ++c) mean[c] = cnt[c] > 0 ? sum[c] / cnt[c] : std::nan("");
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return mean[static_cast<std::size_t>(a)] < mean[static_cast<std::size_t>(b)]; });
  std::vector<double> out;
  for (int o : order) out.push_back(mean[static_cast<std::size_t>(o)]);
  if (order_out) *order_out = order;
  return out;
}

double relative_deviation(const std::vector<double>& centres) {
  std::vector<double> gaps;
  for (std::size_t i = 1; i < centres.size(); ++i) gaps.push_back(centres[i] - centres[i - 1]);
  const double m = mean(gaps);
  double dev = 0.0;
  for (double g : gaps) dev = std::max(dev, std::abs(g - m));
  return m > 0.0 ? dev / m : std::numeric_limits<double>::infinity();
}

/// k-means for every k from 1 to k_max (at most the number of points): the fit of each in
/// res.fits, the k of the highest silhouette in res.best_k; returns the fit of params.k.
KMeansResult fit_every_k(const PointSet& feats, const AnalysisParams& params, MovementResult& res) {
  KMeansParams kp;
  kp.seed = params.seed;
  kp.restarts = params.restarts;
  KMeansResult main_fit;
  double best_sil = -2.0;
  for (int k = 1; k <= params.k_max && static_cast<std::size_t>(k) <= feats.size(); ++k) {
    kp.k = k;
    KMeansResult r = kmeans(feats, kp);
    FitForK f;
    f.k = k;
    f.inertia = r.inertia;
    if (k >= 2) {
      f.silhouette = silhouette(feats, r.labels, k);
      if (*f.silhouette > best_sil) {
        best_sil = *f.silhouette;
        res.best_k = k;
      }
    }
    res.fits.push_back(f);
    if (k == params.k) main_fit = std::move(r);
  }
  return main_fit;
}

/// The clusters of `fit`, ordered by ratio: sets each point's cluster and fills res.clusters
/// (centres, sizes, spreads). Returns the centre ratios in that order.
std::vector<double> describe_clusters(const KMeansResult& fit, std::vector<TurnPoint>& points, MovementResult& res) {
  std::vector<std::size_t> all(points.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<int> order;
  const std::vector<double> centres = sorted_centre_ratios(points, all, fit, &order);
  std::vector<int> rank(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  res.clusters.resize(centres.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i].cluster = rank[static_cast<std::size_t>(fit.labels[i])];
  for (std::size_t c = 0; c < res.clusters.size(); ++c) {
    ClusterStat& s = res.clusters[c];
    double sr = 0.0, sr2 = 0.0, sd = 0.0, sd2 = 0.0;
    geometry::Vec2 pos;
    for (const TurnPoint& p : points) {
      if (p.cluster != static_cast<int>(c)) continue;
      ++s.size;
      sr += p.ratio;
      sr2 += p.ratio * p.ratio;
      sd += p.distance_m;
      sd2 += p.distance_m * p.distance_m;
      pos += p.onset;
    }
    const double m = std::max(s.size, 1);
    s.centre_ratio = sr / m;
    s.centre_distance_m = sd / m;
    s.centre_position = pos / m;
    s.spread_ratio = std::sqrt(std::max(0.0, sr2 / m - s.centre_ratio * s.centre_ratio));
    s.spread_m = std::sqrt(std::max(0.0, sd2 / m - s.centre_distance_m * s.centre_distance_m));
  }
  return centres;
}

/// Sorted centre ratios of the resampled fits (centres[j]: the j-th centre of every fit whose
/// clusters are all non-empty) and, for k >= 3, the relative deviation of their gaps.
struct Bootstrap {
  std::vector<std::vector<double>> centres;
  std::vector<double> deviations;
};

/// Resamples the onsets with replacement and re-clusters them with k = params.k (at most 3
/// restarts), from its own generator seeded by params.seed.
Bootstrap bootstrap(const std::vector<TurnPoint>& points, const AnalysisParams& params) {
  const std::size_t n = points.size();
  const auto k = static_cast<std::size_t>(params.k);
  Bootstrap out;
  out.centres.resize(k);
  Rng rng(params.seed ^ 0x5DEECE66DULL);
  KMeansParams bp;
  bp.k = params.k;
  bp.restarts = std::min(params.restarts, 3);
  for (int b = 0; b < params.bootstrap_samples; ++b) {
    std::vector<std::size_t> idx(n);
    for (auto& i : idx) i = rng.below(n);
    bp.seed = rng.next();
    const KMeansResult r = kmeans(features(points, idx, params.feature), bp);
    const std::vector<double> c = sorted_centre_ratios(points, idx, r);
    bool ok = true;
    for (double v : c) ok = ok && std::isfinite(v);
    if (!ok) continue;
    for (std::size_t j = 0; j < k; ++j) out.centres[j].push_back(c[j]);
    if (k >= 3) out.deviations.push_back(relative_deviation(c));
  }
  return out;
}

/// Evenness of the centres' spacing (k >= 3), its interval from the bootstrap deviations.
Spacing spacing(const std::vector<ClusterStat>& clusters, const std::vector<double>& centres,
                const std::vector<double>& boot_dev, double alpha, double evenness_tolerance) {
  Spacing sp;
  for (std::size_t j = 1; j < clusters.size(); ++j) {
    sp.gaps.push_back(clusters[j].centre_ratio - clusters[j - 1].centre_ratio);
  }
  sp.relative_deviation = relative_deviation(centres);
  sp.ci_low = boot_dev.empty() ? sp.relative_deviation : percentile(boot_dev, alpha);
  sp.ci_high = boot_dev.empty() ? sp.relative_deviation : percentile(boot_dev, 1.0 - alpha);
  if (sp.ci_high <= evenness_tolerance) {
    sp.verdict = SpacingVerdict::kEven;
  } else if (sp.ci_low > evenness_tolerance) {
    sp.verdict = SpacingVerdict::kUneven;
  } else {
    sp.verdict = SpacingVerdict::kInconclusive;
  }
  return sp;
}

/// What the result shows, in plain words: the ratios, the silhouettes, the spacing.
std::string summary_text(const MovementResult& res, const AnalysisParams& params) {
  std::string s = fmt::format("{}: {} left turn(s), {} onset(s), L = {:.1f} m. k = {} critical ratios:", res.name,
                              res.left_turns, res.onsets, res.frame.L_m, params.k);
  for (const auto& c : res.clusters) {
    s += fmt::format(" {:.2f} [{:.2f}, {:.2f}] (n = {})", c.centre_ratio, c.ci_low, c.ci_high, c.size);
  }
  s += ".";
  const FitForK* chosen = nullptr;
  const FitForK* best = nullptr;
  for (const auto& f : res.fits) {
    if (f.k == params.k) chosen = &f;
    if (f.k == res.best_k) best = &f;
  }
  if (best != nullptr && chosen != nullptr && chosen->silhouette) {
    if (res.best_k == params.k) {
      s += fmt::format(" The silhouette is highest at k = {} ({:.3f}).", params.k, *chosen->silhouette);
    } else {
      s += fmt::format(" The silhouette is highest at k = {} ({:.3f}), not at k = {} ({:.3f}): the data does not single "
                       "out {} clusters.",
                       res.best_k, best->silhouette.value_or(0.0), params.k, *chosen->silhouette, params.k);
    }
    if (*chosen->silhouette < 0.5) {
      s += fmt::format(" A silhouette of {:.2f} means weakly separated clusters.", *chosen->silhouette);
    }
  }
  if (res.spacing) {
    s += fmt::format(
        " Spacing: relative deviation of the gaps {:.2f} [{:.2f}, {:.2f}] against a tolerance of {:.2f}: {}.",
        res.spacing->relative_deviation, res.spacing->ci_low, res.spacing->ci_high, params.evenness_tolerance,
        res.spacing->verdict == SpacingVerdict::kEven     ? "evenly spaced (the paper's isometric pattern)"
        : res.spacing->verdict == SpacingVerdict::kUneven ? "not evenly spaced"
                                                          : "the data cannot tell whether the spacing is even");
  }
  return s;
}

}  // namespace

MovementResult analyze_movement(const std::string& name, int junction, const MovementFrame& frame, int left_turns,
                                std::vector<TurnPoint>& points, const AnalysisParams& params) {
  params.validate();
  MovementResult res;
  res.name = name;
  res.junction = junction;
  res.frame = frame;
  res.left_turns = left_turns;
  res.onsets = static_cast<int>(points.size());
  const std::size_t n = points.size();
  if (n < static_cast<std::size_t>(std::max(params.min_onsets, params.k))) {
    res.summary = fmt::format("{}: {} left turn(s), {} onset(s): too few to cluster (need {}).", name, left_turns, n,
                              std::max(params.min_onsets, params.k));
    return res;
  }
  res.clustered = true;
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  const KMeansResult main_fit = fit_every_k(features(points, all, params.feature), params, res);
  const std::vector<double> centres = describe_clusters(main_fit, points, res);
  const Bootstrap boot = bootstrap(points, params);
  const double alpha = (1.0 - params.confidence) / 2.0;
  for (std::size_t j = 0; j < res.clusters.size(); ++j) {
    ClusterStat& c = res.clusters[j];
    c.ci_low = boot.centres[j].empty() ? c.centre_ratio : percentile(boot.centres[j], alpha);
    c.ci_high = boot.centres[j].empty() ? c.centre_ratio : percentile(boot.centres[j], 1.0 - alpha);
  }
  if (res.clusters.size() >= 3) {
    res.spacing = spacing(res.clusters, centres, boot.deviations, alpha, params.evenness_tolerance);
  }
  res.summary = summary_text(res, params);
  return res;
}

LaneletCoverage lanelet_coverage(const maps::LaneletMap& map, const std::vector<Track>& tracks) {
  LaneletCoverage c;
  for (const Track& t : tracks) {
    for (const TrackSample& s : t.samples) {
      ++c.positions;
      if (map.find_lanelet(s.position) >= 0) ++c.inside;
    }
  }
  return c;
}

}  // namespace ctp::interaction
