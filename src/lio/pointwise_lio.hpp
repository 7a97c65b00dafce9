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
//          the clipping limit, and its state's variance is raised to at least the range squared
//          (the truth is beyond the limit by an unknown amount): LiDAR residuals carry that axis
//          until it reads again, instead of fighting a random walk held near the limit.
//   LiDAR  each point p_L at time t_j, placed with the pose at t_j, must lie on the plane fitted
//          to its 5 nearest map points: r = n . (R(t_j) (R_IL p_L + t_IL) + p(t_j)) + d = 0.
// Points are processed in groups of `group_duration` (Point-LIO groups equal time stamps; the
// MID360 stamps every point differently): one propagation and one iterated update per group,
// each point placed with the group's state carried to its own time at constant w and v. The
// update points (one per `scan_leaf_size` leaf) are chosen spread over the frame's time, so
// every millisecond of the frame has its LiDAR update (LeafSelector).
//
// The map is an iVox-like VoxelHashMap of downsampled deskewed points, trimmed to a radius
// around the robot. See lio/odometry.hpp for the interface and the input/health rules.

#include <Eigen/Core>
#include <deque>
#include <optional>
#include <vector>

#include "lio/frame_points.hpp"
#include "lio/imu_input.hpp"
#include "lio/lio_config.hpp"
#include "lio/odometry.hpp"
#include "lio/static_initializer.hpp"
#include "lio/voxel_downsample.hpp"
#include "lio/voxel_hash_map.hpp"

namespace stepaside::lio {

class PointwiseLio final : public Odometry {
 public:
  /// Throws std::invalid_argument on a config it cannot work with.
  explicit PointwiseLio(const LioConfig& config = {});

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
  /// Adds variance to the error-state component `index` so its standard deviation is at least `std`.
  void raise_variance(int index, double std);
  /// The iterated update of one point group (indices into `selected` points); returns the
  /// matched count and adds their |residual| to `abs_residual_sum`.
  int update_points(const FramePoints& pts, const std::vector<std::size_t>& group, double& abs_residual_sum);
  void commit(const State& s, const Cov& P);

  LioConfig config_;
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
  // Per-frame work buffers, kept so that a frame allocates nothing but its output.
  FramePoints pts_;
  LeafSelector selector_;
  std::vector<std::size_t> selected_, group_;
  std::vector<Eigen::Matrix3d> rotations_;
  std::vector<Neighbor> neighbors_;
  std::vector<Match> matches_;
};

}  // namespace stepaside::lio
