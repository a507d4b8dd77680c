#pragma once
/// Lanelet2 maps in OSM XML, projected into the frame of the INTERACTION track files.
///
/// Projection: UTM (WGS84) in the zone of the origin (zone 31N for the dataset's origin lat/lon
/// (0, 0)), minus the UTM coordinates of the origin. For the dataset, E0 = 166021.443 m, N0 = 0.
/// This is lanelet2's UtmProjector(Origin(0, 0)) and the official scripts' LL2XYProjector(0, 0).

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ctp/geometry/vec2.h"

namespace ctp::maps {

/// Latitude/longitude (degrees) to map-frame metres.
class UtmProjector {
 public:
  /// The origin's UTM zone is used for every point; throws InvalidInputError for an origin outside
  /// the UTM latitude band [-80, 84].
  explicit UtmProjector(double origin_lat_deg = 0.0, double origin_lon_deg = 0.0);
  /// Map-frame metres of a latitude/longitude in degrees.
  geometry::Vec2 forward(double lat_deg, double lon_deg) const;
  /// Inverse of forward(): latitude and longitude, degrees.
  std::pair<double, double> reverse(geometry::Vec2 p) const;
  int zone() const { return zone_; }
  bool north() const { return north_; }
  geometry::Vec2 origin_utm() const { return origin_; }

 private:
  int zone_ = 0;
  bool north_ = true;
  geometry::Vec2 origin_;
};

/// An OSM way (a polyline of nodes) with its Lanelet2 `type`/`subtype` tags.
struct MapWay {
  std::int64_t id = 0;
  std::string type;     ///< e.g. line_thin, curbstone, virtual, stop_line, traffic_sign
  std::string subtype;  ///< e.g. solid, dashed
  std::vector<std::int64_t> node_ids;
  std::vector<geometry::Vec2> points;
};

/// A lanelet: a lane piece between a left and a right bound that point the same way.
struct Lanelet {
  std::int64_t id = 0;
  std::string subtype;                  ///< e.g. road
  std::int64_t left_way = 0;
  std::int64_t right_way = 0;
  std::vector<geometry::Vec2> left;         ///< left bound, in the direction of travel
  std::vector<geometry::Vec2> right;        ///< right bound, in the direction of travel
  std::vector<std::int64_t> left_nodes, right_nodes;
  std::vector<geometry::Vec2> centreline;   ///< mean of the two bounds resampled by arc-length fraction
  std::vector<geometry::Vec2> polygon;      ///< left bound then the right bound reversed
  std::vector<std::int64_t> regulatory_elements;
  geometry::Vec2 bbox_min, bbox_max;

  /// Point in the lanelet's polygon (even-odd rule; points on the boundary may go either way).
  bool contains(geometry::Vec2 p) const;
};

/// A regulatory element relation (all_way_stop, right_of_way, speed_limit, traffic_sign, ...).
struct RegulatoryElement {
  std::int64_t id = 0;
  std::string subtype;
  std::vector<std::int64_t> ref_lines;       ///< ways with role ref_line (stop lines), in the file's order, repeats kept
  std::vector<std::int64_t> refers;          ///< ways with role refers (the signs)
  std::vector<std::int64_t> yield_lanelets;  ///< relations with role yield
  std::vector<std::int64_t> right_of_way_lanelets;
};

/// A loaded map. Ways and lanelets keep the file's order.
struct LaneletMap {
  std::string file;
  std::map<std::int64_t, geometry::Vec2> nodes;
  std::vector<MapWay> ways;
  std::vector<Lanelet> lanelets;
  std::vector<RegulatoryElement> regulatory_elements;

  const MapWay* way(std::int64_t id) const;
  const Lanelet* lanelet(std::int64_t id) const;
  /// Ways of the given type (e.g. "stop_line").
  std::vector<const MapWay*> ways_of_type(const std::string& type) const;
  /// Index of the first lanelet whose polygon holds p, or -1.
  int find_lanelet(geometry::Vec2 p) const;
};

/// Limits of a map (docs/interaction.md, "Limits"), besides its file size (common/text_file.h's
/// kMaxMapBytes): lanelet relations, the length of one lanelet's bounds and the centreline samples
/// (one about every 0.5 m) of all lanelets together, each checked before the memory is taken.
inline constexpr std::size_t kMaxLanelets = 500000;
inline constexpr double kMaxLaneletLength_m = 5000.0;
inline constexpr std::size_t kMaxCentrelineSamples = 20000000;
/// The memory loading a map may take at its peak, estimated from the XML text before it is parsed
/// (parse_memory_bytes): the text; per element what pugixml's document (64 bytes) and the
/// loader's record of it (a way's reference, a tag) take; per <node> besides the loader's point
/// and its index entry; per attribute pugixml's 40 bytes; per line the line index's 4 bytes; each
/// with a margin, so that the estimate is above the peak measured on files of nothing but tiny
/// nodes, references, tags, bare elements or newlines and on scripts/gen_grid_map.py's grids
/// (docs/interaction.md). A map whose estimate exceeds the limit is refused unless the user asks
/// for more: the environment variable CTP_MAP_MEMORY_MB sets the limit in MB (the file size
/// limit alone would not bound the memory, as a file of bare elements takes 17 times its size).
inline constexpr std::size_t kMaxMapParseBytes = 1000000000;
inline constexpr std::size_t kParseBytesPerElement = 112;
inline constexpr std::size_t kParseBytesPerNode = 64;
inline constexpr std::size_t kParseBytesPerAttribute = 48;
inline constexpr std::size_t kParseBytesPerLine = 8;

/// The estimate the limit is checked against: the bytes of `xml`, and the costs above for every
/// element start ('<' and a letter, '_' or ':'), every "<node", every '=' (an upper bound on the
/// attributes) and every '\n'.
std::size_t parse_memory_bytes(const std::string& xml);
/// The limit: kMaxMapParseBytes, or CTP_MAP_MEMORY_MB (a whole number of MB) when it is set;
/// throws InvalidInputError for a value that is not a positive whole number.
std::size_t map_memory_limit_bytes();

/// Loads a Lanelet2 OSM file. Throws InvalidInputError naming the file, the element (and its
/// line where known) and what was expected: XML that does not parse, a node without numeric
/// lat/lon, a way referring to an unknown node, a lanelet without exactly one left and one right
/// bound way, a bound with fewer than two points, a member referring to a missing element, an
/// all_way_stop or right_of_way without the members Lanelet2 requires (traffic_rules.h).
LaneletMap load_lanelet_map(const std::filesystem::path& file, const UtmProjector& projector = UtmProjector());

/// The same from OSM XML text; `name` is used in error messages.
LaneletMap parse_lanelet_map(const std::string& xml, const std::string& name,
                             const UtmProjector& projector = UtmProjector());
/// The same, parsing `xml` in place (no copy of the text; it is released, emptied, before the
/// lanelets' geometry is derived).
LaneletMap parse_lanelet_map(std::string&& xml, const std::string& name, const UtmProjector& projector = UtmProjector());

/// Resamples a polyline at `n` >= 2 points evenly spaced in arc length.
std::vector<geometry::Vec2> resample_polyline(const std::vector<geometry::Vec2>& line, std::size_t n);
/// Length of a polyline, metres.
double polyline_length(const std::vector<geometry::Vec2>& line);

}  // namespace ctp::maps
