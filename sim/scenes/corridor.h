#pragma once
// A straight multi-lane corridor, shared by the Bottleneck and the Tollgate plug-ins.
#include <string>
#include <vector>

#include "sim/road_network.h"

namespace copo::sim {

// Builds one direction of a straight multi-lane corridor along x, section by section, for the
// Bottleneck and the Tollgate. Lane k sits at lateral slot k (0 next to the centre line
// y = -1.75; forward traffic below it, the opposite direction above). Each section connects
// after every road that ended the previous one.
class CorridorBuilder {
 public:
  CorridorBuilder(RoadNetwork& net, int direction, const std::string& prefix)
      : net_(net), dir_(direction), prefix_(prefix) {}
  // A road from x = x0 to x = x1 whose lane k runs straight from slot start_slot[k] to slot
  // end_slot[k] (a fan where they differ).
  int section(const std::string& name, double x0, double x1, const std::vector<double>& start_slot,
              const std::vector<double>& end_slot, LineType left, LineType between, LineType right);
  // MetaDrive's widening or narrowing: the lanes 0 .. through-1 go on straight as one road with
  // only `left` for a line, and each move {from slot, to slot} is a road of its own made of two
  // opposite arcs of equal radius (an S-curve) with no lines, the last move's right edge `edge`.
  // Returns the straight road.
  int shift(const std::string& name, double x0, double x1, int through,
            const std::vector<std::pair<int, int>>& moves, LineType left, LineType edge);

 private:
  Vec2 point(double x, double slot) const;
  int add(Road road);
  RoadNetwork& net_;
  int dir_;
  std::string prefix_;
  std::vector<int> last_;
  std::vector<int> ends_;  // the roads of the section being built
};

}  // namespace copo::sim
