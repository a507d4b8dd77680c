#pragma once
/// Figures of a sweep: ttp_box.png (time to pass per planner), outcomes.png (outcome rates per
/// planner) and ttp_vs_speed.png (time to pass against the oncoming speed, one panel per intention).

#include <string>
#include <vector>

#include "ctp/eval/summary.h"

namespace ctp::figures {

void write_sweep_figures(const std::vector<eval::EpisodeRow>& rows, const std::vector<eval::PlannerSummary>& s, const std::string& dir);
/// The figures of the sweep in `dir`, from its episodes.csv (none if it has no episodes), and
/// the paired comparison's (paired_figure.h) for the twins its sweep.json names.
void write_sweep_figures(const std::string& dir);

}  // namespace ctp::figures
