#pragma once
// Everything `stepaside node --config robot.yaml` reads (config/robot.yaml is a sample): which
// topics carry what (remappable: every name is a field), their QoS, the frames, the control rate
// and the Pipeline's own settings. Topic names are absolute ROS names; on the wire they become
// "rt/<name>" (ros2/dds.hpp).

#include <string>
#include <vector>

#include "pipeline/pipeline_config.hpp"

namespace stepaside::ros2 {

struct Ros2NodeConfig {
  int domain_id = -1;  ///< -1: ROS_DOMAIN_ID (default 0)

  // Inputs.
  std::string lidar_topic = "/livox/lidar";
  std::string lidar_format = "pointcloud2";  ///< or "livox_custom" (livox_ros_driver2/CustomMsg)
  std::string lidar_qos = "sensor_data";
  std::string imu_topic = "/livox/imu";
  std::string imu_qos = "sensor_data";
  /// History depth of the IMU reader (its QoS profile's reliability, this depth): 2 s at the
  /// MID360's 200 Hz. sensor_data's depth of 5 keeps only the newest 5 samples of a burst,
  /// and the IMU comes in bursts: a simulator publishes a control period's samples at once, a
  /// driver or network may batch, and a busy node takes late. The point-wise odometry needs
  /// every sample.
  int imu_queue_depth = 400;
  bool imu_accel_in_g = true;  ///< the Livox driver publishes linear_acceleration in g
  std::string odometry_topic;  ///< empty: no external odometry (then perception must not need it)
  std::string odometry_qos = "sensor_data";
  std::string goal_topic = "/goal_pose";
  std::string goal_qos = "default";

  // Outputs.
  std::string cmd_vel_topic = "/cmd_vel";
  std::string odometry_out_topic = "/stepaside/odom";
  std::string markers_topic = "/stepaside/tracks";
  std::string avoidance_point_topic = "/stepaside/avoidance_point";
  std::string state_topic = "/stepaside/state";

  std::string map_frame = "map";
  std::string base_frame = "base_link";
  double control_rate = 10.0;  ///< Hz
  /// "sensor": the node's clock is the newest sensor stamp, and a cycle runs each time it has
  /// advanced by a control period (right for a robot, a simulator or a bag: no clock
  /// synchronisation needed). Staleness is then judged on stamps, one stream against the
  /// newest data of the others (the Pipeline's sensor_timeout), so a stream that is slow but
  /// steady, such as a simulator in lockstep on a loaded machine, is not stale; a clock that
  /// stops because nothing arrives any more is caught by sensor_silence_timeout. "system": the
  /// wall clock, cycles at control_rate of it (the sensors are stamped by a synchronised clock).
  std::string clock = "sensor";
  /// Sensor clock: a due cycle waits until every stream the Pipeline needs (the LiDAR and the
  /// IMU or odometry) covers its period to within half of it, a LiDAR frame up to its last
  /// point, for at most this much sensor time; then it runs with what there is, and the
  /// Pipeline judges a stream that stays behind stale. The streams come on separate topics in
  /// no set order. Run on the newest stamp alone, the first cycle sometimes took the first
  /// LiDAR frame before its period's IMU and started the odometry without them, and the run
  /// took another course: in the DDS closed loop beside another test, 2 of 20 runs started so
  /// and 1 of 20 ran differently (once the robot touched the corridor's wall); with the wait,
  /// all 20 ran the same. Later cycles wait likewise for a frame that comes after its period's
  /// IMU. 0: no wait. In lockstep no sensor time passes while the node waits, so the wait ends
  /// when the data arrive.
  double sync_timeout = 0.1;  ///< s
  /// Wall-clock watchdog, s: when no sensor message at all has arrived for this long, the node
  /// publishes a zero twist every control period and says which streams fell silent (a dead
  /// driver or cable freezes the sensor clock, so stamps alone would never call it stale).
  double sensor_silence_timeout = 0.5;
  std::string map;            ///< map_server YAML of the known map (relative to the config file); empty: none
  std::vector<double> goal;   ///< [x, y, yaw] in map_frame to go to at start; empty: wait for goal_topic
  std::vector<double> initial_pose;  ///< [x, y, z, yaw] of the base in map_frame at the first LiDAR frame; empty: none (ros2/initial_pose.hpp)

  pipeline::PipelineConfig pipeline;

  template <class V>
  void visit(V& v) {
    v("domain_id", domain_id, "DDS domain; -1 takes ROS_DOMAIN_ID (0 when unset)");
    v("lidar_topic", lidar_topic, "LiDAR input topic");
    v("lidar_format", lidar_format,
      "pointcloud2 (sensor_msgs/PointCloud2 with a per-point time field) or livox_custom (livox_ros_driver2/CustomMsg)");
    v("lidar_qos", lidar_qos, "sensor_data (best effort, matches any publisher) or default (reliable)");
    v("imu_topic", imu_topic, "sensor_msgs/Imu input topic");
    v("imu_qos", imu_qos, "sensor_data or default");
    v("imu_queue_depth", imu_queue_depth, "IMU samples the reader keeps until the node takes them (overrides the profile's depth)");
    v("imu_accel_in_g", imu_accel_in_g, "linear_acceleration is in g (the Livox driver's unit) and is scaled by 9.80665");
    v("odometry_topic", odometry_topic, "nav_msgs/Odometry of the base in map_frame (external odometry); empty: none");
    v("odometry_qos", odometry_qos, "sensor_data or default");
    v("goal_topic", goal_topic, "geometry_msgs/PoseStamped goals in map_frame (RViz, Foxglove)");
    v("goal_qos", goal_qos, "sensor_data or default");
    v("cmd_vel_topic", cmd_vel_topic, "geometry_msgs/Twist output (reliable)");
    v("odometry_out_topic", odometry_out_topic, "nav_msgs/Odometry: the pose the pipeline used and the command");
    v("markers_topic", markers_topic, "visualization_msgs/MarkerArray: tracks, velocities, predicted paths");
    v("avoidance_point_topic", avoidance_point_topic, "geometry_msgs/PoseStamped: the avoidance point x* (eq. 8)");
    v("state_topic", state_topic, "std_msgs/String: the behaviour state and, when stopped, why");
    v("map_frame", map_frame, "frame of poses, goals and markers");
    v("base_frame", base_frame, "the robot's body frame (child_frame_id of the odometry)");
    v("control_rate", control_rate, "Pipeline cycles and cmd_vel messages per second, Hz");
    v("clock", clock, "sensor (the newest sensor stamp; cycles when it has advanced a period) or system (wall clock)");
    v("sync_timeout", sync_timeout,
      "sensor clock: sensor time a due cycle waits for every needed stream to cover its period, s (0: no wait)");
    v("sensor_silence_timeout", sensor_silence_timeout,
      "wall time without any sensor message after which the robot stops (zero twist), s");
    v("map", map, "map_server YAML of the known map, relative to this file; empty: open floor");
    v("goal", goal, "[x, y, yaw] in map_frame to go to at start; empty: wait for a goal message");
    v("initial_pose", initial_pose,
      "[x, y, z, yaw] of the base in map_frame when the first LiDAR frame arrives (full perception's odometry "
      "starts there); empty: the odometry initialises itself from a static period, its map frame where the robot stands");
    v("pipeline", pipeline, "the Pipeline (stepaside defaults lists every field)");
  }
};

/// Throws std::invalid_argument naming the field for a value the node cannot work with.
void validate(const Ros2NodeConfig& config);

}  // namespace stepaside::ros2
