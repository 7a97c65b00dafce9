#pragma once
// Local planes for point-to-plane residuals, fitted to a point's nearest map neighbours as
// Point-LIO does: the least-squares plane of the (5) neighbours, kept only if every neighbour lies
// within `plane_thr` of it, so a neighbourhood that straddles an edge, a corner or clutter gives
// no residual at all instead of a wrong one.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "lio/voxel_hash_map.hpp"

namespace stepaside::lio {

/// The plane {x : normal . x + offset = 0}, normal of unit length.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;

  /// Signed distance of p from the plane, m.
  double distance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
};

/// The total-least-squares plane through `neighbors` (centroid and the direction of least
/// spread), or nothing if there are fewer than 3, they are (nearly) collinear, or any of them is
/// farther than `plane_thr` (m) from the plane.
std::optional<Plane> fit_plane(const std::vector<Neighbor>& neighbors, double plane_thr);

}  // namespace stepaside::lio
