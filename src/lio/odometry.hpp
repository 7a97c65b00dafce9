#pragma once
// The LiDAR-inertial odometry as the pipeline drives it: IMU samples and LiDAR frames in, in
// arrival order, and per frame the pose, the high-rate trajectory and the frame's points placed
// in the map. Two implementations share it: `PointwiseLio` (Point-LIO style: the IMU is a
// measurement of the state and every point group updates the filter at its own time) and
// `FrameLio` (the frame-based baseline: the IMU is an input integrated to the scan end, the whole
// scan is registered at once, no per-point motion compensation). `make_odometry` picks one by
// config, so the perception pipeline can switch between them.
//
// Usage:
//   auto odom = lio::make_odometry(config);
//   odom->initialize(T_map_base, t0);          // or let a static period initialise it
//   for each sensor period:
//     for (const ImuSample& s : imu) odom->push_imu(s);     // first the IMU up to the frame end,
//     lio::OdometryFrame f = odom->push_frame(frame);       // then the frame
//     perception::PosedCloud cloud{f.points, f.origins};    // ready for the TSDF
//
// Bad input never throws and never yields a NaN pose: non-finite samples and points, time going
// backwards and IMU gaps are dropped or bridged and counted in `OdometryCounters`; a diverged
// filter is reported in `OdometryFrame::health` and re-initialised at its last healthy pose.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/imu_sample.hpp"
#include "core/point_frame.hpp"
#include "core/pose.hpp"

namespace stepaside::lio {

enum class OdometryHealth {
  kInitializing,  ///< waiting for a static period (or `initialize`); no pose yet
  kTracking,      ///< normal operation
  kDiverged,      ///< this frame failed a health check; the filter was re-initialised
};

const char* to_string(OdometryHealth h);

/// Everything the odometry dropped, bridged or repaired since construction (cumulative).
struct OdometryCounters {
  std::uint64_t imu_nonfinite = 0;      ///< IMU samples with NaN/inf, dropped
  std::uint64_t imu_out_of_order = 0;   ///< IMU samples not newer than the previous one (or than the filter), dropped
  std::uint64_t imu_gaps = 0;           ///< gaps between IMU samples longer than `max_imu_gap`, bridged by the model
  std::uint64_t imu_saturated_axes = 0; ///< IMU axis readings at or near the range, left out of the update
  std::uint64_t points_nonfinite = 0;   ///< LiDAR points with NaN/inf coordinates or time, dropped
  std::uint64_t points_blind = 0;       ///< LiDAR points inside the blind range, dropped
  std::uint64_t points_late = 0;        ///< LiDAR points older than the filter's time (time going backwards), dropped
  std::uint64_t frames_before_init = 0; ///< frames received before initialisation
  std::uint64_t rejected_updates = 0;   ///< filter updates that produced a non-finite state, undone
  std::uint64_t divergences = 0;        ///< health-check failures, each followed by a re-initialisation
};

/// The result of one LiDAR frame.
struct OdometryFrame {
  OdometryHealth health = OdometryHealth::kInitializing;
  std::string health_message;  ///< why the frame is not kTracking (empty when it is)

  Time stamp = 0.0;     ///< time the pose refers to: the last point of the frame
  Pose3 T_map_base;     ///< base pose at `stamp`
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    ///< of the IMU, map frame, m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< IMU frame, rad/s, bias-free
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   ///< rad/s
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  ///< m/s^2
  /// Covariance of the pose error: rotation (rad, IMU body frame, right perturbation) then
  /// position (m, map frame) of the IMU.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Identity();

  /// The high-rate odometry: T_map_base at every filter update of the frame (each point group
  /// and each IMU sample for PointwiseLio, each IMU sample for FrameLio), time-ordered.
  std::vector<StampedPose> trajectory;

  /// The frame's points in the map frame, deskewed with the pose at each point's own time, and
  /// the LiDAR origin at that time (map frame): perception::PosedCloud{points, origins}.
  /// Same order as the input frame's points, minus the dropped ones; `source_index[i]` is the
  /// input index of points[i] and `labels[i]` its label.
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> origins;
  std::vector<std::uint32_t> source_index;
  std::vector<std::int32_t> labels;

  int matched_points = 0;             ///< point-to-plane correspondences used this frame
  double mean_abs_residual_m = 0.0;   ///< their mean |point-to-plane distance| before the update
  OdometryCounters counters;          ///< cumulative, as of the end of this frame
};

class Odometry {
 public:
  virtual ~Odometry() = default;
  virtual std::string name() const = 0;

  /// Starts the filter at a known base pose (and velocity, map frame) at time t, without a
  /// static period; IMU samples before t are discarded.
  virtual void initialize(const Pose3& T_map_base, Time t, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero()) = 0;
  /// Adds known map points (map frame, m) before or during operation: a prior map.
  virtual void seed_map(const std::vector<Eigen::Vector3d>& points_map) = 0;

  /// An IMU sample in the IMU frame. Push the samples up to a frame's end before the frame.
  virtual void push_imu(const ImuSample& sample) = 0;
  /// A LiDAR frame (points in the LiDAR frame, per-point dt).
  virtual OdometryFrame push_frame(const PointFrame& frame) = 0;

  virtual bool initialized() const = 0;
  virtual const OdometryCounters& counters() const = 0;
  /// The map points (map frame), for drawing and tests.
  virtual std::vector<Eigen::Vector3d> map_points() const = 0;
};

}  // namespace stepaside::lio
