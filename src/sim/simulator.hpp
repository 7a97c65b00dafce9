#pragma once
// The fixed-step simulation loop. Time advances in physics steps (1 ms by default), counted as
// integers so that a run is deterministic for a seed, byte for byte. Within each step the base
// moves, the LiDAR emits the points of that millisecond from the sensor pose at each point's
// time, and the IMU samples when its period comes round; people move at the crowd step
// (10 ms) and are interpolated in between. Each control period is one LiDAR frame.

#include <memory>
#include <optional>
#include <vector>

#include "sim/controller.hpp"
#include "sim/crowd.hpp"
#include "sim/imu_model.hpp"
#include "sim/mid360.hpp"
#include "sim/quadruped.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace stepaside::sim {

struct SimOptions {
  /// false: the counterfactual run, the same scenario and seed with the robot removed
  /// (no base, no sensors; people do not see a robot).
  bool robot_present = true;
  /// false: skip LiDAR and IMU simulation (metrics-only runs are much faster).
  bool sensors = true;
};

/// A contact of the robot's footprint with a person or with the static world.
struct CollisionEvent {
  enum class Kind { kPerson, kStatic };
  Kind kind = Kind::kPerson;
  Time t = 0.0;                 ///< when the contact began
  std::int32_t person_id = 0;   ///< for kPerson
  Eigen::Vector2d where = Eigen::Vector2d::Zero();
};

class Simulator {
 public:
  explicit Simulator(const Scenario& scenario, const SimOptions& options = {});

  const Scenario& scenario() const { return scenario_; }
  const StaticWorld& world() const { return world_; }
  Time time() const;
  bool done() const { return step_ >= end_step_; }

  /// Holds `cmd` for one control period and returns what the sensors produced in it.
  const SensorData& advance(const Command& cmd);

  GroundTruth truth() const;
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  /// Smallest gap between the robot's footprint and a person's disc so far, m (+inf if none).
  double min_person_clearance() const { return min_clearance_; }
  /// Footprint-to-person gap now, per person in truth().people order (+inf if absent).
  std::vector<double> person_clearances() const;
  /// Gap between the robot's footprint and the map's walls now, m (+inf without a map or a
  /// robot; negative in contact).
  double static_clearance() const;

  /// T_base_lidar and T_base_imu, the extrinsics a controller needs.
  Pose3 T_base_lidar() const { return lidar_ ? lidar_->T_base_lidar() : Pose3(); }
  Pose3 T_base_imu() const { return imu_ ? imu_->T_base_imu() : Pose3(); }

 private:
  void physics_step(std::size_t substep_of_crowd);
  void crowd_step();
  void check_collisions();
  double footprint_clearance(const Pose2& base, const Eigen::Vector2d& p, double radius) const;
  double static_clearance(const Pose2& base) const;

  Scenario scenario_;
  SimOptions options_;
  StaticWorld world_;
  std::optional<QuadrupedBase> base_;
  std::optional<Mid360> lidar_;
  std::optional<ImuModel> imu_;
  Crowd crowd_;

  std::int64_t step_ = 0, end_step_ = 0;
  int steps_per_crowd_ = 10;
  std::int64_t imu_every_ = 5;      ///< physics steps per IMU sample
  std::int64_t frame_steps_ = 100;  ///< physics steps per LiDAR frame

  std::vector<PersonBody> bodies_t0_, bodies_t1_;  ///< people at the ends of the crowd step
  std::vector<PersonBody> step_t0_, step_t1_;      ///< interpolated to the physics step ends
  PointFrame frame_;
  SensorData out_;

  std::vector<CollisionEvent> collisions_;
  std::vector<bool> in_contact_;
  bool static_contact_ = false;
  double min_clearance_;
};

}  // namespace stepaside::sim
