#pragma once
// `perception: full`: the paper's chain on the robot's own LiDAR and IMU (Fig. 2-3). IMU
// samples and LiDAR frames go, in time order, into the LiDAR-inertial odometry
// (lio::make_odometry(config.lio)); each frame it returns, deskewed into the map frame, goes
// through perception::PerceptionStep (TSDF, free-space test, clusters, tracks with equation 4).
// Out come the odometry's high-rate trajectory, the base's body-frame velocity, every confirmed
// track seen in the frame as a person observation, and the frame's static points.
//
// Front ends deliver in arrival order, so a frame can arrive before the IMU samples that cover
// it. The odometry wants the IMU up to a frame's last point first: a frame waits until the IMU
// has reached its end, or until a newer frame arrives (the IMU fell silent; the odometry
// bridges the gap and the Pipeline's watchdog stops the robot on the stale IMU anyway).
//
// Until the odometry has a pose (a static period, or set_initial_pose), and after a frame that
// failed its health checks, stop_reason() says why and the robot stands (and then, while the
// free-space test learns what is free, for the Pipeline's perception_warm_up).

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "lio/odometry.hpp"
#include "perception/perception_step.hpp"
#include "pipeline/perception_front_end.hpp"
#include "pipeline/pipeline_config.hpp"

namespace stepaside::pipeline {

class FullPerception final : public PerceptionFrontEnd {
 public:
  /// What the front end refused or could not use, cumulative (the odometry's own counts are in
  /// odometry_counters()).
  struct Counters {
    std::uint64_t imu_rejected = 0;        ///< non-finite, or not newer than the previous sample
    std::uint64_t frames_rejected = 0;     ///< non-finite stamp, or older than the previous frame
    std::uint64_t frames_initializing = 0; ///< frames before the odometry had a pose
    std::uint64_t frames_diverged = 0;     ///< frames that failed the odometry's health checks
    std::uint64_t frames_not_perceived = 0;  ///< tracked frames PerceptionStep rejected
    std::uint64_t initial_pose_rejected = 0; ///< set_initial_pose with a non-finite pose or time
  };

  /// Uses config.lio, config.detector, config.tracking and the costmap's obstacle height band.
  /// `reach`: static points farther than this from the LiDAR are not kept, m. Throws
  /// std::invalid_argument for an unusable odometry or perception config.
  FullPerception(const PipelineConfig& config, double reach);

  std::vector<std::string> needed_streams() const override { return {"imu", "lidar"}; }

  bool push_imu(const ImuSample& sample) override;
  bool push_points(const PointFrame& frame) override;
  bool push_odometry(const OdometrySample&) override { return false; }
  bool push_people(Time, std::span<const ObservedPerson>) override { return false; }
  /// Starts the odometry at this pose instead of waiting for a static period.
  void set_initial_pose(const Pose3& T_map_base, Time t) override;
  void update(Time t) override;

  const std::deque<StampedPose>& trajectory() const override { return trajectory_; }
  Command velocity() const override { return velocity_; }
  std::vector<PersonObservation> take_people() override;
  const std::vector<Eigen::Vector3d>& static_points() const override { return static_points_; }
  /// The points the free-space test marked dynamic.
  const std::vector<Eigen::Vector3d>& dynamic_points() const override { return dynamic_points_; }
  std::string stop_reason() const override { return stop_reason_; }
  double odometry_ms() const override { return odometry_ms_; }
  double perception_ms() const override { return perception_ms_; }

  const Counters& counters() const { return counters_; }
  const lio::OdometryCounters& odometry_counters() const { return odometry_->counters(); }
  /// counters() and odometry_counters(), the latter's names prefixed "odometry.".
  std::vector<std::pair<std::string, std::uint64_t>> input_counts() const override;
  /// The perception state (TSDF, tracker), for diagnostics and tests.
  const perception::PerceptionStep& perception() const { return step_; }

 private:
  void process_frame(const PointFrame& frame, Time frame_end);
  void take_odometry(const lio::OdometryFrame& frame);
  void perceive(const PointFrame& frame, const lio::OdometryFrame& odometry);

  std::unique_ptr<lio::Odometry> odometry_;
  perception::PerceptionStep step_;
  Pose3 T_base_imu_;
  double reach_, min_height_, max_height_;

  std::deque<ImuSample> imu_;      ///< received, not yet given to the odometry
  std::deque<PointFrame> frames_;  ///< received, waiting for the IMU to cover them
  Time newest_imu_ = -1e300, newest_frame_ = -1e300;

  std::deque<StampedPose> trajectory_;
  Command velocity_;
  std::vector<PersonObservation> people_;
  std::vector<Eigen::Vector3d> static_points_, dynamic_points_;
  std::string stop_reason_ = "odometry initialising: no LiDAR frame yet";
  double odometry_ms_ = 0.0, perception_ms_ = 0.0;
  Counters counters_;
};

}  // namespace stepaside::pipeline
