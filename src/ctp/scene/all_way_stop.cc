#include "ctp/scene/all_way_stop.h"

#include <cmath>

namespace ctp::scene {

const AllWayStop::Arrival* AllWayStop::arrival(int id) const {
  for (const Arrival& a : arrivals_) {
    if (a.id == id) return &a;
  }
  return nullptr;
}

void AllWayStop::update(double t_s, bool ego_stopped, std::span<const AllWayStopVehicle> others) {
  for (const AllWayStopVehicle& v : others) {
    if (arrival(v.id) == nullptr && std::abs(v.front_s_m) <= p_.arrive_zone_m && v.speed_mps < p_.arrive_speed_mps) {
      arrivals_.push_back({v.id, t_s});
    }
  }
  if (ego_stopped && !ego_arrival_s_) ego_arrival_s_ = t_s;
  yield_to_.reset();
  if (!ego_arrival_s_ || t_s - *ego_arrival_s_ >= p_.max_hold_s) return;
  double first_s = 0.0;
  bool in_way = false;
  for (const AllWayStopVehicle& v : others) {
    // Arrived before the ego (a tie is theirs): precedence.
    const Arrival* a = arrival(v.id);
    const bool precedes = a != nullptr && a->t_s <= *ego_arrival_s_;
    // In the intersection (past its line, beyond the zone or moving on): it holds the ego while it
    // is still to cross the ego's way, one with precedence until past it, one without only within
    // the horizon.
    const bool gone = v.front_s_m > p_.arrive_zone_m || (v.front_s_m > 0.0 && v.speed_mps >= p_.arrive_speed_mps);
    if (gone) {
      const bool holds = precedes ? std::isfinite(v.crossing_in_s) : v.crossing_in_s <= p_.crossing_horizon_s;
      if (holds && !in_way) {
        yield_to_ = v.id;
        in_way = true;
      }
      continue;
    }
    // At its line with precedence: its turn comes first.
    if (in_way || !precedes) continue;
    if (!yield_to_ || a->t_s < first_s) {
      yield_to_ = v.id;
      first_s = a->t_s;
    }
  }
}

}  // namespace ctp::scene
