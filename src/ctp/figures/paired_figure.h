#pragma once
/// Where ours wins against its baseline-path twin (eval/paired.h): for each twin and each of
/// number of oncoming vehicles, first intention, oncoming speed and first gap that takes more than
/// one value, DIR/<prefix><ours>_by_<what>.png (the prefix eval::twin_prefix: `paired_` against the
/// `paths: baseline` twin, `stop_line_paired_` against the stop-line one) with two panels: the
/// share of the scenarios each wins (ties, |d| <= 0.1 s, are neither) and the mean difference of their times to pass.

#include <string>
#include <vector>

#include "ctp/eval/paired.h"

namespace ctp::figures {

/// Writes the figures; returns the files written.
std::vector<std::string> write_paired_figures(const std::vector<eval::EpisodeRow>& rows, const std::vector<eval::Twin>& twins,
                                              const std::string& dir);

}  // namespace ctp::figures
