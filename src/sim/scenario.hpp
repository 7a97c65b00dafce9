#pragma once
// A scenario: the world, the robot and its task, the sensors, the people, the duration and the
// seed. The YAML schema is written down once, in docs/scenarios.md.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "core/pose.hpp"
#include "core/task.hpp"
#include "sim/controller.hpp"
#include "sim/crowd.hpp"
#include "sim/imu_model.hpp"
#include "sim/mid360.hpp"
#include "sim/quadruped.hpp"
#include "sim/world.hpp"

namespace stepaside::sim {

struct WorldSpec {
  std::filesystem::path map_file;  ///< empty: no map (an open floor)
  OccupancyGrid map;
  double wall_height = 2.0;        ///< m, occupied map cells are extruded to this height
  double ceiling_height = 0.0;     ///< m, a ceiling plane (indoors); 0: open sky
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
};

struct RobotSpec {
  Pose2 start;
  Task task;                              ///< stay at `start` unless a goal is given
  std::vector<Eigen::Vector2d> path;      ///< waypoints for the `waypoints` controller
  bool loop_path = false;                 ///< `waypoints` repeats the path until the end
  Eigen::Vector2d footprint = {0.65, 0.30};  ///< trunk length and width, m (Go1)
  BaseLimits limits;
  GaitConfig gait;
};

/// Step sizes of the fixed-step loop.
struct SimSettings {
  double physics_step = 0.001;  ///< s, base dynamics and LiDAR emission
  double crowd_step = 0.01;     ///< s, people (must be a multiple of physics_step)

  template <class V>
  void visit(V& v) {
    v("physics_step", physics_step, "base dynamics and LiDAR emission step, s");
    v("crowd_step", crowd_step, "people update step, s (a multiple of physics_step)");
  }
};

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;  ///< where it was loaded from
  double duration = 30.0;      ///< s
  std::uint64_t seed = 1;
  std::string controller = "passive";  ///< used when the command line names none
  WorldSpec world;
  RobotSpec robot;
  Mid360Config lidar;
  ImuConfig imu;
  std::vector<HumanSpec> humans;
  SocialForceConfig social_force;
  WaypointsConfig waypoints;  ///< settings of the `waypoints` controller
  SimSettings sim;
};

/// Loads and validates a scenario file. Every problem (unknown key, wrong type, NaN, missing
/// map or replay file, inconsistent values) throws formats::FormatError naming the file, the
/// line and the key.
Scenario load_scenario(const std::filesystem::path& path);
/// The same from text, as if it were the file `as_file` (for relative paths and messages).
Scenario parse_scenario(const std::string& text, const std::filesystem::path& as_file);

/// Every tunable section of a scenario with its defaults and documentation, as YAML
/// (`stepaside defaults` prints it; docs/scenarios.md quotes it).
std::string scenario_defaults_yaml();

}  // namespace stepaside::sim
