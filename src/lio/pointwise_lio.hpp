#pragma once
// Point-wise LiDAR-inertial odometry after Point-LIO (He et al. 2023), the front end of the
// paper's perception (section "Improved Online Dynamic Object Detection"): an iterated
// error-state Kalman filter whose state is updated at the time of every LiDAR point group and
// every IMU sample, so the pose follows the trot's vibration between frames and a frame is never
// integrated with one pose.
//
// State (map frame = the gravity-aligned frame the filter was initialised in):
//   R, p     IMU orientation and position          v     IMU velocity, map frame
//   w, a     angular rate and specific force of the IMU, in the IMU frame
//   b_g, b_a gyro and accelerometer biases
// Process model (the "IMU as output" model: w and a are states driven by white noise, not inputs):
//   dR/dt = R [w]x,  dp/dt = v,  dv/dt = R a + g,  dw/dt = n_w,  da/dt = n_a,  db/dt = n_b
// Measurements:
//   IMU    w_m = w + b_g + n,  a_m = a + b_a + n, axis by axis; an axis reading at or near its
//          range is left out, so a saturated gyro or accelerometer does not drag the state to
//          the clipping limit: LiDAR residuals carry that axis until it reads again.
//   LiDAR  each point p_L at time t_j, placed with the pose at t_j, must lie on the plane fitted
//          to its 5 nearest map points: r = n . (R(t_j) (R_IL p_L + t_IL) + p(t_j)) + d = 0.
// Points are processed in groups of `group_duration` (Point-LIO groups equal time stamps; the
// MID360 stamps every point differently): one propagation and one iterated update per group,
// each point placed with the group's state carried to its own time at constant w and v.
//
// The map is an iVox-like VoxelHashMap of downsampled deskewed points, trimmed to a radius
// around the robot. See lio/odometry.hpp for the interface and the input/health rules.

#include <Eigen/Core>
#include <deque>
#include <optional>
#include <vector>

#include "lio/extrinsics.hpp"
#include "lio/frame_points.hpp"
#include "lio/imu_input.hpp"
#include "lio/odometry.hpp"
#include "lio/static_initializer.hpp"
#include "lio/voxel_hash_map.hpp"

namespace stepaside::lio {

/// The point-to-plane association shared by both odometries.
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
      "a frame whose matched points lie farther than this from their planes on average (before the "
      "update) does not fit the map: divergence, m");
    v("min_points_for_residual_check", min_points_for_residual_check,
      "the residual check needs at least this many matched points in the frame");
  }
};

struct PointwiseLioConfig {
  ExtrinsicsConfig extrinsics;
  ImuInputConfig imu;
  StaticInitConfig init;
  PlaneMatchConfig match;
  HealthConfig health;
  VoxelHashMapConfig map{.voxel_size = 0.5, .max_points_per_voxel = 20, .min_point_spacing = 0.1,
                         .nearby_type = 6, .max_voxels = 100000};
  double map_radius = 40.0;
  double blind = 0.3;
  double scan_leaf_size = 0.3;
  double group_duration = 0.001;
  int max_iterations = 3;
  double lidar_meas_cov = 0.01;
  double gyro_meas_cov = 0.01;
  double accel_meas_cov = 0.01;
  double gyro_process_noise = 1000.0;
  double accel_process_noise = 500.0;
  double gyro_bias_noise = 1e-4;
  double accel_bias_noise = 1e-4;
  double gravity = kStandardGravity;
  double init_rotation_std = 0.01;
  double init_position_std = 0.01;
  double init_velocity_std = 0.2;
  double init_gyro_bias_std = 0.01;
  double init_accel_bias_std = 0.1;

