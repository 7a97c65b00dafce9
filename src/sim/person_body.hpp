#pragma once
// The shape of a walking person as the LiDAR sees it: a torso (vertical capsule), a head
// (sphere) and two legs (capsules from the hips to the feet) that swing with the walking phase.
// Every part is intersected analytically. Proportions (fractions of the height) and albedos are
// in person_body.cpp and docs/simulator.md.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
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

/// Linear interpolation of two snapshots of one person (s in [0, 1]; heading and phase take the
/// shorter way round; the heading comes out in [-pi, pi)). Present only if present in both.
PersonBody interpolate(const PersonBody& a, const PersonBody& b, double s);

/// Does the ray segment origin + s * dir, s in [0, max_range], meet the solid vertical cylinder
/// of `radius` around `center` between heights `bottom` and `top`? The cheap pre-test before
/// intersect(), inline because the LiDAR runs it for every beam and nearby person.
inline bool ray_meets_cylinder(const Eigen::Vector2d& center, double radius, double bottom,
                               double top, const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& dir, double max_range) {
  // The chord of the ray through the circle in the ground plane, clipped to the segment ...
  const Eigen::Vector2d w = center - origin.head<2>();
  const Eigen::Vector2d dxy = dir.head<2>();
  const double a = dxy.squaredNorm(), along = w.dot(dxy);  // closest approach at s = along / a
  double lo = 0.0, hi = max_range;
  if (a > 1e-18) {
    const double gap2 = w.squaredNorm() - along * along / a, r2 = radius * radius;
    if (gap2 > r2) return false;
    const double half = std::sqrt((r2 - gap2) / a), closest = along / a;
    lo = std::max(lo, closest - half);
    hi = std::min(hi, closest + half);
    if (lo > hi) return false;
  } else if (w.squaredNorm() > radius * radius) {
    return false;  // a vertical ray beside the cylinder
  }
  // ... passes between bottom and top somewhere along it.
  const double z_lo = origin.z() + lo * dir.z(), z_hi = origin.z() + hi * dir.z();
  return std::min(z_lo, z_hi) <= top && std::max(z_lo, z_hi) >= bottom;
}

/// Nearest intersection of the ray origin + s * dir (dir unit) with the body, s in (0, max_range].
std::optional<RayHit> intersect(const PersonBody& body, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& dir, double max_range);

}  // namespace stepaside::sim
