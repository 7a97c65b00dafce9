#pragma once
// The `ros2msg` schema text of each message in ros2_msgs.hpp, as an MCAP Schema record holds it
// (MCAP registry): the type's own .msg fields, then each dependency once, preceded by a line of
// 80 '=' and `MSG: pkg/Type`. Nested types are fully qualified so a parser needs no package
// context. Field lists follow ros2/common_interfaces (Humble..Rolling); constants and comments,
// which are not on the wire, are left out.

#include <string>
#include <string_view>

namespace stepaside::formats::ros2 {

/// An MCAP schema: name (e.g. "sensor_msgs/msg/Imu") and ros2msg text.
struct Ros2Schema {
  std::string name;
  std::string text;
};

Ros2Schema point_cloud2_schema();
Ros2Schema imu_schema();
Ros2Schema string_schema();
Ros2Schema twist_schema();
Ros2Schema odometry_schema();
Ros2Schema tf_message_schema();

}  // namespace stepaside::formats::ros2
