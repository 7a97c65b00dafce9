#pragma once
// The frame-based baseline the point-wise odometry improves on (the paper: "typical frame-based
// odometry that integrates the IMU as a control input across an entire scan period"): an
// error-state Kalman filter over (R, p, v, b_g, b_a) whose propagation integrates the IMU
// readings as inputs up to the scan end, then registers the whole downsampled scan at once
// (lio/scan_registration.hpp) against the voxel map as if every point had been measured at the
// scan end, and fuses the registered pose as one measurement. There is no per-point motion
// compensation and no saturation handling: a clipped reading is integrated as it reads. Same
// interface as PointwiseLio (lio/odometry.hpp).

#include <Eigen/Core>
#include <deque>
#include <vector>

#include "lio/frame_points.hpp"
#include "lio/imu_input.hpp"
#include "lio/lio_config.hpp"
#include "lio/odometry.hpp"
#include "lio/static_initializer.hpp"
#include "lio/voxel_hash_map.hpp"

namespace stepaside::lio {

class FrameLio final : public Odometry {
 public:
  /// Throws std::invalid_argument on a config it cannot work with.
  explicit FrameLio(const LioConfig& config = {});

  std::string name() const override { return "frame"; }
  void initialize(const Pose3& T_map_base, Time t, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero()) override;
  void seed_map(const std::vector<Eigen::Vector3d>& points_map) override { map_.insert(points_map); }
  void push_imu(const ImuSample& sample) override;
  OdometryFrame push_frame(const PointFrame& frame) override;
  bool initialized() const override { return initialized_; }
  const OdometryCounters& counters() const override { return counters_; }
  std::vector<Eigen::Vector3d> map_points() const override { return map_.points(); }

 private:
  static constexpr int kDim = 15;  // rotation, position, velocity, b_g, b_a
  using Cov = Eigen::Matrix<double, kDim, kDim>;
  struct State {
    Time t = 0.0;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // R_map_imu
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
    Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  };

  void start(const State& s);
  Cov initial_covariance() const;
  /// Integrates the last reading (held) from the state's time to t.
  void propagate(Time t);
  /// Fuses a registered IMU pose with covariance `C` (rotation: right perturbation; position).
  void update_pose(const Pose3& T_map_imu, const Eigen::Matrix<double, 6, 6>& C);

  LioConfig config_;
  Pose3 T_imu_lidar_, T_imu_base_;
  Eigen::Vector3d g_;
  ImuGate gate_;
  StaticInitializer initializer_;
  VoxelHashMap map_;
  OdometryCounters counters_;
  std::deque<ImuReading> imu_buffer_;
  bool initialized_ = false;
  bool have_reading_ = false;
  ImuReading reading_;  // the input held until the next sample
  State x_, last_healthy_;
  Cov P_;
  std::vector<StampedPose> trajectory_;  // this frame's propagated poses (base)
  FramePoints pts_;                     // this frame's usable points, kept to reuse its buffers
  Eigen::Vector3d last_trim_center_ = Eigen::Vector3d::Constant(1e300);
};

}  // namespace stepaside::lio
