#pragma once
// Point-to-segment geometry in the plane, shared by the behaviour (back on course?), the
// pipeline (where on the global path is the robot?) and the run metrics (path deviation).

#include <Eigen/Core>
#include <algorithm>

namespace stepaside {

/// The point of segment a-b closest to p (a when the segment has no length).
inline Eigen::Vector2d closest_on_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + s * ab;
}

inline double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (closest_on_segment(p, a, b) - p).norm();
}

}  // namespace stepaside
