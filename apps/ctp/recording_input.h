#pragma once
/// What the commands on a recorded intersection (ctp analyze-ctp, ctp intentions) share: the
/// options naming the map, the tracks and the output folder, and reading them before any work.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "ctp/interaction/tracks.h"
#include "ctp/maps/lanelet_map.h"

namespace ctp::app {

struct RecordingOptions {
  std::string map;
  std::vector<std::string> tracks;
  std::string out;
  double origin_lat_deg = 0.0;
  double origin_lon_deg = 0.0;
  bool no_figure = false;
};

/// --map, --tracks and --out (the first options of the command's help).
void add_recording_inputs(CLI::App& app, RecordingOptions& o);
/// --origin-lat, --origin-lon and --no-figure (`no_figure_help`; the last options of its help).
void add_projection_and_figure(CLI::App& app, RecordingOptions& o, const std::string& no_figure_help);

/// The map and tracks of a command, read after its outputs were checked not to overwrite them.
struct Recording {
  std::vector<std::filesystem::path> track_files;  ///< every file --tracks names (directories expanded)
  std::vector<std::filesystem::path> inputs;       ///< track_files and the map: what the outputs must not overwrite
  maps::LaneletMap map;
  std::vector<interaction::Track> tracks;
};

/// Refuses outputs `dir/NAME` (NAME in `outputs`) that would overwrite an input (before any work),
/// then loads the map (projected from the options' origin) and the tracks.
Recording load_recording(const RecordingOptions& o, const std::vector<std::string>& outputs);

}  // namespace ctp::app
