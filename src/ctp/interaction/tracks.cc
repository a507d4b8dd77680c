#include "ctp/interaction/tracks.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string_view>
#include <system_error>
#include <unordered_set>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"

namespace ctp::interaction {
namespace {

constexpr std::array<std::string_view, 11> kColumns = {
    "track_id", "frame_id", "timestamp_ms", "agent_type", "x", "y", "vx", "vy", "psi_rad", "length", "width"};

std::string where(const std::string& name, std::size_t line) { return name + ":" + std::to_string(line); }

std::string column_name(std::size_t col) {
  return "column " + std::to_string(col + 1) + " '" + std::string(kColumns[col]) + "'";
}

[[noreturn]] void fail_field(const std::string& name, std::size_t line, std::size_t col, std::string_view got,
                             const std::string& expected) {
  throw InvalidInputError(where(name, line) + ": " + column_name(col) + ": expected " + expected + ", got '" +
                          std::string(got) + "'");
}

std::int64_t parse_int(std::string_view f, const std::string& name, std::size_t line, std::size_t col) {
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc{} || ptr != f.data() + f.size()) fail_field(name, line, col, f, "an integer");
  return v;
}

double parse_double(std::string_view f, const std::string& name, std::size_t line, std::size_t col) {
  double v = 0.0;
  const char* begin = f.data();
  if (!f.empty() && f.front() == '+') ++begin;  // from_chars does not accept a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, f.data() + f.size(), v);
  if (f.empty() || ec != std::errc{} || ptr != f.data() + f.size() || !std::isfinite(v)) {
    fail_field(name, line, col, f, "a finite number");
  }
  return v;
}

using Fields = std::array<std::string_view, kColumns.size()>;

void check_header(std::string_view line, const std::string& name, std::size_t line_no) {
  std::string expected;
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    if (i > 0) expected += ',';
    expected += kColumns[i];
  }
  if (line != expected) {
    throw InvalidInputError(where(name, line_no) + ": expected the header '" + expected + "', got '" +
                            std::string(line.substr(0, 200)) + "'");
  }
}

void split_fields(std::string_view line, const std::string& name, std::size_t line_no, Fields& fields) {
  std::size_t n = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (n == fields.size()) {
      throw InvalidInputError(where(name, line_no) + ": more than " + std::to_string(fields.size()) +
                              " fields; expected exactly " + std::to_string(fields.size()));
    }
    fields[n++] = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (n != fields.size()) {
    throw InvalidInputError(where(name, line_no) + ": " + std::to_string(n) + " fields; expected " +
                            std::to_string(fields.size()) + " (missing " + column_name(n) + ")");
  }
}

/// One row's values, each checked on its own (add_row checks them against the track so far).
struct Row {
  std::int64_t track_id = 0;
  TrackSample sample;
  double length_m = 0.0;
  double width_m = 0.0;
};

Row parse_row(const Fields& fields, const std::string& name, std::size_t line_no) {
  Row r;
  r.track_id = parse_int(fields[0], name, line_no, 0);
  TrackSample& s = r.sample;
  s.frame_id = parse_int(fields[1], name, line_no, 1);
  s.timestamp_ms = parse_int(fields[2], name, line_no, 2);
  if (fields[3].empty()) fail_field(name, line_no, 3, fields[3], "an agent type such as 'car'");
  s.position = {parse_double(fields[4], name, line_no, 4), parse_double(fields[5], name, line_no, 5)};
  s.velocity = {parse_double(fields[6], name, line_no, 6), parse_double(fields[7], name, line_no, 7)};
  s.psi_rad = parse_double(fields[8], name, line_no, 8);
  r.length_m = parse_double(fields[9], name, line_no, 9);
  r.width_m = parse_double(fields[10], name, line_no, 10);
  if (r.length_m <= 0.0) fail_field(name, line_no, 9, fields[9], "a positive length in metres");
  if (r.width_m <= 0.0) fail_field(name, line_no, 10, fields[10], "a positive width in metres");
  if (std::abs(s.psi_rad) > 2.0 * std::numbers::pi + 1e-9) {
    fail_field(name, line_no, 8, fields[8], "a heading in radians within [-2 pi, 2 pi]");
  }
  return r;
}

