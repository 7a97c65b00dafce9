#pragma once
// LiDAR-only registration of a scan against the voxel map: point-to-plane Gauss-Newton on SE(3)
// with iteratively reweighted least squares. Each iteration re-associates every scan point with a
// plane fitted to its 5 nearest map points (lio/plane.hpp), so the matcher is the same one the
// point-wise odometry's measurement model uses, only solved for a whole scan at once.
// It is the frame-based baseline's update and the real-data check of the matcher.

#include <Eigen/Core>
#include <vector>

#include "core/pose.hpp"
#include "lio/voxel_hash_map.hpp"

namespace stepaside::lio {

struct ScanRegistrationConfig {
  int num_match_points = 5;
  double plane_thr = 0.1;
  double max_residual = 1.0;
  double kernel_scale = 0.1;
  int max_iterations = 30;
  double converged_rotation = 1e-5;
  double converged_translation = 1e-4;
  int min_correspondences = 20;

  template <class V>
  void visit(V& v) {
    v("num_match_points", num_match_points, "map neighbours a plane is fitted to (Point-LIO NUM_MATCH_POINTS)");
    v("plane_thr", plane_thr,
      "a plane is used only if every neighbour is within this distance of it, m (Point-LIO "
      "plane_thr; its maintainers suggest 0.05 for a MID360 indoors)");
    v("max_residual", max_residual,
      "point-to-plane distances beyond this are not correspondences, m (about the initial pose "
      "error the registration is expected to absorb)");
    v("kernel_scale", kernel_scale,
      "scale of the Cauchy robust kernel, m: residuals much larger weigh little (moving people, "
      "wrong associations)");
    v("max_iterations", max_iterations, "Gauss-Newton iterations at most");
    v("converged_rotation", converged_rotation, "stop when an update rotates less than this, rad");
    v("converged_translation", converged_translation, "... and translates less than this, m");
    v("min_correspondences", min_correspondences,
      "fewer point-to-plane correspondences than this is a failure (pose left unchanged)");
  }
};

struct RegistrationResult {
  Pose3 T_map_scan;            ///< the scan's pose in the map frame
  bool converged = false;      ///< the last update was below the convergence thresholds
  bool valid = false;          ///< enough correspondences in every iteration
  int iterations = 0;
  int correspondences = 0;     ///< in the last iteration
  double rms_residual = 0.0;   ///< of the last iteration's correspondences, m
  /// J^T W J of the last iteration (rotation first, then translation; left perturbation in the
  /// map frame). Its small eigenvalues reveal directions the scene does not constrain.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

/// Registers `scan` (points in the scan frame, m; downsample it first) against `map`, starting
/// from `initial` (T_map_scan).
RegistrationResult register_scan(const VoxelHashMap& map, const std::vector<Eigen::Vector3d>& scan,
                                 const Pose3& initial, const ScanRegistrationConfig& config = {});

}  // namespace stepaside::lio
