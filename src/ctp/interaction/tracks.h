#pragma once
/// INTERACTION dataset vehicle track files (`vehicle_tracks_NNN.csv`).
///
/// Header, in this order: track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width.
/// 10 Hz; rows sorted by track, then frame; within a track frame_id increases by exactly 1 and
/// timestamp_ms by 100. x, y in metres (map frame), vx, vy in m/s, psi_rad counter-clockwise from
/// east (+x). LF or CRLF line endings. Track ids restart in every file, so a track is identified
/// by (file, track_id).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ctp/geometry/vec2.h"

namespace ctp::interaction {

/// One recorded state of a vehicle.
struct TrackSample {
  std::int64_t frame_id = 0;
  std::int64_t timestamp_ms = 0;
  geometry::Vec2 position;     ///< x, y, metres
  geometry::Vec2 velocity;     ///< vx, vy, m/s
  double psi_rad = 0.0;    ///< heading, counter-clockwise from +x, in (-pi, pi]
};

/// One vehicle's recorded track within one file.
struct Track {
  std::string file;        ///< the file it came from (as given to the loader)
  std::int64_t track_id = 0;
  std::string agent_type;
  double length_m = 0.0;
  double width_m = 0.0;
  std::vector<TrackSample> samples;
};

/// Sampling interval of the dataset, seconds (10 Hz).
inline constexpr double kTrackDt_s = 0.1;

/// Parses one track file. Throws InvalidInputError naming the file, the line and the column of a
/// malformed value (wrong header, wrong number of fields, a value that is not a finite number,
/// frames that are not consecutive, a track id that reappears after another track).
std::vector<Track> load_track_file(const std::filesystem::path& file);

/// Parses the same format from text in memory; `name` is used in error messages.
std::vector<Track> parse_tracks(const std::string& text, const std::string& name);

/// Expands files and directories into track files: a directory contributes its
/// `vehicle_tracks_*.csv` files, sorted by name. Throws InvalidInputError for a path that does not
/// exist or a directory without track files.
std::vector<std::filesystem::path> expand_track_paths(const std::vector<std::filesystem::path>& paths);

/// Loads every file of expand_track_paths(paths), in that order.
std::vector<Track> load_tracks(const std::vector<std::filesystem::path>& paths);

}  // namespace ctp::interaction
