#pragma once
// `perception: truth`: the robot pose and the people come from the front end (the simulator's
// ground truth, or a robot's own odometry and an external tracker); the static obstacles are the
// newest LiDAR frame's points labelled static, each placed with the base pose at its own time.

#include <optional>

#include "pipeline/perception_front_end.hpp"
#include "lio/extrinsics.hpp"

namespace stepaside::pipeline {

class TruthPerception final : public PerceptionFrontEnd {
 public:
  /// `reach`: static points farther than this from the LiDAR are not kept, m.
  TruthPerception(const lio::ExtrinsicsConfig& extrinsics, double reach);

  std::vector<std::string> needed_streams() const override { return {"odometry", "lidar"}; }

  bool push_imu(const ImuSample&) override { return false; }
  bool push_points(const PointFrame& frame) override;
  bool push_odometry(const OdometrySample& odometry) override;
  bool push_people(Time t, std::span<const ObservedPerson> people) override;
  void update(Time t) override;

  const std::deque<StampedPose>& trajectory() const override { return trajectory_; }
  Command velocity() const override { return velocity_; }
  std::vector<PersonObservation> take_people() override;
  const std::vector<Eigen::Vector3d>& static_points() const override { return static_points_; }
  /// The points the simulator labelled as a person's.
  const std::vector<Eigen::Vector3d>& dynamic_points() const override { return dynamic_points_; }
  std::string stop_reason() const override { return {}; }
  double odometry_ms() const override { return 0.0; }
  double perception_ms() const override { return perception_ms_; }

 private:
  Pose3 T_base_lidar_;
  double reach_;
  std::deque<StampedPose> trajectory_;
  Command velocity_;
  std::optional<PointFrame> pending_frame_;
  std::vector<Eigen::Vector3d> static_points_, dynamic_points_;
  std::vector<PersonObservation> people_;
  double perception_ms_ = 0.0;
};

}  // namespace stepaside::pipeline
