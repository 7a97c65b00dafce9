#include "ros2/messages.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "formats/format_error.hpp"
#include "formats/ros2_point_cloud.hpp"

namespace stepaside::ros2 {

namespace {

// Cyclone serialises a char* string; ours are never null, so empty fields point here.
char kEmpty[] = "";

char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

bool finite(const geometry_msgs_msg_dds__Vector3_& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Eigen::Vector3d vec(const geometry_msgs_msg_dds__Vector3_& v) { return {v.x, v.y, v.z}; }

geometry_msgs_msg_dds__Vector3_ to_vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// A finite, non-degenerate quaternion, normalised; nullopt otherwise.
std::optional<Eigen::Quaterniond> quaternion(const geometry_msgs_msg_dds__Quaternion_& q) {
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  if (!e.coeffs().allFinite() || e.norm() < 1e-6) return std::nullopt;
  return e.normalized();
}

geometry_msgs_msg_dds__Pose_ to_pose(const Pose3& p) {
  return {{p.t.x(), p.t.y(), p.t.z()}, {p.q.x(), p.q.y(), p.q.z(), p.q.w()}};
}

std_msgs_msg_dds__Header_ header(double t_abs, const char* frame_id) {
  return {to_dds_time(t_abs), const_cast<char*>(frame_id)};
}

}  // namespace

formats::ros2::PointCloud2 from_dds(const sensor_msgs_msg_dds__PointCloud2_& m) {
  formats::ros2::PointCloud2 c;
  c.header.stamp = {m.header.stamp.sec, m.header.stamp.nanosec};
  c.header.frame_id = m.header.frame_id ? m.header.frame_id : "";
  c.height = m.height;
  c.width = m.width;
  c.fields.reserve(m.fields._length);
  for (std::uint32_t i = 0; i < m.fields._length; ++i) {
    const auto& f = m.fields._buffer[i];
    if (f.name == nullptr) throw formats::FormatError(fmt::format("PointCloud2: field {} has no name", i));
    c.fields.push_back({f.name, f.offset, f.datatype, f.count});
  }
  c.is_bigendian = m.is_bigendian;
  c.point_step = m.point_step;
  c.row_step = m.row_step;
  c.data.assign(reinterpret_cast<const char*>(m.data._buffer), m.data._length);
  c.is_dense = m.is_dense;
  return c;
}

std::optional<ImuSample> imu_from_dds(const sensor_msgs_msg_dds__Imu_& m, double accel_scale) {
  if (!finite(m.angular_velocity) || !finite(m.linear_acceleration)) return std::nullopt;
  ImuSample s;
  s.stamp = stamp_seconds(m.header.stamp);
  s.gyro = vec(m.angular_velocity);
  s.accel = accel_scale * vec(m.linear_acceleration);
  return s;
}

std::optional<pipeline::OdometrySample> odometry_from_dds(const nav_msgs_msg_dds__Odometry_& m) {
  const auto& p = m.pose.pose.position;
  const auto q = quaternion(m.pose.pose.orientation);
  const auto& v = m.twist.twist;
  if (!q || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !finite(v.linear) ||
      !finite(v.angular))
    return std::nullopt;
  return pipeline::OdometrySample{stamp_seconds(m.header.stamp), Pose3(*q, Eigen::Vector3d(p.x, p.y, p.z)),
                                  Command{v.linear.x, v.linear.y, v.angular.z}};
}

std::optional<Pose2> goal_from_dds(const geometry_msgs_msg_dds__PoseStamped_& m) {
  const auto& p = m.pose.position;
  const auto q = quaternion(m.pose.orientation);
  if (!q || !std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  return Pose3(*q, Eigen::Vector3d(p.x, p.y, p.z)).to_pose2();
}

std::optional<Command> command_from_dds(const geometry_msgs_msg_dds__Twist_& m) {
  const Command c{m.linear.x, m.linear.y, m.angular.z};
  if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.wz)) return std::nullopt;
  return c;
}

builtin_interfaces_msg_dds__Time_ to_dds_time(double t) {
  const formats::ros2::Time s = formats::ros2::Time::from_seconds(t);
  return {s.sec, s.nanosec};
}

geometry_msgs_msg_dds__Twist_ to_dds(const Command& c) { return {{c.vx, c.vy, 0.0}, {0.0, 0.0, c.wz}}; }

void to_dds(const PointFrame& frame, const std::string& frame_id, PointCloud2Out& out) {
  out.cloud = formats::ros2::to_point_cloud2(frame, frame_id);
  out.fields.clear();
  for (const auto& f : out.cloud.fields) out.fields.push_back({borrow(f.name), f.offset, f.datatype, f.count});
  auto& m = out.message;
  m.header = {{out.cloud.header.stamp.sec, out.cloud.header.stamp.nanosec}, borrow(out.cloud.header.frame_id)};
  m.height = out.cloud.height;
  m.width = out.cloud.width;
  m.fields = {static_cast<std::uint32_t>(out.fields.size()), static_cast<std::uint32_t>(out.fields.size()),
              out.fields.data(), false};
  m.is_bigendian = false;
  m.point_step = out.cloud.point_step;
  m.row_step = out.cloud.row_step;
  m.data = {static_cast<std::uint32_t>(out.cloud.data.size()), static_cast<std::uint32_t>(out.cloud.data.size()),
            reinterpret_cast<std::uint8_t*>(out.cloud.data.data()), false};
  m.is_dense = out.cloud.is_dense;
}

void to_dds(const PointFrame& frame, const std::string& frame_id, CustomMsgOut& out) {
  out.frame_id = frame_id;
  out.points.clear();
  out.points.reserve(frame.points.size());
  for (const LidarPoint& p : frame.points) {
    const double offset_ns = std::round(1e9 * static_cast<double>(p.dt));
    out.points.push_back({static_cast<std::uint32_t>(std::clamp(offset_ns, 0.0, 4294967295.0)), p.x, p.y, p.z,
                          static_cast<std::uint8_t>(std::clamp(p.intensity, 0.f, 255.f)), 0, p.line});
  }
  auto& m = out.message;
  m.header = header(frame.stamp, out.frame_id.c_str());
  const formats::ros2::Time s = formats::ros2::Time::from_seconds(frame.stamp);
  m.timebase = static_cast<std::uint64_t>(s.sec) * 1000000000ull + s.nanosec;
  m.point_num = static_cast<std::uint32_t>(out.points.size());
  m.lidar_id = 0;
  m.points = {m.point_num, m.point_num, out.points.data(), false};
}

sensor_msgs_msg_dds__Imu_ to_dds(const ImuSample& s, double t_abs, const char* frame_id, double accel_scale) {
  sensor_msgs_msg_dds__Imu_ m{};
  m.header = header(t_abs, frame_id);
  m.orientation = {0.0, 0.0, 0.0, 1.0};
  m.orientation_covariance[0] = -1.0;
  m.angular_velocity = to_vec(s.gyro);
  m.linear_acceleration = to_vec(s.accel / accel_scale);
  return m;
}

nav_msgs_msg_dds__Odometry_ to_dds_odometry(const Pose3& T, const Command& v, double t_abs, const char* frame_id,
                                            const char* child_frame_id) {
  nav_msgs_msg_dds__Odometry_ m{};
  m.header = header(t_abs, frame_id);
  m.child_frame_id = const_cast<char*>(child_frame_id);
  m.pose.pose = to_pose(T);
  m.twist.twist = to_dds(v);
  return m;
}

geometry_msgs_msg_dds__PoseStamped_ to_dds_pose(const Pose3& pose, double t_abs, const char* frame_id) {
  return {header(t_abs, frame_id), to_pose(pose)};
}

void to_dds(const std::vector<pipeline::TrackDiagnostics>& tracks, double t_abs, const std::string& frame_id,
            MarkerArrayOut& out) {
  constexpr std::int32_t kArrow = 0, kCylinder = 3, kLineStrip = 4, kAdd = 0, kDeleteAll = 3;
  out.frame_id = frame_id;
  out.markers.clear();
  out.points.clear();
  // Each track may own one velocity arrow and one predicted path: reserve so that the pointers
  // the markers hold into `points` stay valid.
  out.points.reserve(2 * tracks.size());
  static char kTracks[] = "tracks", kVelocity[] = "velocity", kPrediction[] = "prediction";
  auto marker = [&](char* ns, std::int32_t id, std::int32_t type, std::int32_t action) {
    visualization_msgs_msg_dds__Marker_ m{};
    m.header = header(t_abs, out.frame_id.c_str());
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = action;
    m.pose.orientation.w = 1.0;
    m.texture_resource = m.text = m.mesh_resource = kEmpty;
    m.texture.header = header(t_abs, out.frame_id.c_str());
    m.texture.format = kEmpty;
    m.mesh_file.filename = kEmpty;
    return m;
  };
  auto line = [&](visualization_msgs_msg_dds__Marker_& m, std::vector<geometry_msgs_msg_dds__Point_> pts) {
    out.points.push_back(std::move(pts));
    auto& p = out.points.back();
    m.points = {static_cast<std::uint32_t>(p.size()), static_cast<std::uint32_t>(p.size()), p.data(), false};
  };
  out.markers.push_back(marker(kTracks, 0, kArrow, kDeleteAll));
  for (const pipeline::TrackDiagnostics& tr : tracks) {
    const bool conflict = tr.conflict && tr.conflict->risk;
    const std_msgs_msg_dds__ColorRGBA_ color = conflict ? std_msgs_msg_dds__ColorRGBA_{0.9f, 0.1f, 0.1f, 0.8f}
                                                        : std_msgs_msg_dds__ColorRGBA_{0.1f, 0.8f, 0.2f, 0.8f};
    const auto id = static_cast<std::int32_t>(tr.id);
    auto body = marker(kTracks, id, kCylinder, kAdd);
    body.pose.position = {tr.position.x(), tr.position.y(), 0.85};
    body.scale = {0.5, 0.5, 1.7};
    body.color = color;
    out.markers.push_back(body);

    auto arrow = marker(kVelocity, id, kArrow, kAdd);
    arrow.scale = {0.05, 0.1, 0.1};  // shaft diameter, head diameter, head length
    arrow.color = color;
    line(arrow, {{tr.position.x(), tr.position.y(), 1.0},
                 {tr.position.x() + tr.velocity.x(), tr.position.y() + tr.velocity.y(), 1.0}});
    out.markers.push_back(arrow);

    if (!tr.horizon.empty()) {
      auto path = marker(kPrediction, id, kLineStrip, kAdd);
      path.scale = {0.04, 0.0, 0.0};
      path.color = color;
      std::vector<geometry_msgs_msg_dds__Point_> pts;
      for (const auto& h : tr.horizon) pts.push_back({h.mean.x(), h.mean.y(), 0.05});
      line(path, std::move(pts));
      out.markers.push_back(path);
    }
  }
  out.message.markers = {static_cast<std::uint32_t>(out.markers.size()), static_cast<std::uint32_t>(out.markers.size()),
                         out.markers.data(), false};
}

}  // namespace stepaside::ros2