/// Appends the row to the last track, or starts a new one; checks that tracks do not reappear
/// and that frames and timestamps of a track follow each other.
void add_row(const Row& r, const Fields& fields, const std::string& name, std::size_t line_no,
             std::unordered_set<std::int64_t>& seen_ids, std::vector<Track>& tracks) {
  if (tracks.empty() || tracks.back().track_id != r.track_id) {
    if (!seen_ids.insert(r.track_id).second) {
      throw InvalidInputError(where(name, line_no) + ": " + column_name(0) + ": track " + std::to_string(r.track_id) +
                              " appears again after other tracks; expected rows sorted by track_id");
    }
    Track t;
    t.file = name;
    t.track_id = r.track_id;
    t.agent_type = std::string(fields[3]);
    t.length_m = r.length_m;
    t.width_m = r.width_m;
    tracks.push_back(std::move(t));
  } else {
    const TrackSample& prev = tracks.back().samples.back();
    if (r.sample.frame_id != prev.frame_id + 1) {
      fail_field(name, line_no, 1, fields[1],
                 "frame " + std::to_string(prev.frame_id + 1) + " (frames of a track increase by exactly 1)");
    }
    if (r.sample.timestamp_ms != prev.timestamp_ms + 100) {
      fail_field(name, line_no, 2, fields[2],
                 std::to_string(prev.timestamp_ms + 100) + " (10 Hz: timestamps 100 ms apart)");
    }
  }
  tracks.back().samples.push_back(r.sample);
}

}  // namespace

std::vector<Track> parse_tracks(const std::string& text, const std::string& name) {
  std::vector<Track> tracks;
  std::unordered_set<std::int64_t> seen_ids;
  std::size_t pos = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;  // a UTF-8 byte-order mark
  std::size_t line_no = 0;
  bool header_done = false;
  Fields fields;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::string_view line(text.data() + pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!header_done) {
      check_header(line, name, line_no);
      header_done = true;
      continue;
    }
    if (line.empty()) {
      if (pos >= text.size()) break;  // a trailing empty line
      throw InvalidInputError(where(name, line_no) + ": empty line; expected " +
                              std::to_string(kColumns.size()) + " comma-separated fields");
    }
    split_fields(line, name, line_no, fields);
    add_row(parse_row(fields, name, line_no), fields, name, line_no, seen_ids, tracks);
  }
  if (!header_done) throw InvalidInputError(name + ": empty file; expected a header line and track rows");
  return tracks;
}

std::vector<Track> load_track_file(const std::filesystem::path& file) {
  return parse_tracks(read_text_file(file, "the track file (an INTERACTION .csv)", kMaxTracksBytes), file.string());
}

std::vector<std::filesystem::path> expand_track_paths(const std::vector<std::filesystem::path>& paths) {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  for (const fs::path& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> files;
      fs::directory_iterator it(p, ec);
      if (ec) throw InvalidInputError(p.string() + ": cannot list the directory: " + ec.message());
      for (const auto& entry : it) {
        const std::string fname = entry.path().filename().string();
        if (entry.is_regular_file() && fname.starts_with("vehicle_tracks_") && fname.ends_with(".csv")) {
          files.push_back(entry.path());
        }
      }
      if (files.empty()) {
        throw InvalidInputError(p.string() + ": directory holds no vehicle_tracks_*.csv file");
      }
      std::sort(files.begin(), files.end());
      out.insert(out.end(), files.begin(), files.end());
    } else if (fs::is_regular_file(p, ec)) {
      out.push_back(p);
    } else if (const fs::file_type t = fs::status(p, ec).type(); t != fs::file_type::not_found && t != fs::file_type::none) {
      throw InvalidInputError(p.string() + ": is " + file_kind(t) + ", not a regular file; expected a track file or a directory of them");
    } else {
      throw InvalidInputError(p.string() + ": no such track file or directory");
    }
  }
  return out;
}

std::vector<Track> load_tracks(const std::vector<std::filesystem::path>& paths) {
  std::vector<Track> all;
  for (const auto& f : expand_track_paths(paths)) {
    std::vector<Track> t = load_track_file(f);
    all.insert(all.end(), std::make_move_iterator(t.begin()), std::make_move_iterator(t.end()));
  }
  return all;
}

}  // namespace ctp::interaction
