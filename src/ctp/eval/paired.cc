#include "ctp/eval/paired.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "ctp/common/error.h"
#include "ctp/common/stats.h"
#include "ctp/common/text_file.h"
#include "ctp/pomdp/rng.h"

namespace ctp::eval {

namespace {

/// A planner's first episode without what tells twins apart (its name and its paths).
nlohmann::json without_paths(nlohmann::json e) {
  e.erase("name");
  if (e.contains("planner") && e["planner"].is_object()) e["planner"].erase("paths");
  return e;
}

}  // namespace

std::vector<Twin> twins_from_fingerprint(const std::string& text, const std::string& where) {
  std::vector<Twin> out;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
    const auto& ps = j.at("planners");
    auto paths_of = [&](std::size_t i) { return ps[i].at("first_episode").at("planner").at("paths").get<std::string>(); };
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps[i].at("kind") != "pomdp" || paths_of(i) != "ctp") continue;
      const nlohmann::json mine = without_paths(ps[i].at("first_episode"));
      // One twin per single-path family, the road-geometry baseline before the paper's stop-line one.
      for (const char* family : kTwinPaths) {
        for (std::size_t b = 0; b < ps.size(); ++b) {
          if (ps[b].at("kind") != "pomdp" || paths_of(b) != family || without_paths(ps[b].at("first_episode")) != mine) continue;
          out.push_back({ps[i].at("name").get<std::string>(), ps[b].at("name").get<std::string>(), family});
          break;
        }
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(where + ": expected a sweep description written by ctp sweep (" + e.what() + ")");
  }
  return out;
}

std::vector<Twin> twins_in(const std::string& dir) {
  const std::filesystem::path f = std::filesystem::path(dir) / "sweep.json";
  if (!std::filesystem::exists(f)) return {};
  return twins_from_fingerprint(read_text_file(f, "the sweep's description", kMaxJsonBytes), f.string());
}

std::optional<double> PairedScenario::diff_s() const {
  if (!ours_ttp_s || !baseline_ttp_s) return std::nullopt;
  return *ours_ttp_s - *baseline_ttp_s;
}

std::vector<PairedScenario> pair_rows(const std::vector<EpisodeRow>& rows, const Twin& t) {
  std::map<std::size_t, const EpisodeRow*> ours, base;
  for (const EpisodeRow& r : rows) {
    if (r.planner == t.ours) ours[r.scenario] = &r;
    if (r.planner == t.baseline) base[r.scenario] = &r;
  }
  auto ttp = [](const EpisodeRow& r) -> std::optional<double> {
    if (r.metrics.outcome != sim::Outcome::goal) return std::nullopt;
    return r.metrics.time_to_pass_s;
  };
  std::vector<PairedScenario> out;
  for (const auto& [k, a] : ours) {
    const auto it = base.find(k);
    if (it == base.end()) continue;
    const EpisodeRow& b = *it->second;
    out.push_back({k, a->oncoming, a->intention, a->speed_mps, a->gap_m, a->intersection, ttp(*a), ttp(b),
                   a->metrics.outcome == sim::Outcome::collision, b.metrics.outcome == sim::Outcome::collision});
  }
  return out;
}

Interval bootstrap_mean_ci(const std::vector<double>& d, int resamples) {
  if (d.empty()) return {};
  // splitmix64 with a fixed seed: the same differences give the same interval on every platform.
  std::uint64_t state = 0x5eed2025ULL;
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double sum = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) sum += d[pomdp::splitmix64(state) % d.size()];
    m = sum / static_cast<double>(d.size());
  }
  return {percentile(means, 0.025), percentile(means, 0.975)};
}

PairedComparison compare_paired(const std::vector<PairedScenario>& ss, const Twin& t) {
  PairedComparison c;
  c.twin = t;
  c.scenarios = ss.size();
  std::vector<double> d;
  for (const PairedScenario& s : ss) {
    c.ours_collisions += s.ours_collided;
    c.baseline_collisions += s.baseline_collided;
    c.ours_only_failed += !s.ours_ttp_s && s.baseline_ttp_s;
    c.baseline_only_failed += s.ours_ttp_s && !s.baseline_ttp_s;
    const auto x = s.diff_s();
    if (!x) continue;
    d.push_back(*x);
    if (*x < -kTie_s) {
      ++c.ours_wins;
    } else if (*x > kTie_s) {
      ++c.baseline_wins;
    } else {
      ++c.ties;
    }
  }
  c.pairs = d.size();
  c.diff_mean_s = mean(d);
  if (!d.empty()) c.diff_ci = bootstrap_mean_ci(d);
  return c;
}

std::vector<TwinPairing> pair_twins(const std::vector<EpisodeRow>& rows, const std::vector<Twin>& twins) {
  std::vector<TwinPairing> out;
  for (const Twin& t : twins) {
    std::vector<PairedScenario> ss = pair_rows(rows, t);
    PairedComparison all = compare_paired(ss, t);
    out.push_back({std::move(ss), std::move(all)});
  }
  return out;
}

std::vector<PairedScenario> waiting_for_straight(const std::vector<PairedScenario>& ss) {
  std::map<std::string, double> quickest;  // intersection -> quickest baseline pass
  for (const PairedScenario& s : ss) {
    if (!s.baseline_ttp_s) continue;
    const auto it = quickest.find(s.intersection);
    if (it == quickest.end() || *s.baseline_ttp_s < it->second) quickest[s.intersection] = *s.baseline_ttp_s;
  }
  std::vector<PairedScenario> out;
  for (const PairedScenario& s : ss) {
    if (s.intention == "straight" && s.baseline_ttp_s && *s.baseline_ttp_s >= quickest[s.intersection] + 1.0) out.push_back(s);
  }
  return out;
}

