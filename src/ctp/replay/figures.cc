#include "ctp/replay/figures.h"

#include <filesystem>
#include <map>

#include "ctp/figures/map_figure.h"
#include "ctp/viz/chart.h"

namespace ctp::replay {

namespace fs = std::filesystem;

void write_replay_figures(const std::string& dir) {
  const std::vector<ReplayRow> rows = read_replay_rows((fs::path(dir) / "episodes.csv").string());
  std::vector<std::string> planners;
  for (const ReplayRow& r : rows) {
    if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
  }
  viz::Panel scatter{"planner's time to pass, s", {}, {}, {}, {}};
  viz::Series diagonal{"as fast as the human", {0.0, 40.0}, {0.0, 40.0}, {viz::Color::hex(0x888888), 1.0, {4.0, 4.0}}};
  scatter.series.push_back(diagonal);
  std::vector<std::array<double, 4>> outcome(planners.size());  // goal, at-fault, other collision, timeout
  for (std::size_t p = 0; p < planners.size(); ++p) {
    viz::Series s{planners[p], {}, {}, {viz::palette(p), 1.5, {}}, true};
    for (const ReplayRow& r : rows) {
      if (r.planner != planners[p]) continue;
      if (r.metrics.time_to_pass_s && r.human_time_to_pass_s) {
        s.x.push_back(*r.human_time_to_pass_s);
        s.y.push_back(*r.metrics.time_to_pass_s);
      }
      const std::size_t k = r.metrics.outcome == sim::Outcome::goal ? 0
                            : r.metrics.collision == CollisionKind::at_fault ? 1
                            : r.metrics.outcome == sim::Outcome::collision ? 2
                                                                            : 3;
      outcome[p][k] += 1.0;
    }
    scatter.series.push_back(s);
  }
  viz::FigureSpec fig{"time to pass: each planner against the recorded driver it replaced", "the human's time to pass, s", 0.0, {}, 900, 600, {scatter}};
  viz::write_chart(fig, (fs::path(dir) / "time_to_pass.png").string());
  viz::FigureSpec bars{"outcomes per planner (x: planner index, in the order of summary.md)", "planner", -0.5, static_cast<double>(planners.size()) - 0.5, 900, 220, {}};
  const char* names[] = {"goal", "at-fault collision", "other collision", "timeout"};
  for (std::size_t k = 0; k < 4; ++k) {
    viz::Panel panel{names[k], 0.0, {}, {}, {}};
    viz::Series s{names[k], {}, {}, {viz::palette(k), 2.0, {}}, true};
    for (std::size_t p = 0; p < planners.size(); ++p) {
      s.x.push_back(static_cast<double>(p));
      s.y.push_back(outcome[p][k]);
    }
    panel.series.push_back(s);
    bars.panels.push_back(panel);
  }
  viz::write_chart(bars, (fs::path(dir) / "outcomes.png").string());
}

void write_replay_trajectory(const Catalogue& c, const std::vector<ReplayStep>& steps, const std::string& caption,
                             const std::string& png_path) {
  viz::Bounds b;
  for (const ReplayStep& s : steps) b.include({s.ego_x_m, s.ego_y_m});
  b.pad(25.0);
  viz::Canvas canvas(b, 1000);
  canvas.fill_background(viz::Color::hex(0xffffff));
  figures::draw_lanelet_map(canvas, c.map, {viz::Color::hex(0xeeeeee)});
  std::map<int, std::vector<geometry::Vec2>> paths;
  std::map<int, bool> perceived;
  std::vector<geometry::Vec2> ego;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const ReplayStep& s = steps[k];
    ego.push_back({s.ego_x_m, s.ego_y_m});
    for (const ReplayStep::Vehicle& v : s.vehicles) {
      paths[v.id].push_back({v.x_m, v.y_m});
      perceived[v.id] = perceived[v.id] || v.perceived;
    }
  }
  for (const auto& [id, pts] : paths) {
    const viz::Color col = perceived[id] ? viz::Color::hex(0xd62728) : viz::Color::hex(0x7f7f7f);
    canvas.polyline(pts, {col, 1.2, {}});
    canvas.circle(pts.back(), 3.0, col);
    canvas.text(pts.back(), std::to_string(id), 10.0, col, viz::Anchor::left, {4.0, -4.0});
  }
  canvas.polyline(ego, {viz::Color::hex(0x1f77b4), 3.0, {}});
  for (std::size_t k = 0; k < ego.size(); k += 2) canvas.circle(ego[k], 2.5, viz::Color::hex(0x1f77b4));
  canvas.legend({{"ego (every 1 s)", {viz::Color::hex(0x1f77b4), 3.0, {}}, true},
                 {"replayed vehicle the planner was told of", {viz::Color::hex(0xd62728), 1.2, {}}},
                 {"other replayed vehicle", {viz::Color::hex(0x7f7f7f), 1.2, {}}}});
  canvas.text_px({12.0, static_cast<double>(canvas.height_px()) - 14.0}, caption, 12.0, viz::Color::hex(0x333333));
  canvas.write_png(png_path);
}

}  // namespace ctp::replay
