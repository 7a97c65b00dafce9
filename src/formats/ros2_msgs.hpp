#pragma once
// The ROS 2 messages stepaside logs and reads, with their CDR (XCDR1, little-endian)
// serialisation: field order is wire order (ros2/common_interfaces, Humble..Rolling; see
// docs/mcap.md). `encode` returns the bytes with the encapsulation header, ready for an MCAP
// `cdr` message or a DDS sample; the `decode_*` functions are bounds-checked and throw
// FormatError on truncated buffers, absurd lengths or malformed strings.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace stepaside::formats::ros2 {

/// builtin_interfaces/Time.
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  /// Rounded to the nearest ns; throws std::invalid_argument for non-finite or out-of-range t.
  static Time from_seconds(double t);
  double seconds() const { return sec + 1e-9 * nanosec; }
};

/// std_msgs/Header (no `seq` in ROS 2).
struct Header {
  Time stamp;
  std::string frame_id;
};

/// geometry_msgs/Pose.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// std_msgs/String.
struct String {
  std::string data;
};

/// geometry_msgs/Twist.
struct Twist {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();
};

/// sensor_msgs/PointField.
struct PointField {
  enum Datatype : std::uint8_t { kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kFloat32 = 7, kFloat64 = 8 };
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = kFloat32;
  std::uint32_t count = 1;
};

/// sensor_msgs/PointCloud2.
struct PointCloud2 {
  Header header;
  std::uint32_t height = 1, width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0, row_step = 0;
  std::string data;  ///< uint8[]
  bool is_dense = true;
};

/// sensor_msgs/Imu. A covariance with element 0 = -1 means "not provided" (REP-145).
struct Imu {
  Header header;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::array<double, 9> orientation_covariance{};
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  std::array<double, 9> angular_velocity_covariance{};
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();
  std::array<double, 9> linear_acceleration_covariance{};
};

/// nav_msgs/Odometry (pose in header.frame_id, twist in child_frame_id).
struct Odometry {
  Header header;
  std::string child_frame_id;
  Pose pose;
  std::array<double, 36> pose_covariance{};
  Twist twist;
  std::array<double, 36> twist_covariance{};
};

/// geometry_msgs/TransformStamped (T_header.frame_id_child).
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/// tf2_msgs/TFMessage.
struct TFMessage {
  std::vector<TransformStamped> transforms;
};

std::string encode(const PointCloud2& m);
std::string encode(const Imu& m);
std::string encode(const String& m);
std::string encode(const Twist& m);
std::string encode(const Odometry& m);
std::string encode(const TFMessage& m);

PointCloud2 decode_point_cloud2(std::string_view cdr);
Imu decode_imu(std::string_view cdr);
String decode_string(std::string_view cdr);
Twist decode_twist(std::string_view cdr);
Odometry decode_odometry(std::string_view cdr);
TFMessage decode_tf_message(std::string_view cdr);

}  // namespace stepaside::formats::ros2
