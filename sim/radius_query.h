#pragma once
// Who is near whom: the one radius rule (squared centre distance <= radius^2) behind
// neighbourhood rewards, the mean-field and concat critics, and Scene::agents_within.

namespace copo::sim {

class RadiusQuery {
 public:
  RadiusQuery(double x, double y, double radius) : x_(x), y_(y), r2_(radius * radius) {}
  // Whether (x, y) is within the radius; `d2` receives the squared distance.
  bool contains(double x, double y, double* d2 = nullptr) const {
    const double dx = x - x_, dy = y - y_;
    const double d = dx * dx + dy * dy;
    if (d2) *d2 = d;
    return d <= r2_;
  }

 private:
  double x_, y_, r2_;
};

}  // namespace copo::sim
