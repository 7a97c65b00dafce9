#pragma once
// The shape of a walking person as the LiDAR sees it: a torso (vertical capsule), a head
// (sphere) and two legs (capsules from the hips to the feet) that swing with the walking phase.
// Every part is intersected analytically.

#include <Eigen/Core>
#include <optional>

#include "sim/world.hpp"

namespace stepaside::sim {

struct PersonBody {
  std::int32_t id = 1;           ///< person id, also the point label (>= 1)
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< ground point under the pelvis
  double heading = 0.0;          ///< walking direction, rad
  double height = 1.75;          ///< m (1.6-1.9 for people in scenarios)
  double gait_phase = 0.0;       ///< rad; legs swing as sin(gait_phase)
  double stride = 0.0;           ///< current foot swing amplitude, m (0 when standing)
  bool present = true;           ///< false: not in the scene (not cast against)

  /// Radius of a vertical cylinder that contains the whole body (for a cheap pre-test).
  double bounding_radius() const;
};

/// Linear interpolation of two snapshots of one person (s in [0, 1]; the phase unwrapped).
PersonBody interpolate(const PersonBody& a, const PersonBody& b, double s);

/// Nearest intersection of the ray origin + s * dir (dir unit) with the body, s in (0, max_range].
std::optional<RayHit> intersect(const PersonBody& body, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& dir, double max_range);

}  // namespace stepaside::sim
