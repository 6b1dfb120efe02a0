#pragma once
// A straight multi-lane corridor, shared by the Bottleneck and the Tollgate plug-ins.
#include <string>
#include <vector>

#include "sim/road_network.h"

namespace copo::sim {

// Builds one direction of a straight multi-lane corridor along x, section by section, for the
// Bottleneck and the Tollgate. Lane k sits at lateral slot k (0 next to the centre line
// y = -1.75; forward traffic below it, the opposite direction above); a section may move each
// lane from one slot to another (fans).
class CorridorBuilder {
 public:
  CorridorBuilder(RoadNetwork& net, int direction, const std::string& prefix)
      : net_(net), dir_(direction), prefix_(prefix) {}
  // Adds a road from x = x0 to x = x1 whose lane k runs from slot start_slot[k] to slot
  // end_slot[k], and connects it after the previous section.
  int section(const std::string& name, double x0, double x1, const std::vector<double>& start_slot,
              const std::vector<double>& end_slot, LineType left, LineType between, LineType right);

 private:
  Vec2 point(double x, double slot) const;
  RoadNetwork& net_;
  int dir_;
  std::string prefix_;
  int last_ = -1;
};

}  // namespace copo::sim
