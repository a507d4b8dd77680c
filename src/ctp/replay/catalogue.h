#pragma once
/// What a replay runs on: a map's left-turn movements (each as the planner's intersection), the
/// recorded tracks of every file with the movement each one made (or the reason it has none), and
/// the episodes: every recorded driver who made a drivable left-turn movement, replaced by the ego
/// where it was `start_distance_m` before its stop line, and on request episodes with the ego
/// inserted at chosen times among oncoming traffic (docs/replay.md).

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/common/params.h"
#include "ctp/intersection/intersection.h"
#include "ctp/interaction/tracks.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/maps/map_site.h"
#include "ctp/maps/map_turns.h"
#include "ctp/maps/traffic_rules.h"
#include "ctp/replay/recording.h"
#include "ctp/scene/all_way_stop.h"
#include "ctp/sim/world.h"

namespace ctp::replay {

/// Parameters of a replay (declared once; written to DIR/replay.json).
struct ReplayParams {
  /// The ego starts where the replaced driver was this far before its stop line (MA's recordings of
  /// S>E begin about 22 m before it: 20 m keeps them).
  double start_distance_m = 20.0;
  double perception_range_m = 80.0;    ///< a vehicle on an arm is perceived from this far before its stop line
  double stopped_speed_mps = 0.05;     ///< an ego slower than this is stopped (nuPlan's threshold)
  double reactive_accel_mps2 = 1.5;    ///< reactive: a held-back vehicle regains its recorded speed at most this fast
  double min_wrong_way_share = 0.5;    ///< a movement is refused when more of the tracks on its entry lane drive against it
  /// Ego-inserted episodes (docs/replay.md, "Inserted episodes"): at most this many per drivable
  /// movement (0: none), at times of a grid every `inserted_spacing_s` of each file where an
  /// oncoming vehicle is in the junction or enters it within `inserted_oncoming_within_s`, the
  /// ego's start footprint clear of every recorded vehicle by `inserted_clearance_m`.
  int inserted_per_movement = 0;
  double inserted_speed_mps = 5.0;          ///< the inserted ego's speed at its start
  double inserted_spacing_s = 10.0;         ///< the candidate start times' grid step (inserted episodes this far apart at least)
  double inserted_oncoming_within_s = 8.0;  ///< an oncoming vehicle counts when it enters the junction within this time after the start
  double inserted_clearance_m = 1.0;        ///< a start closer than this to a recorded vehicle's footprint is skipped
  /// The world: time limit, physics step, safe distance, and the car-following rule that reactive
  /// vehicles and the ego's own-lane following use (sim::WorldParams follow_*).
  sim::WorldParams world{};
  /// The all-way stop's order the ego obeys after its stop (scene::AllWayStop).
  scene::AllWayStopParams all_way_stop{};

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(start_distance_m, {.name = "start_distance_m", .unit = "m", .doc = "the ego starts where the replaced driver was this far before its stop line", .range = between(5.0, 200.0)});
    v.field(perception_range_m, {.name = "perception_range_m", .unit = "m", .doc = "a vehicle on an arm is perceived from this far before its stop line", .range = between(0.0, 500.0)});
    v.field(stopped_speed_mps, {.name = "stopped_speed_mps", .unit = "m/s", .doc = "an ego slower than this is stopped (not at fault in a collision)", .range = between(0.0, 2.0)});
    v.field(reactive_accel_mps2, {.name = "reactive_accel_mps2", .unit = "m/s^2", .doc = "reactive: a held-back vehicle regains its recorded speed at most this fast", .range = params::above_to(0.0, 10.0)});
    v.field(min_wrong_way_share, {.name = "min_wrong_way_share", .doc = "a movement is refused when more than this share of the tracks on its entry lane drive against it", .range = between(0.0, 1.0)});
    v.field(inserted_per_movement, {.name = "inserted_per_movement", .doc = "ego-inserted episodes per drivable movement, at most (0: none)", .range = between(0, 100000)});
    v.field(inserted_speed_mps, {.name = "inserted_speed_mps", .unit = "m/s", .doc = "an inserted ego's speed at its start", .range = between(0.0, 20.0)});
    v.field(inserted_spacing_s, {.name = "inserted_spacing_s", .unit = "s", .doc = "inserted episodes: the grid step of candidate start times in each file", .range = between(0.5, 3600.0)});
    v.field(inserted_oncoming_within_s, {.name = "inserted_oncoming_within_s", .unit = "s", .doc = "inserted episodes: an oncoming vehicle in the junction or entering it within this time after the start is required", .range = between(0.0, 120.0)});
    v.field(inserted_clearance_m, {.name = "inserted_clearance_m", .unit = "m", .doc = "inserted episodes: a start whose footprint is closer than this to a recorded vehicle's is skipped", .range = between(0.0, 20.0)});
    v.group(world, {.name = "run", .doc = "the world: time limit, physics step, safe distance, car following"});
    v.group(all_way_stop, {.name = "all_way_stop", .doc = "the all-way stop's order the ego obeys after its stop"});
  }
  void validate(const std::string& where = "replay") const { params::validate(*this, where); }
};

/// One left-turn movement of the map, ready to drive (or refused, with the reason).
struct ReplayMovement {
  std::string name;                      ///< e.g. "S>E"
  std::string refused;                   ///< why it cannot be driven ("" if it can)
  maps::MapTurn turn;
  maps::MapSite site;
  intersection::IntersectionSpec spec;   ///< the site as the planner's intersection
  /// Per junction approach (Junction::approaches index): the site's arm for it (nullopt: none).
  std::vector<std::optional<intersection::Arm>> arm_of_approach;
  maps::MovementRule rule;               ///< the map's rule of its approach (a stop, an all-way stop, yield)
};

