#pragma once
// Conversions between the C types idlc generates from idl/ros2_types.idl and stepaside's own
// types. Incoming messages are checked: non-finite values, impossible layouts and lying sizes are
// rejected (nullopt, or FormatError for a cloud whose layout lies) or, per point, dropped and
// counted, never trusted. Stamps stay absolute (ROS time, s); the node moves them to its epoch.
//
// Outgoing messages borrow the strings and buffers of their sources (dds_write only reads
// them), so a source must outlive the write; the *Out structs own what the C struct points to.

#include <optional>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/imu_sample.hpp"
#include "core/point_frame.hpp"
#include "core/pose.hpp"
#include "formats/ros2_msgs.hpp"
#include "pipeline/pipeline.hpp"
#include "ros2_types.h"

namespace stepaside::ros2 {

// ---- in -------------------------------------------------------------------------------------

/// Copy of a DDS PointCloud2 into the formats type (which formats::ros2::from_point_cloud2 reads).
/// Throws FormatError for a null field name.
formats::ros2::PointCloud2 from_dds(const sensor_msgs_msg_dds__PointCloud2_& m);

/// An IMU sample with the accelerometer multiplied by `accel_scale` (9.80665 for the Livox
/// driver, whose linear_acceleration is in g); nullopt for a non-finite reading or stamp.
std::optional<ImuSample> imu_from_dds(const sensor_msgs_msg_dds__Imu_& m, double accel_scale);

/// External odometry: pose in the message's frame (taken as the map frame), velocity from the
/// twist (in child_frame_id, the base: vx, vy, wz). nullopt for non-finite values or a zero quaternion.
std::optional<pipeline::OdometrySample> odometry_from_dds(const nav_msgs_msg_dds__Odometry_& m);

/// A goal as RViz and Foxglove send it (its frame must be the map frame: checked by the caller).
std::optional<Pose2> goal_from_dds(const geometry_msgs_msg_dds__PoseStamped_& m);

/// vx = linear.x, vy = linear.y, wz = angular.z; nullopt when one is not finite.
std::optional<Command> command_from_dds(const geometry_msgs_msg_dds__Twist_& m);

/// Header stamp in s.
inline double stamp_seconds(const builtin_interfaces_msg_dds__Time_& t) { return t.sec + 1e-9 * t.nanosec; }

// ---- out ------------------------------------------------------------------------------------

/// Stamp of absolute time t (s); t must be finite and >= 0.
builtin_interfaces_msg_dds__Time_ to_dds_time(double t);

geometry_msgs_msg_dds__Twist_ to_dds(const Command& c);

/// A PointCloud2 to publish: `cloud` owns the bytes, `message` points into it.
struct PointCloud2Out {
  formats::ros2::PointCloud2 cloud;
  std::vector<sensor_msgs_msg_dds__PointField_> fields;
  sensor_msgs_msg_dds__PointCloud2_ message{};
};
/// The frame in the Livox driver's PointCloud2 layout plus our label (docs/mcap.md).
void to_dds(const PointFrame& frame, const std::string& frame_id, PointCloud2Out& out);

/// A Livox CustomMsg to publish (timebase = the frame stamp in ns, offset_time per point).
struct CustomMsgOut {
  std::string frame_id;
  std::vector<livox_ros_driver2_msg_dds__CustomPoint_> points;
  livox_ros_driver2_msg_dds__CustomMsg_ message{};
};
void to_dds(const PointFrame& frame, const std::string& frame_id, CustomMsgOut& out);

/// An Imu message (no orientation: orientation_covariance[0] = -1, REP-145); acceleration
/// divided by `accel_scale` (9.80665 to publish in g as the Livox driver does).
sensor_msgs_msg_dds__Imu_ to_dds(const ImuSample& s, double t_abs, const char* frame_id, double accel_scale);

/// nav_msgs/Odometry of the base in `frame_id`, twist in `child_frame_id`.
nav_msgs_msg_dds__Odometry_ to_dds_odometry(const Pose3& T_frame_base, const Command& velocity, double t_abs,
                                            const char* frame_id, const char* child_frame_id);

geometry_msgs_msg_dds__PoseStamped_ to_dds_pose(const Pose3& pose, double t_abs, const char* frame_id);

/// The tracks and their predictions as visualization_msgs/MarkerArray: a DELETEALL first
/// (so vanished tracks disappear), then per track a cylinder (ns "tracks", id = track id), a
/// velocity arrow (ns "velocity") and the predicted path as a LINE_STRIP (ns "prediction");
/// tracks in conflict are red, others green.
struct MarkerArrayOut {
  std::string frame_id;
  std::vector<std::vector<geometry_msgs_msg_dds__Point_>> points;
  std::vector<visualization_msgs_msg_dds__Marker_> markers;
  visualization_msgs_msg_dds__MarkerArray_ message{};
};
void to_dds(const std::vector<pipeline::TrackDiagnostics>& tracks, double t_abs, const std::string& frame_id,
            MarkerArrayOut& out);

}  // namespace stepaside::ros2
