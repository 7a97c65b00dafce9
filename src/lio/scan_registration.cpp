#include "lio/scan_registration.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "lio/plane.hpp"

namespace stepaside::lio {

RegistrationResult register_scan(const VoxelHashMap& map, const std::vector<Eigen::Vector3d>& scan,
                                 const Pose3& initial, const ScanRegistrationConfig& config) {
  RegistrationResult result;
  result.T_map_scan = initial;
  Eigen::Matrix3d R = initial.rotation();
  Eigen::Vector3d t = initial.t;
  std::vector<Neighbor> neighbors;
  const double c2 = config.kernel_scale * config.kernel_scale;

  for (int iter = 0; iter < config.max_iterations; ++iter) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    int n = 0;
    double sum_r2 = 0.0;
    for (const auto& p : scan) {
      const Eigen::Vector3d Rp = R * p;
      const Eigen::Vector3d q = Rp + t;
      map.knn(q, config.num_match_points, neighbors);
      if (static_cast<int>(neighbors.size()) < config.num_match_points) continue;
      const auto plane = fit_plane(neighbors, config.plane_thr);
      if (!plane) continue;
      const double r = plane->distance(q);
      if (std::abs(r) > config.max_residual) continue;
      // q(dtheta, dt) = exp(dtheta) R p + t + dt, so dr/dtheta = (R p x n)^T and dr/dt = n^T.
      Eigen::Matrix<double, 6, 1> J;
      J << Rp.cross(plane->normal), plane->normal;
      const double w = 1.0 / (1.0 + r * r / c2);  // Cauchy: IRLS weight
      H.noalias() += w * J * J.transpose();
      g.noalias() += w * r * J;
      sum_r2 += r * r;
      ++n;
    }
    result.iterations = iter + 1;
    result.correspondences = n;
    result.information = H;
    if (n < config.min_correspondences) {
      result.valid = false;
      result.T_map_scan = initial;
      return result;
    }
    result.rms_residual = std::sqrt(sum_r2 / n);
    // A tiny Levenberg damping keeps the step finite along directions the scene leaves free
    // (a corridor's axis) without biasing the constrained ones.
    const double damping = 1e-9 * H.diagonal().maxCoeff();
    const Eigen::Matrix<double, 6, 1> dx =
        -(H + damping * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(g);
    if (!dx.allFinite()) {
      result.valid = false;
      result.T_map_scan = initial;
      return result;
    }
    R = so3_exp(dx.head<3>()).toRotationMatrix() * R;
    t += dx.tail<3>();
    result.T_map_scan = Pose3(R, t);
    result.valid = true;
    if (dx.head<3>().norm() < config.converged_rotation && dx.tail<3>().norm() < config.converged_translation) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace stepaside::lio
