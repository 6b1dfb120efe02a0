#pragma once
// The Parking Lot's rules: an agent from an entrance is sent to a space nobody else is heading
// for, and holds it until it ends; an agent leaving a space is sent to an exit. Initial agents
// in spaces are placed first, so entrance agents choose among the spaces still free.
#include <vector>

#include "sim/scene_rules.h"

namespace copo::sim {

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
