#pragma once
// `stepaside sim --dds`: the simulator as a robot on ROS 2 topics. Each control period it
// publishes its LiDAR frames (PointCloud2 with per-point time and labels, or Livox CustomMsg),
// its IMU samples and, optionally, its true base odometry, and drives the robot with the latest
// /cmd_vel it received, so `stepaside node` (or any ROS 2 controller) closes the loop as a
// second process, exactly as on a robot.
//
// Pacing: real time (scaled by `rate`) by default; `lockstep` instead waits, after publishing
// a period, for a command received since (at most `command_timeout` of wall time), which makes
// the run independent of the machine's load. A command older than `command_timeout` is dropped
// (zero velocity), as twist_mux and the Unitree drivers do.

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace stepaside::ros2 {

struct DdsSimConfig {
  int domain_id = -1;  ///< -1: ROS_DOMAIN_ID
  std::string lidar_topic = "/livox/lidar";
  std::string lidar_format = "pointcloud2";  ///< or livox_custom
  std::string imu_topic = "/livox/imu";
  std::string cmd_vel_topic = "/cmd_vel";
  std::string odometry_topic = "/ground_truth/odom";
  bool publish_odometry = false;  ///< true base pose and body velocity each period
  std::string goal_topic = "/goal_pose";
  bool publish_goal = true;       ///< the scenario's goal task, once a second (as if sent from RViz)
  std::string lidar_frame = "livox_frame", imu_frame = "livox_imu", map_frame = "map", base_frame = "base_link";
  bool lockstep = false;
  double rate = 1.0;              ///< real-time factor when not in lockstep
  double command_timeout = 0.5;   ///< s of wall time
  double start_timeout = 10.0;    ///< s of wall time to wait for the first /cmd_vel before the clock starts
  bool stop_at_goal = false;      ///< end the run once the robot is within goal_tolerance of its goal
  double goal_tolerance = 0.25;   ///< m

  template <class V>
  void visit(V& v) {
    v("domain_id", domain_id, "DDS domain; -1 takes ROS_DOMAIN_ID (0 when unset)");
    v("lidar_topic", lidar_topic, "LiDAR output topic");
    v("lidar_format", lidar_format, "pointcloud2 or livox_custom");
    v("imu_topic", imu_topic, "sensor_msgs/Imu output topic (acceleration unit: the scenario's imu.accel_in_g)");
    v("cmd_vel_topic", cmd_vel_topic, "geometry_msgs/Twist input");
    v("odometry_topic", odometry_topic, "nav_msgs/Odometry of the true base (with publish_odometry)");
    v("publish_odometry", publish_odometry, "publish the true base odometry each period");
    v("goal_topic", goal_topic, "geometry_msgs/PoseStamped goal output");
    v("publish_goal", publish_goal, "publish the scenario's goal once a second");
    v("lidar_frame", lidar_frame, "frame_id of the LiDAR messages");
    v("imu_frame", imu_frame, "frame_id of the IMU messages");
    v("map_frame", map_frame, "frame of the odometry and the goal");
    v("base_frame", base_frame, "child_frame_id of the odometry");
    v("lockstep", lockstep, "wait for a command after each period instead of running in real time");
    v("rate", rate, "real-time factor when not in lockstep");
    v("command_timeout", command_timeout, "a command older than this (wall time) is dropped, s");
    v("start_timeout", start_timeout, "wall time to wait for the first command before starting anyway, s");
    v("stop_at_goal", stop_at_goal, "end the run when the robot reaches its goal");
    v("goal_tolerance", goal_tolerance, "distance to the goal that counts as reached, m");
  }
};

/// Runs the scenario over DDS and writes `out_dir/summary.json` (scenario, seed, collisions with
/// time and place, minimum clearance to a person, goal reached and when, commands received);
/// returns that summary. `on_period`, when given, sees the simulator after every period (the
/// CLI builds the report and run.mcap from it, as for an in-process run).
using PeriodHook = std::function<void(const sim::Simulator&, const sim::SensorData&)>;
nlohmann::json run_dds_sim(const sim::Scenario& scenario, const DdsSimConfig& config,
                           const std::filesystem::path& out_dir, const PeriodHook& on_period = {});

}  // namespace stepaside::ros2