namespace {

std::string pct(std::size_t k, std::size_t n) { return n ? fmt::format("{:.1f}", 100.0 * static_cast<double>(k) / static_cast<double>(n)) : "–"; }

/// One line of a comparison table: pairs, mean difference [interval], win shares, collisions.
std::string comparison_line(const std::string& label, const PairedComparison& c) {
  const std::string mean = c.pairs ? fmt::format("{:+.2f} [{:+.2f}, {:+.2f}]", c.diff_mean_s, c.diff_ci.lo, c.diff_ci.hi) : "–";
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} / {} |\n", label, c.pairs, mean, pct(c.ours_wins, c.pairs),
                     pct(c.ties, c.pairs), pct(c.baseline_wins, c.pairs), pct(c.ours_wins + c.ties, c.pairs), c.ours_collisions,
                     c.baseline_collisions);
}

constexpr const char* kTableHead =
    "| {} | pairs | ours - baseline s [95% CI] | ours wins % | ties % | baseline wins % | ours not slower % | collisions ours / "
    "baseline |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";

/// A group of scenarios: its order (a number, or 0 for names) and its label.
using GroupKey = std::pair<double, std::string>;

/// Where each wins, by one property of the scenarios (nothing when it takes one value).
std::string by_group(const std::vector<PairedScenario>& ss, const Twin& t, const std::string& what,
                     const std::function<GroupKey(const PairedScenario&)>& key) {
  std::map<GroupKey, std::vector<PairedScenario>> groups;
  for (const PairedScenario& s : ss) groups[key(s)].push_back(s);
  if (groups.size() < 2) return {};
  std::string out = fmt::format("\n{}", fmt::format(fmt::runtime(kTableHead), what));
  for (const auto& [k, g] : groups) out += comparison_line(k.second, compare_paired(g, t));
  return out;
}

GroupKey number_key(double x) { return {x, fmt::format("{:g}", x)}; }

}  // namespace

std::string paired_markdown(const std::vector<TwinPairing>& pairings) {
  if (pairings.empty()) return {};
  std::string out = fmt::format(
      "\n## Paired against the baseline path\n\nPer scenario, ours minus its baseline-path twin's time to pass (the same "
      "planner with the single quarter circle), over the scenarios both passed; mean with a 95% percentile bootstrap "
      "interval ({} resamples); a tie is |d| <= {:.1f} s; collisions over every scenario both ran. Waiting for a straight-"
      "going vehicle: the first vehicle goes straight and the baseline passed at least 1 s after its quickest pass at "
      "that intersection.\n",
      kBootstrapResamples, kTie_s);
  for (const auto& [ss, all] : pairings) {
    const Twin& t = all.twin;
    out += fmt::format("\n### {} against {}\n\n", t.ours, t.baseline);
    out += fmt::format(fmt::runtime(kTableHead), "scenarios");
    out += comparison_line("all", all);
    out += comparison_line("waiting for a straight-going vehicle", compare_paired(waiting_for_straight(ss), t));
    out += by_group(ss, t, "oncoming vehicles", [](const PairedScenario& s) { return number_key(s.oncoming); });
    out += by_group(ss, t, "first intention", [](const PairedScenario& s) { return GroupKey{0.0, s.intention}; });
    out += by_group(ss, t, "oncoming speed m/s", [](const PairedScenario& s) { return number_key(s.speed_mps); });
    out += by_group(ss, t, "first gap m", [](const PairedScenario& s) { return number_key(s.gap_m); });
  }
  return out;
}

std::string twin_prefix(const std::string& paths) { return paths == "baseline" ? "paired_" : paths + "_paired_"; }

namespace {

constexpr std::array<const char*, 12> kPairedColumns = {
    "baseline",  "scenarios", "pairs",         "diff_mean_s",     "diff_lo_s",       "diff_hi_s",
    "ours_wins", "ties",      "baseline_wins", "not_slower_rate", "ours_collisions", "baseline_collisions"};

/// One family's cells of summary.csv: empty when `c` is null.
std::string csv_cells(const PairedComparison* c) {
  if (c == nullptr) return std::string(kPairedColumns.size() - 1, ',');
  const std::string diff = c->pairs ? fmt::format("{:.3f},{:.3f},{:.3f}", c->diff_mean_s, c->diff_ci.lo, c->diff_ci.hi) : ",,";
  return fmt::format("{},{},{},{},{},{},{},{:.4f},{},{}", c->twin.baseline, c->scenarios, c->pairs, diff, c->ours_wins, c->ties,
                     c->baseline_wins, c->not_slower_rate(), c->ours_collisions, c->baseline_collisions);
}

}  // namespace

std::string paired_csv_header() {
  std::vector<std::string> columns;
  for (const char* family : kTwinPaths) {
    for (const char* col : kPairedColumns) columns.push_back(twin_prefix(family) + col);
  }
  return fmt::format("{}", fmt::join(columns, ","));
}

std::string paired_csv_cells(const std::string& planner, const std::vector<TwinPairing>& pairings) {
  std::vector<std::string> groups;
  for (const char* family : kTwinPaths) {
    const auto it = std::find_if(pairings.begin(), pairings.end(),
                                 [&](const TwinPairing& p) { return p.all.twin.ours == planner && p.all.twin.paths == family; });
    groups.push_back(csv_cells(it == pairings.end() ? nullptr : &it->all));
  }
  return fmt::format("{}", fmt::join(groups, ","));
}

}  // namespace ctp::eval
