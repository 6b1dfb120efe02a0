#pragma once
// The Parking Lot's rules: an agent from an entrance is sent to a space nobody else is heading
// for, and holds it until it ends; an agent leaving a space is sent to an exit. Initial agents
// in spaces are placed first, so entrance agents choose among the spaces still free.
#include <memory>
#include <vector>

#include "sim/road_network.h"
#include "sim/scene_rules.h"

namespace copo::sim {

// The networks (road network versions 1 and 2; sim/scene_config.h).
std::shared_ptr<const RoadNetwork> build_parking_lot_first();
std::shared_ptr<const RoadNetwork> build_parking_lot_metadrive();
// The T-junction east of the aisle, between the aisle's east end (aisle_end, eastbound) and its
// west-bound start (aisle_start), with the scene's spawn and destination flags;
// metadrive_lines: its through road lined as MetaDrive's (version 2).
void add_parking_t_junction(RoadNetwork& net, int aisle_end, int aisle_start, int west_in,
                            int west_out, bool metadrive_lines);

class ParkingLotRules : public SceneRules {
 public:
  // The agent heading for space k (0-based), or -1 when it is free.
  AgentId holder(int space) const { return holder_.at(space); }

  void reset(const RoadNetwork& net) override;
  bool spawns_first(const RoadNetwork& net, const SpawnSlot& slot) const override;
  void destinations(const RoadNetwork& net, int road, std::vector<int>& out) const override;
  void on_destination(const RoadNetwork& net, int destination, AgentId id) override;
  bool may_respawn(const RoadNetwork& net, const SpawnSlot& slot) const override;
  void on_end(const RoadNetwork& net, const AgentState& agent) override;

 private:
  std::vector<AgentId> holder_;
};

}  // namespace copo::sim
