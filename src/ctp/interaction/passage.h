#pragma once
/// Where a recorded track passes through a junction of the map: the gates it crosses.

#include <cstddef>
#include <optional>

#include "ctp/interaction/tracks.h"
#include "ctp/maps/junctions.h"

namespace ctp::interaction {

/// Where a track passes through a junction.
struct TrackPassage {
  int approach = -1;
  int exit = -1;
  int entry_gate_lanelet = -1;
  int exit_gate_lanelet = -1;
  std::size_t entry_sample = 0;  ///< sample before the entry crossing
  std::size_t exit_sample = 0;   ///< sample after the exit crossing
};
/// The first entry-gate crossing (moving along the gate, gates widened by params.gate_margin_m
/// on each side) and the first exit-gate crossing after it; nullopt if the track does not both
/// enter and leave the junction.
std::optional<TrackPassage> find_passage(const Track& track, const maps::Junction& junction,
                                         const maps::JunctionParams& params);

}  // namespace ctp::interaction
