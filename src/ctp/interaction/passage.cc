#include "ctp/interaction/passage.h"

#include <vector>

namespace ctp::interaction {
namespace {

using geometry::Vec2;

/// First crossing of any gate of `ends`, moving along it, from sample `from` on.
struct Crossing {
  int end = -1;
  int lanelet = -1;
  std::size_t sample = 0;
};
std::optional<Crossing> first_crossing(const Track& t, const std::vector<maps::RoadEnd>& ends, std::size_t from,
                                       double margin) {
  for (std::size_t i = from + 1; i < t.samples.size(); ++i) {
    const Vec2 p0 = t.samples[i - 1].position;
    const Vec2 p1 = t.samples[i].position;
    if (p0 == p1) continue;
    for (const maps::RoadEnd& e : ends) {
      for (const maps::Gate& gate : e.gates) {
        const Vec2 dir = (gate.right - gate.left).normalized();
        if ((p1 - p0).dot(geometry::unit(gate.heading_rad)) <= 0.0) continue;
        if (maps::segment_crossing(p0, p1, gate.left - dir * margin, gate.right + dir * margin)) {
          return Crossing{e.index, gate.lanelet, i};
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<TrackPassage> find_passage(const Track& track, const maps::Junction& junction,
                                         const maps::JunctionParams& params) {
  const auto in = first_crossing(track, junction.approaches, 0, params.gate_margin_m);
  if (!in) return std::nullopt;
  const auto out = first_crossing(track, junction.exits, in->sample, params.gate_margin_m);
  if (!out) return std::nullopt;
  TrackPassage p;
  p.approach = in->end;
  p.exit = out->end;
  p.entry_gate_lanelet = in->lanelet;
  p.exit_gate_lanelet = out->lanelet;
  p.entry_sample = in->sample - 1;
  p.exit_sample = out->sample;
  return p;
}

}  // namespace ctp::interaction
