#include "sim/road_network.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

namespace copo::sim {

int RoadNetwork::add_road(Road road) {
  if (finalized_) throw std::logic_error("RoadNetwork::add_road after finalize");
  road.id = static_cast<int>(roads_.size());
  roads_.push_back(std::move(road));
  return roads_.back().id;
}

Road& RoadNetwork::mutable_road(int id) {
  if (finalized_) throw std::logic_error("RoadNetwork::mutable_road after finalize");
  return roads_.at(id);
}

void RoadNetwork::connect(int from, int to) {
  roads_.at(from).next.push_back(to);
  roads_.at(to).prev.push_back(from);
}

void RoadNetwork::finalize() {
  const int n = num_roads();
  for (const Road& r : roads_) {
    if (r.spawn) spawn_roads_.push_back(r.id);
    if (r.destination) destination_roads_.push_back(r.id);
    if (r.zone_entry) {
      if (r.zone >= static_cast<int>(zone_entries_.size())) zone_entries_.resize(r.zone + 1, -1);
      zone_entries_[r.zone] = r.id;
    }
  }
  // Spawn slots every 8 m along each spawn lane, over the road length minus 10 m.
  for (int rid : spawn_roads_) {
    const Road& r = roads_[rid];
    for (int li = 0; li < static_cast<int>(r.lanes.size()); ++li) {
      if (r.single_spawn_slot) {
        legacy_slots_.push_back({rid, li, 0, 0.5 * kSlotSpacing});
        slots_.push_back({rid, li, 0, r.spawn_from + 0.5 * kSlotSpacing});
        continue;
      }
      // As many slots as the whole road's length gives; shifted by spawn_from (MetaDrive's).
      const double usable = r.lanes[li].length() - kSpawnMargin;
      for (int j = 0;; ++j) {
        const double s = 0.5 * kSlotSpacing + kSlotSpacing * j;
        if (s + 0.5 * kSlotSpacing > usable + 1e-9) break;
        legacy_slots_.push_back({rid, li, j, s});
        slots_.push_back({rid, li, j, r.spawn_from + s});
      }
    }
  }
  // Breadth-first search from every road gives the fewest-roads route to every other.
  routes_.assign(static_cast<size_t>(n) * n, {});
  for (int src = 0; src < n; ++src) {
    std::vector<int> parent(n, -1);
    std::vector<char> seen(n, 0);
    std::deque<int> queue{src};
    seen[src] = 1;
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop_front();
      for (int v : roads_[u].next) {
        if (!seen[v]) {
          seen[v] = 1;
          parent[v] = u;
          queue.push_back(v);
        }
      }
    }
    for (int dst = 0; dst < n; ++dst) {
      if (!seen[dst]) continue;
      std::vector<int>& path = routes_[src * n + dst];
      for (int v = dst; v != -1; v = parent[v]) path.push_back(v);
      std::reverse(path.begin(), path.end());
    }
  }
  compute_conflicts();
  reachable_.assign(n, {});
  for (int src = 0; src < n; ++src)
    for (int dst : destination_roads_)
      if (!route(src, dst).empty()) reachable_[src].push_back(dst);
  finalized_ = true;
}

void RoadNetwork::compute_conflicts() {
  constexpr double kNear = 2.5, kStep = 0.5;
  struct Sampled {
    int road, lane;
    std::vector<Vec2> pts;
    Bounds box;
  };
  std::vector<Sampled> all;
  lane_base_.assign(roads_.size(), 0);
  for (const Road& r : roads_) {
    lane_base_[r.id] = static_cast<int>(all.size());
    for (int li = 0; li < static_cast<int>(r.lanes.size()); ++li) {
      const Lane& lane = r.lanes[li];
      Sampled sm{r.id, li, {}, {1e300, 1e300, -1e300, -1e300}};
      const int count = std::max(2, static_cast<int>(std::ceil(lane.length() / kStep)) + 1);
      for (int i = 0; i < count; ++i) {
        const Vec2 p = lane.position(lane.length() * i / (count - 1));
        sm.pts.push_back(p);
        sm.box = {std::min(sm.box.min_x, p.x), std::min(sm.box.min_y, p.y),
                  std::max(sm.box.max_x, p.x), std::max(sm.box.max_y, p.y)};
      }
      all.push_back(std::move(sm));
    }
  }
  conflicts_.assign(all.size(), {});
  // Roads up to two apart along the graph join end to start; their lanes meet by design.
  auto follows = [&](int a, int b) {
    for (int n1 : roads_[a].next) {
      if (n1 == b) return true;
      for (int n2 : roads_[n1].next)
        if (n2 == b) return true;
    }
    return false;
  };
  auto adjacent = [&](int a, int b) { return follows(a, b) || follows(b, a); };
  for (size_t i = 0; i < all.size(); ++i) {
    for (size_t j = i + 1; j < all.size(); ++j) {
      const Sampled& A = all[i];
      const Sampled& B = all[j];
      if (A.road == B.road || adjacent(A.road, B.road)) continue;
      if (A.box.max_x + kNear < B.box.min_x || B.box.max_x + kNear < A.box.min_x ||
          A.box.max_y + kNear < B.box.min_y || B.box.max_y + kNear < A.box.min_y)
        continue;
      if ((A.pts.front() - B.pts.front()).norm() < 0.5) continue;  // diverging from one point
      const double la = roads_[A.road].lanes[A.lane].length(),
                   lb = roads_[B.road].lanes[B.lane].length();
      // First point of A near B, and first point of B near A.
      int ia = -1, ja = -1, ib = -1, jb = -1;
      for (size_t p = 0; p < A.pts.size() && ia < 0; ++p)
        for (size_t q = 0; q < B.pts.size(); ++q)
          if ((A.pts[p] - B.pts[q]).squared_norm() < kNear * kNear) {
            ia = static_cast<int>(p);
            ja = static_cast<int>(q);
            break;
          }
      if (ia < 0) continue;
      for (size_t q = 0; q < B.pts.size() && ib < 0; ++q)
        for (size_t p = 0; p < A.pts.size(); ++p)
          if ((A.pts[p] - B.pts[q]).squared_norm() < kNear * kNear) {
            ib = static_cast<int>(q);
            jb = static_cast<int>(p);
            break;
          }
      const double sa = la * ia / (A.pts.size() - 1), sa_other = lb * ja / (B.pts.size() - 1);
      const double sb = lb * ib / (B.pts.size() - 1), sb_other = la * jb / (A.pts.size() - 1);
      conflicts_[i].push_back({B.road, B.lane, sa, sa_other});
      conflicts_[j].push_back({A.road, A.lane, sb, sb_other});
    }
  }
}

