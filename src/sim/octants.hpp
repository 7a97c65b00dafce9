#pragma once
// Direction octants for culling what a LiDAR sweep tests: a beam only meets the people and the
// shapes whose cone, seen from the sensor's path over the sweep, covers its direction's octant.

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace stepaside::sim {

/// Octant of a direction's ground-plane projection (by the signs of x and y and which is larger).
inline int octant(const Eigen::Vector3d& d) {
  return (d.y() < 0.0) << 2 | (d.x() < 0.0) << 1 | (std::abs(d.y()) > std::abs(d.x()));
}

/// The octants of the ground-plane directions within `half` (rad, at most pi) of the angle
/// `middle`: those of angles sampled across the cone less than an octant apart (plus both
/// edges), the cone widened a little so that rounding at octant borders cannot drop one.
inline std::array<bool, 8> octants_of_cone(double middle, double half) {
  std::array<bool, 8> in{};
  half += 1e-6;
  const int samples = 2 + static_cast<int>(2.0 * half / (M_PI / 8));
  for (int i = 0; i <= samples; ++i) {
    const double angle = middle - half + 2.0 * half * i / samples;
    in[octant({std::cos(angle), std::sin(angle), 0.0})] = true;
  }
  return in;
}

}  // namespace stepaside::sim
