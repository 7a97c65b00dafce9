#pragma once
// The settings of the LiDAR-inertial odometry: what both filters share (extrinsics, IMU input,
// initialisation, map, downsampling, health checks), and a section for each (`pointwise`,
// `frame`). `odometry` selects the filter (lio/make_odometry.hpp), so a YAML file switches the
// perception pipeline between them with one line.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "lio/extrinsics.hpp"
#include "lio/imu_input.hpp"
#include "lio/scan_registration.hpp"
#include "lio/static_initializer.hpp"
#include "lio/voxel_hash_map.hpp"

namespace stepaside::lio {

/// Point-to-plane association of the point-wise filter (the frame filter's is in ScanRegistrationConfig).
struct PlaneMatchConfig {
  int num_match_points = 5;
  double plane_thr = 0.1;
  double match_s = 81.0;
  double max_residual = 0.5;

  template <class V>
  void visit(V& v) {
    v("num_match_points", num_match_points, "map neighbours a plane is fitted to (Point-LIO NUM_MATCH_POINTS)");
    v("plane_thr", plane_thr, "a plane is used only if every neighbour is within this distance of it, m (Point-LIO plane_thr)");
    v("match_s", match_s,
      "a residual r of a point at range |p| is used only if |p| > match_s r^2 (Point-LIO match_s): far "
      "points may be further off their plane");
    v("max_residual", max_residual, "larger point-to-plane distances are never correspondences, m");
  }
};

/// When a frame counts as diverged.
struct HealthConfig {
  double max_speed = 10.0;
  double max_position_std = 1.0;
  double max_rotation_std = 0.5;
  double max_mean_residual = 0.25;
  int min_points_for_residual_check = 50;

  template <class V>
  void visit(V& v) {
    v("max_speed", max_speed, "a faster estimated velocity is divergence, m/s (a Go1 trots below 2)");
    v("max_position_std", max_position_std, "a larger position standard deviation is divergence, m");
    v("max_rotation_std", max_rotation_std, "a larger rotation standard deviation is divergence, rad");
    v("max_mean_residual", max_mean_residual,
      "a frame whose matched points lie farther than this from their planes on average does not fit "
      "the map: divergence, m");
    v("min_points_for_residual_check", min_points_for_residual_check,
      "the residual check needs at least this many matched points in the frame");
  }
};

/// The reason a filter state fails the health checks, or nothing. Covariances are the
/// diagonal variances of rotation (rad^2) and position (m^2).
std::optional<std::string> health_problem(const HealthConfig& config, bool finite, const Eigen::Vector3d& velocity,
                                          const Eigen::Vector3d& rotation_var, const Eigen::Vector3d& position_var,
                                          int matched, double mean_residual);

/// Standard deviations of the state at (re-)initialisation.
struct InitialUncertainty {
  double rotation = 0.01;
  double position = 0.01;
  double velocity = 0.2;
  double gyro_bias = 0.01;
  double accel_bias = 0.1;

  template <class V>
  void visit(V& v) {
    v("rotation", rotation, "rad");
    v("position", position, "m");
    v("velocity", velocity, "m/s");
    v("gyro_bias", gyro_bias, "rad/s");
    v("accel_bias", accel_bias, "m/s^2");
  }
};

/// PointwiseLio only.
struct PointwiseConfig {
  PlaneMatchConfig match;
  double group_duration = 0.001;
  int max_iterations = 3;
  double gyro_meas_cov = 0.01;
  double accel_meas_cov = 0.01;
  double gyro_process_noise = 1000.0;
  double accel_process_noise = 500.0;

  template <class V>
  void visit(V& v) {
    v("match", match, "point-to-plane association");
    v("group_duration", group_duration, "points within this time share one propagation and update, s");
    v("max_iterations", max_iterations, "iterations of the iterated update per point group");
    v("gyro_meas_cov", gyro_meas_cov, "gyro measurement variance, (rad/s)^2 (Point-LIO imu_meas_omg_cov)");
    v("accel_meas_cov", accel_meas_cov, "accelerometer measurement variance, (m/s^2)^2 (Point-LIO imu_meas_acc_cov)");
    v("gyro_process_noise", gyro_process_noise,
      "variance growth of the angular-rate state, (rad/s)^2/s (Point-LIO gyr_cov_output)");
    v("accel_process_noise", accel_process_noise,
      "variance growth of the specific-force state, (m/s^2)^2/s (Point-LIO acc_cov_output)");
  }
};

/// FrameLio only.
struct FrameConfig {
  /// FAST-LIO-like: a few re-associating iterations per scan (the filter fuses the result).
  ScanRegistrationConfig registration{.max_residual = 0.5, .max_iterations = 5};
  double gyro_input_cov = 0.01;
  double accel_input_cov = 0.1;

  template <class V>
  void visit(V& v) {
    v("registration", registration, "the whole-scan point-to-plane registration");
    v("gyro_input_cov", gyro_input_cov, "gyro noise variance as an input, (rad/s)^2 (Point-LIO gyr_cov_input)");
    v("accel_input_cov", accel_input_cov, "accelerometer noise variance as an input, (m/s^2)^2 (Point-LIO acc_cov_input)");
  }
};

struct LioConfig {
  std::string odometry = "pointwise";
  ExtrinsicsConfig extrinsics;
  ImuInputConfig imu;
  StaticInitConfig init;
  HealthConfig health;
  InitialUncertainty initial;
  VoxelHashMapConfig map{.voxel_size = 0.5, .max_points_per_voxel = 20, .min_point_spacing = 0.2,
                         .nearby_type = 6, .max_voxels = 100000};
  double map_radius = 40.0;
  double blind = 0.3;
  double scan_leaf_size = 0.5;
  double lidar_meas_cov = 0.01;
  double gyro_bias_noise = 1e-4;
  double accel_bias_noise = 1e-4;
  double gravity = kStandardGravity;
  PointwiseConfig pointwise;
  FrameConfig frame;

  template <class V>
  void visit(V& v) {
    v("odometry", odometry, "which filter: pointwise (Point-LIO style) or frame (the frame-based baseline)");
    v("extrinsics", extrinsics, "IMU -> LiDAR and LiDAR -> base");
    v("imu", imu, "IMU units, saturation and gap detection");
    v("init", init, "initialisation from a static period");
    v("health", health, "divergence checks");
    v("initial", initial, "state standard deviations at (re-)initialisation");
    v("map", map, "the incremental voxel map (min_point_spacing plays Point-LIO's filter_size_map)");
    v("map_radius", map_radius, "map voxels farther than this from the robot are dropped, m");
    v("blind", blind, "points closer to the sensor are dropped (robot body, blind zone), m");
    v("scan_leaf_size", scan_leaf_size,
      "one point per leaf of this size goes into the update and the map (Point-LIO filter_size_surf), m; "
      "every point is still placed and output");
    v("lidar_meas_cov", lidar_meas_cov, "point-to-plane residual variance, m^2 (Point-LIO lidar_meas_cov)");
    v("gyro_bias_noise", gyro_bias_noise, "gyro bias variance growth, (rad/s)^2/s (Point-LIO b_gyr_cov)");
    v("accel_bias_noise", accel_bias_noise, "accelerometer bias variance growth, (m/s^2)^2/s (Point-LIO b_acc_cov)");
    v("gravity", gravity, "gravity magnitude, m/s^2");
    v("pointwise", pointwise, "settings of the point-wise filter");
    v("frame", frame, "settings of the frame-based baseline");
  }
};

}  // namespace stepaside::lio