/// Where a driver of `length_m` owes its stop on `rule`'s approach (its centre's s with its front on
/// the stop line), or nullopt when the rule requires none.
std::optional<double> stop_at_s_m(const maps::MovementRule& rule, double length_m);

/// Where a track passed through one junction.
struct JunctionPassage {
  int junction = -1;          ///< Junction::index
  std::string movement;       ///< its name there
  int approach = -1;          ///< junction approach and exit
  int exit = -1;
  maps::TurnKind kind = maps::TurnKind::kStraight;
  double entry_time_s = 0.0;  ///< file clock: when it crossed its entry gate
  double exit_time_s = 0.0;   ///< file clock: when it crossed its exit gate
};

/// One recorded track and what it did at the junctions (the first one it passed names its movement).
struct TrackInfo {
  std::size_t file = 0;
  interaction::Track track;
  RecordedVehicle rec;
  std::string movement;       ///< the movement it made (any kind), "" if none
  maps::TurnKind kind = maps::TurnKind::kStraight;
  int junction = -1;          ///< Junction::index of its passage (-1: none)
  int approach = -1;          ///< junction approach and exit (-1: no passage)
  int exit = -1;
  double exit_time_s = 0.0;   ///< when it crossed its exit gate
  std::string reason;         ///< why it has no movement
  std::vector<JunctionPassage> passages;  ///< every junction it passed through
};

/// What an episode is: a recorded left turn with its driver replaced by the ego, or the ego
/// inserted at a chosen time among the recorded traffic (no recorded vehicle removed).
enum class EpisodeKind { recorded_turn, inserted };
inline constexpr NamedValue<EpisodeKind> kEpisodeKindNames[] = {{EpisodeKind::recorded_turn, "recorded_turn"},
                                                                {EpisodeKind::inserted, "inserted"}};
constexpr std::span<const NamedValue<EpisodeKind>> enum_names(EpisodeKind) { return kEpisodeKindNames; }

/// One episode before a planner is chosen: the replaced driver (if any) and where the ego starts.
struct ReplayEpisode {
  std::size_t index = 0;
  EpisodeKind kind = EpisodeKind::recorded_turn;
  std::size_t movement = 0;   ///< into Catalogue::movements
  std::size_t file = 0;       ///< into Catalogue::files
  std::optional<std::size_t> track;  ///< into Catalogue::tracks: the replaced driver (nullopt: inserted)
  std::vector<int> oncoming;  ///< inserted: the oncoming vehicles (track ids) that made the time eligible
  double start_time_s = 0.0;  ///< file clock
  double start_speed_mps = 0.0;
  double start_s_m = -30.0;   ///< the ego's start on its path (s = 0 at the stop line): the driver's there
  std::optional<double> human_time_to_pass_s;  ///< the driver's own time from the start to passing E
  /// On an approach that requires a stop: whether the recorded driver made it (scene::StopLine on
  /// its recorded speed and position, the ego's rule: ReplayParams::world stop_speed_mps and
  /// stop_zone_m), and how long it was stopped there. nullopt: no stop required.
  std::optional<bool> human_stopped;
  double human_stop_s = 0.0;
};

/// A candidate start of an inserted episode that was not used, and why (replay.json).
struct InsertionSkip {
  std::size_t movement = 0;
  std::size_t file = 0;
  double time_s = 0.0;  ///< file clock
  std::string reason;
};

/// A track that no episode uses and why (unclassified.csv).
struct Unclassified {
  std::size_t track = 0;
  std::string reason;
};

struct Catalogue {
  maps::LaneletMap map;
  std::vector<maps::Junction> junctions;
  std::vector<std::string> files;
  std::vector<ReplayMovement> movements;
  std::vector<TrackInfo> tracks;
  std::vector<ReplayEpisode> episodes;
  std::vector<Unclassified> unclassified;
  /// Inserted episodes: the candidate starts (oncoming traffic, a clear start) per movement, and the
  /// eligible ones skipped because a recorded vehicle occupied the start.
  std::vector<std::size_t> inserted_candidates;  ///< per movement
  std::vector<InsertionSkip> insertion_skipped;
  /// Indices into tracks of file f.
  std::vector<std::vector<std::size_t>> tracks_of_file;
};

/// Why a movement of the map cannot be driven by the map alone ("" if it can): its entry lanelet
/// must lead (through successors) into the junction area and its exit lanelet out of it, in the
/// direction of travel. Recorded traffic is checked by catalogue().
std::string map_refusal(const maps::LaneletMap& map, const maps::LaneletGraph& graph, const maps::Junction& junction,
                        const maps::MapTurn& turn);
/// The share of the recorded tracks on a movement's approach lane (its entry lanelet and the
/// lanelets leading into it, within 30 m before A) that drive against the movement's direction
/// (most of their moving samples there), and how many tracks were seen there.
std::pair<double, int> wrong_way_share(const maps::LaneletMap& map, const maps::LaneletGraph& graph, const maps::MapTurn& turn,
                                       const std::vector<interaction::Track>& tracks);

/// Loads the map and the tracks, builds the movements (`movement` "all" or a name), classifies
/// every track and lists the episodes. Throws InvalidInputError for bad files or an unknown
/// movement; a movement that cannot be driven is kept with its reason (and yields no episodes;
/// named alone, it throws with that reason).
Catalogue catalogue(const std::filesystem::path& map_file, const std::vector<std::filesystem::path>& track_paths,
                    const std::string& movement, const ReplayParams& params);
/// The same from a loaded map and tracks (tests); `files` names the tracks' files in order.
Catalogue catalogue(maps::LaneletMap map, std::vector<interaction::Track> tracks, const std::string& movement,
                    const ReplayParams& params);

}  // namespace ctp::replay
