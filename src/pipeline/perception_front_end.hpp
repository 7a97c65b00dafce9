#pragma once
// Where the Pipeline's picture of the world comes from: the robot's pose, the people, and the
// static obstacles the known map does not have. `PipelineConfig::perception` picks one:
//
//   truth  TruthPerception: the front end's ground truth (external odometry and people), the
//          LiDAR frame's own labels for the static points. Separates planning from perception.
//   full   LiDAR and IMU only: the paper's chain (LIO -> TSDF -> free-space test -> tracks).
//
// The Pipeline forwards every push_* call, calls update(t) once per cycle, then reads the
// accessors. A front end never sees the planning side.

#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/command.hpp"
#include "core/imu_sample.hpp"
#include "core/point_frame.hpp"
#include "core/pose.hpp"
#include "prediction/predictor.hpp"

namespace stepaside::pipeline {

struct PipelineConfig;

/// A person as a perfect perception (or an external tracker) reports them.
struct ObservedPerson {
  prediction::TrackId id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< map frame, m
};

/// External odometry: the base pose in the map frame and its body-frame velocity.
struct OdometrySample {
  Time t = 0.0;
  Pose3 T_map_base;
  Command velocity;
};

/// One observation of a person, stamped.
struct PersonObservation {
  Time t = 0.0;
  ObservedPerson person;
};

class PerceptionFrontEnd {
 public:
  virtual ~PerceptionFrontEnd() = default;

  /// The sensor streams this front end depends on; the Pipeline stops the robot when one of
  /// them falls silent (SensorWatchdog). Names: "imu", "lidar", "odometry", "people".
  virtual std::vector<std::string> needed_streams() const = 0;

  /// Each returns whether the data was usable (finite, in time order): only usable data keeps
  /// its stream fresh for the watchdog.
  virtual bool push_imu(const ImuSample& sample) = 0;
  virtual bool push_points(const PointFrame& frame) = 0;
  virtual bool push_odometry(const OdometrySample& odometry) = 0;
  virtual bool push_people(Time t, std::span<const ObservedPerson> people) = 0;

  /// The robot's pose in the known map's frame at time t, as its localisation or the operator
  /// gives it: a front end that estimates the pose starts from it. Others ignore it.
  virtual void set_initial_pose(const Pose3& /*T_map_base*/, Time /*t*/) {}

  /// Processes everything pushed since the last call; afterwards the accessors describe the
  /// world as of the newest data at or before t.
  virtual void update(Time t) = 0;

  /// Base poses in the map frame over about the last second, time-ordered; empty: no pose yet.
  virtual const std::deque<StampedPose>& trajectory() const = 0;
  /// The base's body-frame velocity at the newest pose.
  virtual Command velocity() const = 0;
  /// The people observed since the previous call, time-ordered (each call hands them over once).
  virtual std::vector<PersonObservation> take_people() = 0;
  /// Static obstacle points (map frame, m) of the newest LiDAR frame within `reach` of the robot.
  virtual const std::vector<Eigen::Vector3d>& static_points() const = 0;
  /// The newest LiDAR frame's points that this front end takes for moving things (map frame,
  /// m; within `reach`, at any height): what the report colours dynamic.
  virtual const std::vector<Eigen::Vector3d>& dynamic_points() const = 0;
  /// Non-empty when the estimate cannot be trusted (e.g. the odometry diverged): the robot stops.
  virtual std::string stop_reason() const = 0;

  /// Wall-clock ms the last update spent on odometry and on perception.
  virtual double odometry_ms() const = 0;
  virtual double perception_ms() const = 0;

  /// What the front end has refused or could not use so far, each reason with its cumulative
  /// count (a run's summary lists them, so that no input is lost unnoticed). The push_*
  /// functions' return values say the same per call; a front end that counts nothing beyond
  /// them returns none.
  virtual std::vector<std::pair<std::string, std::uint64_t>> input_counts() const { return {}; }
};

/// The names `config.perception` may take: truth, full.
std::vector<std::string> perception_names();

/// The front end `config.perception` names; throws std::invalid_argument for an unknown one.
std::unique_ptr<PerceptionFrontEnd> make_perception_front_end(const PipelineConfig& config);

}  // namespace stepaside::pipeline
