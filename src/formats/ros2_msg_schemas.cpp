#include "formats/ros2_msg_schemas.hpp"

#include <map>
#include <set>
#include <vector>

namespace stepaside::formats::ros2 {

namespace {

struct Definition {
  std::string_view fields;
  std::vector<std::string_view> depends;  ///< the nested types the fields use, in field order
};

// "pkg/Type" -> its fields; the single source for every schema below.
const std::map<std::string_view, Definition>& definitions() {
  static const std::map<std::string_view, Definition> d{
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/String", {"string data\n", {}}},
      {"std_msgs/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n", {}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/PoseWithCovariance",
       {"geometry_msgs/Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/Pose"}}},
      {"geometry_msgs/Twist",
       {"geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n", {"geometry_msgs/Vector3"}}},
      {"geometry_msgs/TwistWithCovariance",
       {"geometry_msgs/Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/Twist"}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
        {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"sensor_msgs/PointField", {"string name\nuint32 offset\nuint8 datatype\nuint32 count\n", {}}},
      {"sensor_msgs/PointCloud2",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\nbool is_bigendian\n"
        "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
        {"std_msgs/Header", "sensor_msgs/PointField"}}},
      {"sensor_msgs/Imu",
       {"std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
        "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
        "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n",
        {"std_msgs/Header", "geometry_msgs/Quaternion", "geometry_msgs/Vector3"}}},
      {"nav_msgs/Odometry",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
        "geometry_msgs/TwistWithCovariance twist\n",
        {"std_msgs/Header", "geometry_msgs/PoseWithCovariance", "geometry_msgs/TwistWithCovariance"}}},
      {"tf2_msgs/TFMessage", {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}}},
  };
  return d;
}

// Depth-first, each dependency once, in the order the fields first use it.
void append_dependencies(std::string_view type, std::set<std::string_view>& done, std::string& out) {
  for (std::string_view dep : definitions().at(type).depends) {
    if (!done.insert(dep).second) continue;
    out += std::string(80, '=');
    out += "\nMSG: ";
    out += dep;
    out += '\n';
    out += definitions().at(dep).fields;
    append_dependencies(dep, done, out);
  }
}

Ros2Schema schema(std::string_view type) {
  const std::string_view pkg = type.substr(0, type.find('/'));
  Ros2Schema s{std::string(pkg) + "/msg/" + std::string(type.substr(pkg.size() + 1)),
               std::string(definitions().at(type).fields)};
  std::set<std::string_view> done{type};
  append_dependencies(type, done, s.text);
  return s;
}

}  // namespace

Ros2Schema point_cloud2_schema() { return schema("sensor_msgs/PointCloud2"); }
Ros2Schema imu_schema() { return schema("sensor_msgs/Imu"); }
Ros2Schema string_schema() { return schema("std_msgs/String"); }
Ros2Schema twist_schema() { return schema("geometry_msgs/Twist"); }
Ros2Schema odometry_schema() { return schema("nav_msgs/Odometry"); }
Ros2Schema tf_message_schema() { return schema("tf2_msgs/TFMessage"); }

}  // namespace stepaside::formats::ros2
