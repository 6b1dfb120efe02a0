#pragma once
// MetaDrive 0.2.5's reported frame against ours. MetaDrive reports Panda3D's world with y
// negated (its README: panda_position(x, y) = (x, -y)), so headings there turn clockwise; ours is
// Panda3D's own orientation (counter-clockwise, steering positive to the left, as MetaDrive's
// actions are), shifted so that every scene's first road has its centre line at y = -1.75:
// MetaDrive's lane 0 runs along y = 0, ours along y = -3.5. Actions need no mapping.
namespace copo::sim::replay {

inline constexpr double kMetadriveYOffset = -3.5;

struct Pose2 {
  double x = 0, y = 0, heading = 0;
};

inline Pose2 from_metadrive(double x, double y, double heading) {
  return {x, -y + kMetadriveYOffset, -heading};
}
inline Pose2 to_metadrive(double x, double y, double heading) {
  return {x, -(y - kMetadriveYOffset), -heading};
}

}  // namespace copo::sim::replay
