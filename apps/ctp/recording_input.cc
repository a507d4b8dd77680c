#include "recording_input.h"

#include "output.h"

namespace ctp::app {

void add_recording_inputs(CLI::App& app, RecordingOptions& o) {
  app.add_option("--map", o.map, "Lanelet2 map (OSM XML) of the recorded intersection")->required()->check(CLI::ExistingFile);
  app.add_option("--tracks", o.tracks, "INTERACTION vehicle_tracks_*.csv files, or directories holding them")
      ->required()
      ->expected(1, -1);
  app.add_option("--out", o.out, "Output directory")->required();
}

void add_projection_and_figure(CLI::App& app, RecordingOptions& o, const std::string& no_figure_help) {
  app.add_option("--origin-lat", o.origin_lat_deg, "Projection origin latitude (the dataset uses 0)")->capture_default_str();
  app.add_option("--origin-lon", o.origin_lon_deg, "Projection origin longitude (the dataset uses 0)")->capture_default_str();
  app.add_flag("--no-figure", o.no_figure, no_figure_help);
}

Recording load_recording(const RecordingOptions& o, const std::vector<std::string>& outputs) {
  Recording r;
  const std::vector<std::filesystem::path> given(o.tracks.begin(), o.tracks.end());
  r.track_files = interaction::expand_track_paths(given);
  r.inputs = r.track_files;
  r.inputs.emplace_back(o.map);
  refuse_overwriting_inputs(o.out, outputs, r.inputs);  // before any work
  const maps::UtmProjector proj(o.origin_lat_deg, o.origin_lon_deg);
  r.map = maps::load_lanelet_map(o.map, proj);
  r.tracks = interaction::load_tracks(r.track_files);  // the files listed once
  return r;
}

}  // namespace ctp::app
