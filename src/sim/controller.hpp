#pragma once
// The boundary between the simulated robot and whatever drives it. Each control period (one
// LiDAR frame) the controller gets the sensor data produced since its last call and returns the
// velocity command for the next period. The Pipeline implements this interface in the eval
// layer; the simulator only provides the simple controllers below.

#include <memory>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/imu_sample.hpp"
#include "core/point_frame.hpp"
#include "core/pose.hpp"
#include "core/task.hpp"
#include "sim/crowd.hpp"

namespace stepaside::sim {

/// What the simulator knows exactly. Controllers that stand for a perfect perception (and the
/// metrics) read it; a controller meant for a real robot must not.
struct GroundTruth {
  Time t = 0.0;
  Pose3 T_world_base;              ///< trunk pose, gait motion included
  Pose2 base;                      ///< planar pose of the base
  Command velocity;                ///< body-frame velocity of the planar base
  std::vector<PersonState> people;
};

struct SensorData {
  Time time = 0.0;                      ///< end of the control period
  std::vector<PointFrame> lidar_frames; ///< frames completed in this period (usually one)
  std::vector<ImuSample> imu;           ///< samples in this period, in time order
  std::vector<StampedPose> truth_poses; ///< true base pose at each IMU sample (for evaluation)
  GroundTruth truth;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  /// Called once per control period.
  virtual Command step(const SensorData& data) = 0;
};

/// Stands still whatever happens (the stationary robot people have to walk around).
class PassiveController final : public Controller {
 public:
  std::string name() const override { return "passive"; }
  Command step(const SensorData&) override { return {}; }
};

struct WaypointsConfig {
  double speed = 0.8;        ///< m/s along the path
  double tolerance = 0.2;    ///< m, a waypoint counts as reached
  double heading_gain = 1.5; ///< 1/s, yaw rate per radian of heading error
  double lookahead = 0.6;    ///< m, carrot distance along the path

  template <class V>
  void visit(V& v) {
    v("speed", speed, "walking speed along the path, m/s");
    v("tolerance", tolerance, "distance at which a waypoint counts as reached, m");
    v("heading_gain", heading_gain, "yaw rate per radian of heading error, 1/s");
    v("lookahead", lookahead, "carrot distance along the path, m");
  }
};

/// Walks a scripted path with the ground-truth pose, ignoring people (for recording perception
/// data sets and for the static trot scene): turns toward a carrot on the path and walks on.
class WaypointsController final : public Controller {
 public:
  WaypointsController(std::vector<Eigen::Vector2d> path, bool loop, const WaypointsConfig& config = {});
  std::string name() const override { return "waypoints"; }
  Command step(const SensorData& data) override;

 private:
  std::vector<Eigen::Vector2d> path_;
  bool loop_;
  WaypointsConfig config_;
  std::size_t next_ = 0;
};

}  // namespace stepaside::sim