  template <class V>
  void visit(V& v) {
    v("extrinsics", extrinsics, "IMU -> LiDAR and LiDAR -> base");
    v("imu", imu, "IMU units, saturation and gap detection");
    v("init", init, "initialisation from a static period");
    v("match", match, "point-to-plane association");
    v("health", health, "divergence checks");
    v("map", map, "the incremental voxel map (Point-LIO filter_size_map ~ min_point_spacing)");
    v("map_radius", map_radius, "map voxels farther than this from the robot are dropped, m");
    v("blind", blind, "points closer to the sensor are dropped (robot body, blind zone), m");
    v("scan_leaf_size", scan_leaf_size,
      "one point per leaf of this size updates the filter (Point-LIO filter_size_surf), m; every point is "
      "still deskewed and output");
    v("group_duration", group_duration, "points within this time share one propagation and update, s");
    v("max_iterations", max_iterations, "iterations of the iterated update per point group");
    v("lidar_meas_cov", lidar_meas_cov, "point-to-plane residual variance, m^2 (Point-LIO lidar_meas_cov)");
    v("gyro_meas_cov", gyro_meas_cov, "gyro measurement variance, (rad/s)^2 (Point-LIO imu_meas_omg_cov)");
    v("accel_meas_cov", accel_meas_cov, "accelerometer measurement variance, (m/s^2)^2 (Point-LIO imu_meas_acc_cov)");
    v("gyro_process_noise", gyro_process_noise,
      "variance growth of the angular-rate state, (rad/s)^2/s (Point-LIO gyr_cov_output)");
    v("accel_process_noise", accel_process_noise,
      "variance growth of the specific-force state, (m/s^2)^2/s (Point-LIO acc_cov_output)");
    v("gyro_bias_noise", gyro_bias_noise, "gyro bias variance growth, (rad/s)^2/s (Point-LIO b_gyr_cov)");
    v("accel_bias_noise", accel_bias_noise, "accelerometer bias variance growth, (m/s^2)^2/s (Point-LIO b_acc_cov)");
    v("gravity", gravity, "gravity magnitude, m/s^2");
    v("init_rotation_std", init_rotation_std, "initial rotation uncertainty, rad");
    v("init_position_std", init_position_std, "initial position uncertainty, m");
    v("init_velocity_std", init_velocity_std, "initial velocity uncertainty, m/s");
    v("init_gyro_bias_std", init_gyro_bias_std, "initial gyro bias uncertainty, rad/s");
    v("init_accel_bias_std", init_accel_bias_std, "initial accelerometer bias uncertainty, m/s^2");
  }
};

class PointwiseLio final : public Odometry {
 public:
  /// Throws std::invalid_argument on a config it cannot work with.
  explicit PointwiseLio(const PointwiseLioConfig& config = {});

  std::string name() const override { return "pointwise"; }
  void initialize(const Pose3& T_map_base, Time t, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero()) override;
  void seed_map(const std::vector<Eigen::Vector3d>& points_map) override;
  void push_imu(const ImuSample& sample) override;
  OdometryFrame push_frame(const PointFrame& frame) override;
  bool initialized() const override { return initialized_; }
  const OdometryCounters& counters() const override { return counters_; }
  std::vector<Eigen::Vector3d> map_points() const override { return map_.points(); }

 private:
  static constexpr int kDim = 21;  // rotation, position, velocity, w, a, b_g, b_a
  using Cov = Eigen::Matrix<double, kDim, kDim>;
  using Vec = Eigen::Matrix<double, kDim, 1>;
  struct State {
    Time t = 0.0;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // R_map_imu
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  };
  /// A point that found a plane: where it is and when, and the plane.
  struct Match {
    Eigen::Vector3d p_imu;  // the point in the IMU frame at its own time
    double dt;              // its time after the group's
    double range;           // |p_L|, for the match_s rule
    Eigen::Vector3d normal;
    double offset;
  };

  void start(const State& s, const Cov& P);
  Cov initial_covariance() const;
  void propagate(Time t);
  void update_imu(const ImuReading& r);
  /// The iterated update of one point group (indices into `selected` points); returns the
  /// matched count and adds their |residual| to `abs_residual_sum`.
  int update_points(const FramePoints& pts, const std::vector<std::size_t>& group, double& abs_residual_sum);
  void commit(const State& s, const Cov& P);
  Pose3 imu_pose_at(std::size_t snapshot, Time t) const;
  std::optional<std::string> health_problem(int matched, double mean_residual) const;

  PointwiseLioConfig config_;
  Pose3 T_imu_lidar_, T_imu_base_;
  Eigen::Vector3d g_;
  ImuGate gate_;
  StaticInitializer initializer_;
  VoxelHashMap map_;
  OdometryCounters counters_;
  std::deque<ImuReading> imu_buffer_;

  bool initialized_ = false;
  bool imu_seen_ = false;  // the first reading after initialisation sets w and a outright
  State x_;
  Cov P_;
  State last_healthy_;
  std::vector<State> snapshots_;  // this frame's states after each update, time-ordered
  Eigen::Vector3d last_trim_center_ = Eigen::Vector3d::Constant(1e300);
  std::vector<Neighbor> neighbors_;
  std::vector<Match> matches_;
};

}  // namespace stepaside::lio
