#include "formats/ros2_msgs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "formats/cdr_reader.hpp"
#include "formats/cdr_writer.hpp"

namespace stepaside::formats::ros2 {

Time Time::from_seconds(double t) {
  if (!std::isfinite(t) || t < std::numeric_limits<std::int32_t>::min() || t >= std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument(fmt::format("ros2::Time: {} s cannot be a stamp", t));
  double sec = std::floor(t);
  double ns = std::round((t - sec) * 1e9);
  if (ns >= 1e9) {
    sec += 1.0;
    ns -= 1e9;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(ns)};
}

namespace {

// Each message is a list of fields in wire order; put_* and get_* mirror each other.

void put(CdrWriter& w, const Header& h) {
  w.put<std::int32_t>(h.stamp.sec);
  w.put<std::uint32_t>(h.stamp.nanosec);
  w.put_string(h.frame_id);
}
Header get_header(CdrReader& r) {
  Header h;
  h.stamp.sec = r.get<std::int32_t>("header.stamp.sec");
  h.stamp.nanosec = r.get<std::uint32_t>("header.stamp.nanosec");
  if (h.stamp.nanosec >= 1000000000u) r.fail("header.stamp.nanosec", "must be < 1e9");
  h.frame_id = r.get_string("header.frame_id");
  return h;
}

void put(CdrWriter& w, const Eigen::Vector3d& v) {
  w.put(v.x());
  w.put(v.y());
  w.put(v.z());
}
Eigen::Vector3d get_vector3(CdrReader& r, std::string_view field) {
  const double x = r.get<double>(field), y = r.get<double>(field), z = r.get<double>(field);
  return {x, y, z};
}

void put(CdrWriter& w, const Eigen::Quaterniond& q) {
  w.put(q.x());
  w.put(q.y());
  w.put(q.z());
  w.put(q.w());
}
Eigen::Quaterniond get_quaternion(CdrReader& r, std::string_view field) {
  const double x = r.get<double>(field), y = r.get<double>(field), z = r.get<double>(field), qw = r.get<double>(field);
  return Eigen::Quaterniond(qw, x, y, z);  // as sent, not normalised: the consumer decides
}

void put(CdrWriter& w, const Twist& t) {
  put(w, t.linear);
  put(w, t.angular);
}
Twist get_twist(CdrReader& r) {
  Twist t;
  t.linear = get_vector3(r, "twist.linear");
  t.angular = get_vector3(r, "twist.angular");
  return t;
}

template <std::size_t N>
void put(CdrWriter& w, const std::array<double, N>& a) {
  w.put_array(a.data(), N);
}
template <std::size_t N>
std::array<double, N> get_doubles(CdrReader& r, std::string_view field) {
  std::array<double, N> a{};
  r.get_array(a.data(), N, field);
  return a;
}

// Sizes below which an element cannot be, for the sequence-length check (padding ignored).
constexpr std::size_t kMinPointFieldSize = 4 + 4 + 1 + 4;
constexpr std::size_t kMinTransformSize = 8 + 4 + 4 + 7 * 8;

}  // namespace

std::string encode(const PointCloud2& m) {
  CdrWriter w;
  w.reserve(m.data.size() + 64 + 32 * m.fields.size() + m.header.frame_id.size());
  put(w, m.header);
  w.put(m.height);
  w.put(m.width);
  w.put_sequence_size(m.fields.size());
  for (const auto& f : m.fields) {
    w.put_string(f.name);
    w.put(f.offset);
    w.put(f.datatype);
    w.put(f.count);
  }
  w.put_bool(m.is_bigendian);
  w.put(m.point_step);
  w.put(m.row_step);
  w.put_byte_sequence(m.data);
  w.put_bool(m.is_dense);
  return w.take();
}

PointCloud2 decode_point_cloud2(std::string_view cdr) {
  CdrReader r(cdr, "sensor_msgs/msg/PointCloud2");
  PointCloud2 m;
  m.header = get_header(r);
  m.height = r.get<std::uint32_t>("height");
  m.width = r.get<std::uint32_t>("width");
  m.fields.resize(r.get_sequence_size("fields", kMinPointFieldSize));
  for (auto& f : m.fields) {
    f.name = r.get_string("fields[].name");
    f.offset = r.get<std::uint32_t>("fields[].offset");
    f.datatype = r.get<std::uint8_t>("fields[].datatype");
    f.count = r.get<std::uint32_t>("fields[].count");
  }
  m.is_bigendian = r.get_bool("is_bigendian");
  m.point_step = r.get<std::uint32_t>("point_step");
  m.row_step = r.get<std::uint32_t>("row_step");
  m.data = std::string(r.get_byte_sequence("data"));
  m.is_dense = r.get_bool("is_dense");
  return m;
}

std::string encode(const Imu& m) {
  CdrWriter w;
  put(w, m.header);
  put(w, m.orientation);
  put(w, m.orientation_covariance);
  put(w, m.angular_velocity);
  put(w, m.angular_velocity_covariance);
  put(w, m.linear_acceleration);
  put(w, m.linear_acceleration_covariance);
  return w.take();
}

Imu decode_imu(std::string_view cdr) {
  CdrReader r(cdr, "sensor_msgs/msg/Imu");
  Imu m;
  m.header = get_header(r);
  m.orientation = get_quaternion(r, "orientation");
  m.orientation_covariance = get_doubles<9>(r, "orientation_covariance");
  m.angular_velocity = get_vector3(r, "angular_velocity");
  m.angular_velocity_covariance = get_doubles<9>(r, "angular_velocity_covariance");
  m.linear_acceleration = get_vector3(r, "linear_acceleration");
  m.linear_acceleration_covariance = get_doubles<9>(r, "linear_acceleration_covariance");
  return m;
}

std::string encode(const String& m) {
  CdrWriter w;
  w.put_string(m.data);
  return w.take();
}

String decode_string(std::string_view cdr) {
  CdrReader r(cdr, "std_msgs/msg/String");
  return {r.get_string("data")};
}

std::string encode(const Twist& m) {
  CdrWriter w;
  put(w, m);
  return w.take();
}

Twist decode_twist(std::string_view cdr) {
  CdrReader r(cdr, "geometry_msgs/msg/Twist");
  return get_twist(r);
}

std::string encode(const Odometry& m) {
  CdrWriter w;
  put(w, m.header);
  w.put_string(m.child_frame_id);
  put(w, m.pose.position);
  put(w, m.pose.orientation);
  put(w, m.pose_covariance);
  put(w, m.twist);
  put(w, m.twist_covariance);
  return w.take();
}

Odometry decode_odometry(std::string_view cdr) {
  CdrReader r(cdr, "nav_msgs/msg/Odometry");
  Odometry m;
  m.header = get_header(r);
  m.child_frame_id = r.get_string("child_frame_id");
  m.pose.position = get_vector3(r, "pose.pose.position");
  m.pose.orientation = get_quaternion(r, "pose.pose.orientation");
  m.pose_covariance = get_doubles<36>(r, "pose.covariance");
  m.twist = get_twist(r);
  m.twist_covariance = get_doubles<36>(r, "twist.covariance");
  return m;
}

std::string encode(const TFMessage& m) {
  CdrWriter w;
  w.put_sequence_size(m.transforms.size());
  for (const auto& t : m.transforms) {
    put(w, t.header);
    w.put_string(t.child_frame_id);
    put(w, t.translation);
    put(w, t.rotation);
  }
  return w.take();
}

TFMessage decode_tf_message(std::string_view cdr) {
  CdrReader r(cdr, "tf2_msgs/msg/TFMessage");
  TFMessage m;
  m.transforms.resize(r.get_sequence_size("transforms", kMinTransformSize));
  for (auto& t : m.transforms) {
    t.header = get_header(r);
    t.child_frame_id = r.get_string("transforms[].child_frame_id");
    t.translation = get_vector3(r, "transforms[].transform.translation");
    t.rotation = get_quaternion(r, "transforms[].transform.rotation");
  }
  return m;
}

}  // namespace stepaside::formats::ros2
