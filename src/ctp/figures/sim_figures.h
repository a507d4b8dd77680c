#pragma once
/// The paper's simulation figures for one episode: the trajectories coloured by speed over the
/// candidate paths (Fig. 5), the belief per intention with the chosen acceleration (Fig. 6), and
/// the speed and marching ratio over time (Figs. 7 and 8).

#include <string>

#include "ctp/sim/episode.h"

namespace ctp::figures {

void write_trajectory_figure(const sim::Scenario& s, const sim::EpisodeResult& r, const std::string& png_path);
void write_belief_figure(const sim::Scenario& s, const sim::EpisodeResult& r, const std::string& png_path);
void write_speed_figure(const sim::Scenario& s, const sim::EpisodeResult& r, const std::string& png_path);

}  // namespace ctp::figures
