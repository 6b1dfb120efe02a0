#pragma once
// The immutable road network of a scene: directed roads made of parallel lanes (lane 0 is the
// leftmost, next to the centre line), their connections, spawn slots and precomputed routes.
// Built once per scene kind and shared read-only by every world state that uses it.
#include <span>
#include <string>
#include <vector>

#include "sim/lane.h"

namespace copo::sim {

struct Road {
  int id = -1;
  std::string name;
  std::vector<Lane> lanes;
  // Lane i continues on lane min(i, n - 1) of each successor road with n lanes; a road that
  // widens fans all its lanes out of the predecessor's last lane (successor_lane()).
  std::vector<int> next;
  std::vector<int> prev;
  bool spawn = false;              // inbound entry road: agents spawn here
  bool destination = false;        // outbound exit road: agents may be sent here
  bool sidewalk_right = false;     // a 3 m sidewalk beyond the right edge (drawn; it is off-road)
  int arm = -1;                    // index of the arm an entry/exit road belongs to
  bool fan = false;                // lanes converge or diverge (widening / narrowing sections)
  bool single_spawn_slot = false;  // one slot at s = 4 whatever the length (Parking Lot)
  // Where the spawn slots begin along the road: MetaDrive's first road of every scene is a 10 m
  // lead-in road before its spawn road, so the slots of ours that stands for both start 10 m in.
  double spawn_from = 0.0;
  // MetaDrive builds this road as two, split at this s (its 10 m lead-in road at each scene's
  // origin), so its broken lines' dashes start again there (sim/line_detector.h). 0: one road.
  double line_split = 0.0;
  // A scene-defined area the road belongs to, for the scene's rules (sim/scene_rules.h): a
  // parking space's index, the toll block. -1: none.
  int zone = -1;
  bool zone_entry = false;  // the road into its zone (a destination)
  double success_s = -1;    // success once s >= this on a destination road; -1: 5 m from the end
  int priority = 0;         // right of way at crossings and merges (the rule-based driver yields
                            // to higher priority): the ring of a roundabout, straight movements
};

// The lane of road `to` that lane `lane` of a road with `from_lanes` lanes continues on.
inline int successor_lane(int lane, int to_lanes) { return lane < to_lanes ? lane : to_lanes - 1; }

struct SpawnSlot {
  int road = -1;
  int lane = -1;
  int index = 0;  // j: slot centre at s = 4 + 8 j; j = 0 is the upstream end of the lane
  double s = 0.0;
};

// Where two lanes of different roads cross or merge: the first point of this lane whose centre
// line comes within 2.5 m of the other's (s_self), and the matching point on the other (s_other).
struct LaneConflict {
  int road = -1;
  int lane = -1;
  double s_self = 0.0;
  double s_other = 0.0;
};

struct Bounds {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
};

struct LaneRef {
  int road = -1;
  int lane = -1;
  LaneCoord coord;
  bool valid() const { return road >= 0; }
};

class RoadNetwork {
 public:
  static constexpr double kSlotSpacing = 8.0;
  static constexpr double kSlotWidth = 3.0;
  static constexpr double kSpawnMargin = 10.0;  // usable spawn length = road length - 10 m
  static constexpr double kSidewalkWidth = 3.0;

  explicit RoadNetwork(std::string name) : name_(std::move(name)) {}

  int add_road(Road road);
  void connect(int from, int to);
  // Computes spawn slots and all shortest routes. Must be called once, after the last road.
  void finalize();
  // Road network version 2: the right edge of every road, where a continuous white line, is
  // MetaDrive's SIDE line, with a sidewalk beyond it (LineType::kSide). Before finalize().
  void mark_road_edges_side();

  const std::string& name() const { return name_; }
  const Road& road(int id) const { return roads_[id]; }
  // Builders set flags on roads they added; not available after finalize().
  Road& mutable_road(int id);
  int num_roads() const { return static_cast<int>(roads_.size()); }
  std::span<const Road> roads() const { return roads_; }
  std::span<const int> spawn_roads() const { return spawn_roads_; }
  std::span<const int> destination_roads() const { return destination_roads_; }
  std::span<const SpawnSlot> spawn_slots() const { return slots_; }
  // The slots as this project placed them before (spawn_from ignored), for old checkpoints.
  std::span<const SpawnSlot> spawn_slots(bool from_road_start) const {
    return from_road_start ? legacy_slots_ : slots_;
  }
  int spawn_capacity() const { return static_cast<int>(slots_.size()); }
  // The roads into zones 0, 1, ... (Parking Lot: its spaces); zero where no road enters one.
  int num_zone_entries() const { return static_cast<int>(zone_entries_.size()); }
  int zone_entry_road(int zone) const { return zone_entries_[zone]; }

  // Fewest-roads route from `from` to `to`, both included; empty when unreachable.
  const std::vector<int>& route(int from, int to) const { return routes_[from * num_roads() + to]; }
  // Destination roads reachable from `road` (where an agent spawned there may be sent).
  const std::vector<int>& reachable_destinations(int road) const { return reachable_[road]; }

  // The lane of `road` that contains p (centre of the lane nearest first), or an invalid ref.
  LaneRef locate_on_road(int road, Vec2 p) const;
  // Any lane of the network that contains p, searching every road; invalid when off-road.
  LaneRef locate(Vec2 p) const;

  Bounds bounds() const;

  // Crossings and merges of lane `lane` of road `road` with lanes of other roads (computed by
  // finalize(); diverging lanes that share their start and consecutive roads are not conflicts).
  const std::vector<LaneConflict>& conflicts(int road, int lane) const {
    return conflicts_[lane_base_[road] + lane];
  }

 private:
  std::string name_;
  std::vector<Road> roads_;
  std::vector<int> spawn_roads_;
  std::vector<int> destination_roads_;
  std::vector<SpawnSlot> slots_;
  std::vector<SpawnSlot> legacy_slots_;
  std::vector<std::vector<int>> routes_;
  std::vector<std::vector<int>> reachable_;
  std::vector<int> zone_entries_;
  std::vector<int> lane_base_;
  std::vector<std::vector<LaneConflict>> conflicts_;
  void compute_conflicts();
  bool finalized_ = false;
};

// Builds roads lane by lane from the pose of lane 0's centre line, as a pen that moves on.
class RoadPen {
 public:
  RoadPen(Vec2 start, double heading, int num_lanes, double lane_width)
      : pos_(start), heading_(heading), num_lanes_(num_lanes), width_(lane_width) {}
  std::vector<Lane> straight(double length);
  // turn = +1 left, -1 right; `radius` is lane 0's radius, `sweep_deg` the unsigned angle.
  std::vector<Lane> arc(double radius, double sweep_deg, int turn);
  Vec2 pos() const { return pos_; }
  double heading() const { return heading_; }

 private:
  Vec2 pos_;
  double heading_;
  int num_lanes_;
  double width_;
};

// Sets the line types of a road's lanes: `left` on lane 0's left, `between` between lanes,
// `right` on the last lane's right.
void set_lines(std::vector<Lane>& lanes, LineType left, LineType between, LineType right);

}  // namespace copo::sim