LaneRef RoadNetwork::locate_on_road(int road, Vec2 p) const {
  const Road& r = roads_[road];
  LaneRef best;
  double best_abs_l = std::numeric_limits<double>::infinity();
  for (int li = 0; li < static_cast<int>(r.lanes.size()); ++li) {
    const LaneCoord c = r.lanes[li].local(p);
    if (r.lanes[li].contains(c) && std::abs(c.l) < best_abs_l) {
      best_abs_l = std::abs(c.l);
      best = {road, li, c};
    }
  }
  return best;
}

LaneRef RoadNetwork::locate(Vec2 p) const {
  for (int rid = 0; rid < num_roads(); ++rid) {
    LaneRef ref = locate_on_road(rid, p);
    if (ref.valid()) return ref;
  }
  return {};
}

Bounds RoadNetwork::bounds() const {
  Bounds b{1e300, 1e300, -1e300, -1e300};
  for (const Road& r : roads_) {
    for (const Lane& lane : r.lanes) {
      const int samples = 16;
      for (int i = 0; i <= samples; ++i) {
        const double s = lane.length() * i / samples;
        for (double l : {-0.5 * lane.width(), 0.5 * lane.width()}) {
          const Vec2 p = lane.position(s, l);
          b.min_x = std::min(b.min_x, p.x);
          b.min_y = std::min(b.min_y, p.y);
          b.max_x = std::max(b.max_x, p.x);
          b.max_y = std::max(b.max_y, p.y);
        }
      }
    }
  }
  return b;
}

std::vector<Lane> RoadPen::straight(double length) {
  std::vector<Lane> lanes;
  const Vec2 right = -unit_vector(heading_).left_normal();
  for (int i = 0; i < num_lanes_; ++i) {
    lanes.push_back(Lane::straight(pos_ + right * (i * width_), heading_, length, width_));
  }
  pos_ = lanes[0].end();
  return lanes;
}

std::vector<Lane> RoadPen::arc(double radius, double sweep_deg, int turn) {
  std::vector<Lane> lanes;
  const Vec2 left = unit_vector(heading_).left_normal();
  const Vec2 center = pos_ + left * (radius * turn);
  const Vec2 d = pos_ - center;
  const double phase = std::atan2(d.y, d.x);
  const double sweep = sweep_deg * kDegToRad;
  for (int i = 0; i < num_lanes_; ++i) {
    lanes.push_back(Lane::arc(center, radius + turn * i * width_, phase, sweep, turn, width_));
  }
  pos_ = lanes[0].end();
  heading_ = lanes[0].heading_at(lanes[0].length());
  return lanes;
}

void RoadNetwork::mark_road_edges_side() {
  for (Road& r : roads_)
    if (!r.lanes.empty() && r.lanes.back().right_line == LineType::kContinuousWhite)
      r.lanes.back().right_line = LineType::kSide;
}

void set_lines(std::vector<Lane>& lanes, LineType left, LineType between, LineType right) {
  for (size_t i = 0; i < lanes.size(); ++i) {
    lanes[i].left_line = i == 0 ? left : between;
    lanes[i].right_line = i + 1 == lanes.size() ? right : between;
  }
}

}  // namespace copo::sim
