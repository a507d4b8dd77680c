#include "ctp/figures/sweep_figures.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "ctp/common/stats.h"
#include "ctp/figures/paired_figure.h"
#include "ctp/intersection/intersection.h"
#include "ctp/viz/chart.h"

namespace ctp::figures {

void write_sweep_figures(const std::vector<eval::EpisodeRow>& rows, const std::vector<eval::PlannerSummary>& ss, const std::string& dir) {
  namespace fs = std::filesystem;
  std::map<std::string, std::size_t> idx;
  for (std::size_t i = 0; i < ss.size(); ++i) idx[ss[i].planner] = i;
  std::vector<std::vector<double>> ttp(ss.size());
  for (const eval::EpisodeRow& r : rows) {
    if (r.metrics.outcome == sim::Outcome::goal && r.metrics.time_to_pass_s && idx.count(r.planner)) ttp[idx[r.planner]].push_back(*r.metrics.time_to_pass_s);
  }
  {  // Box plot: box from p25 to p75, median line, whiskers to p5 and p95; x = planner number.
    viz::Panel panel;
    panel.y_label = "time to pass, s";
    for (std::size_t i = 0; i < ss.size(); ++i) {
      if (ttp[i].empty()) continue;
      const double x = static_cast<double>(i + 1);
      const double q1 = percentile(ttp[i], 0.25), q2 = percentile(ttp[i], 0.5), q3 = percentile(ttp[i], 0.75);
      const double lo = percentile(ttp[i], 0.05), hi = percentile(ttp[i], 0.95);
      const viz::Stroke st{viz::palette(i), 2.0};
      panel.series.push_back({fmt::format("{}: {}", i + 1, ss[i].planner), {x - 0.3, x + 0.3, x + 0.3, x - 0.3, x - 0.3},
                              {q1, q1, q3, q3, q1}, st});
      panel.series.push_back({"", {x - 0.3, x + 0.3}, {q2, q2}, st});
      panel.series.push_back({"", {x, x}, {q3, hi}, st});
      panel.series.push_back({"", {x, x}, {lo, q1}, st});
    }
    viz::FigureSpec fig{"Time to pass per planner (box p25-p75, median, whiskers p5-p95)", "planner", 0.4,
                        static_cast<double>(ss.size()) + 0.6, 1000, 420, {panel}};
    if (!panel.series.empty()) viz::write_chart(fig, (fs::path(dir) / "ttp_box.png").string());
  }
  {  // Outcome rates: one bar group per planner.
    viz::Panel panel;
    panel.y_label = "rate, %";
    panel.y_min = 0.0;
    panel.y_max = 100.0;
    const char* names[] = {"goal", "collision", "timeout"};
    for (int k = 0; k < 3; ++k) {
      for (std::size_t i = 0; i < ss.size(); ++i) {
        const eval::Rate& r = k == 0 ? ss[i].goal : k == 1 ? ss[i].collision : ss[i].timeout;
        const double x = static_cast<double>(i + 1) + 0.2 * (k - 1);
        panel.series.push_back({i == 0 ? names[k] : "", {x, x}, {0.0, 100.0 * r.rate},
                                viz::Stroke{viz::palette(static_cast<std::size_t>(k)), 10.0}});
      }
    }
    std::string labels;
    for (std::size_t i = 0; i < ss.size(); ++i) labels += fmt::format("{}{}={}", i ? ", " : "", i + 1, ss[i].planner);
    viz::FigureSpec fig{"Outcome rates per planner (" + labels + ")", "planner", 0.4, static_cast<double>(ss.size()) + 0.6,
                        1000, 420, {panel}};
    viz::write_chart(fig, (fs::path(dir) / "outcomes.png").string());
  }
  {  // Time to pass against the oncoming speed, one panel per intention of the first vehicle.
    viz::FigureSpec fig;
    fig.title = "Time to pass against the oncoming vehicle's speed";
    fig.x_label = "oncoming speed, m/s";
    for (const intersection::Intention it : intersection::kIntentions) {
      const std::string intention(intersection::to_string(it));
      viz::Panel panel;
      panel.y_label = "TTP s, " + intention;
      for (std::size_t i = 0; i < ss.size(); ++i) {
        std::map<double, std::vector<double>> by_speed;
        for (const eval::EpisodeRow& r : rows) {
          if (r.planner == ss[i].planner && r.intention == intention && r.metrics.outcome == sim::Outcome::goal && r.metrics.time_to_pass_s) {
            by_speed[r.speed_mps].push_back(*r.metrics.time_to_pass_s);
          }
        }
        if (by_speed.empty()) continue;
        viz::Series line{ss[i].planner, {}, {}, viz::Stroke{viz::palette(i), 2.0}};
        for (const auto& [v, ts] : by_speed) {
          line.x.push_back(v);
          line.y.push_back(mean(ts));
        }
        line.markers = line.x.size() == 1;
        panel.series.push_back(line);
      }
      if (!panel.series.empty()) fig.panels.push_back(panel);
    }
    if (!fig.panels.empty()) viz::write_chart(fig, (fs::path(dir) / "ttp_vs_speed.png").string());
  }
}

void write_sweep_figures(const std::string& dir) {
  const std::vector<eval::EpisodeRow> rows = eval::read_episodes((std::filesystem::path(dir) / "episodes.csv").string());
  if (rows.empty()) return;
  write_sweep_figures(rows, eval::summarize(rows), dir);
  write_paired_figures(rows, eval::twins_in(dir), dir);
}

}  // namespace ctp::figures
