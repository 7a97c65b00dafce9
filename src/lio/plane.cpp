#include "lio/plane.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace stepaside::lio {

std::optional<Plane> fit_plane(const std::vector<Neighbor>& neighbors, double plane_thr) {
  if (neighbors.size() < 3) return std::nullopt;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& n : neighbors) centroid += n.point;
  centroid /= static_cast<double>(neighbors.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& n : neighbors) {
    const Eigen::Vector3d d = n.point - centroid;
    scatter += d * d.transpose();
  }
  // Eigenvalues ascending: the first eigenvector is the normal. If the middle eigenvalue is tiny
  // too the points lie on a line, which any plane through that line fits: no usable normal.
  // The closed-form 3x3 solver: several times faster than the iterative one, and exact enough
  // for the smallest eigenvector whenever it is well separated, which the checks below require.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter);
  const Eigen::Vector3d lambda = eig.eigenvalues();
  if (!(lambda(1) > 1e-6 * lambda(2))) return std::nullopt;
  Plane plane;
  plane.normal = eig.eigenvectors().col(0).normalized();
  plane.offset = -plane.normal.dot(centroid);
  for (const auto& n : neighbors)
    if (std::abs(plane.distance(n.point)) > plane_thr) return std::nullopt;
  return plane;
}

}  // namespace stepaside::lio
