#pragma once
/// Episodes with the ego inserted among recorded traffic (docs/replay.md, "Inserted episodes"):
/// for movements with few recorded left turns, the ego starts on the movement's approach at chosen
/// times of the recording when oncoming traffic is there, and no recorded vehicle is removed.
///
/// How the times are chosen, per drivable movement and file: a grid every `inserted_spacing_s`
/// from the file's first sample; a grid time t is eligible when an oncoming or crossing vehicle
/// (one whose passage through the movement's junction arrives on an arm of the site other than
/// the ego's, with an exit the site has a route for: one the planner is told of and yields to; at
/// a T-junction's stem there is no opposite arm) is in the junction at t or enters it by t +
/// `inserted_oncoming_within_s`; an eligible time whose ego start footprint (`start_distance_m`
/// before the stop line, the default ego size) comes within `inserted_clearance_m` of a present
/// recorded vehicle's footprint is skipped with that reason. Of the M remaining candidates (files
/// in order), all are taken when M <= N = `inserted_per_movement`, else N spread evenly (candidate
/// floor((i + 1/2) M / N) for i < N). The same recording and parameters give the same episodes.

#include <cstddef>
#include <vector>

#include "ctp/geometry/footprint.h"
#include "ctp/replay/catalogue.h"
#include "ctp/scene/vehicle.h"

namespace ctp::replay {

/// The ego's footprint where an inserted episode on `m` starts it (map frame): its centre
/// `start_distance_m` before the stop line on the straight approach, heading along it.
geometry::Footprint inserted_start_footprint(const ReplayMovement& m, const ReplayParams& params, scene::VehicleSize size = {});

/// The oncoming and crossing vehicles (track ids) of drivable movement `mi` in file `f` at file time `t_s`:
/// in the junction at t_s or entering it within params.inserted_oncoming_within_s after.
std::vector<int> oncoming_at(const Catalogue& c, std::size_t mi, std::size_t f, double t_s, const ReplayParams& params);

/// Appends the inserted episodes of every drivable movement to c.episodes (after the recorded
/// turns, so that theirs keep their indices and seeds) and fills c.inserted_candidates and
/// c.insertion_skipped. Nothing when params.inserted_per_movement is 0.
void list_inserted_episodes(Catalogue& c, const ReplayParams& params);

}  // namespace ctp::replay
