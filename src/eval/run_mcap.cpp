#include "eval/run_mcap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/cpu_time.hpp"
#include "formats/foxglove_messages.hpp"
#include "formats/foxglove_schemas.hpp"
#include "formats/ros2_msg_schemas.hpp"
#include "formats/ros2_msgs.hpp"
#include "formats/ros2_point_cloud.hpp"

namespace stepaside::eval {

namespace fg = formats::foxglove;
namespace ros2 = formats::ros2;

namespace {

const std::filesystem::path& with_parent(const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  return path;
}

// Non-negative and within a ROS 2 stamp (int32 seconds).
bool valid_time(double t) { return std::isfinite(t) && t >= 0.0 && t < 2147483647.0; }

// Point colours by ground-truth label: static world grey, unknown white, each person its own.
std::array<std::uint8_t, 4> label_color(std::int32_t label) {
  static constexpr std::array<std::array<std::uint8_t, 4>, 6> kPeople{{{230, 80, 60, 255},
                                                                      {60, 140, 230, 255},
                                                                      {240, 180, 40, 255},
                                                                      {150, 90, 210, 255},
                                                                      {50, 190, 120, 255},
                                                                      {230, 110, 180, 255}}};
  if (label == kLabelStatic) return {150, 150, 150, 255};
  if (label < 0) return {255, 255, 255, 255};
  return kPeople[static_cast<std::size_t>(label - 1) % kPeople.size()];
}

fg::Color person_color(std::int32_t id) {
  const auto c = label_color(std::max(1, id));
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 0.6};
}

// x, y, z FLOAT32 and red, green, blue, alpha UINT8: 16 bytes a point. People's points are all
// kept; the static world, which PointCloud2 carries in full anyway, only every
// `static_stride`-th point (none for 0: it is most of the points).
fg::PointCloud coloured_points(const PointFrame& frame, const std::string& frame_id, int static_stride) {
  fg::PointCloud pc;
  pc.stamp = frame.stamp;
  pc.frame_id = frame_id;
  pc.point_stride = 16;
  pc.fields = {{"x", 0, fg::PackedElementField::kFloat32},   {"y", 4, fg::PackedElementField::kFloat32},
               {"z", 8, fg::PackedElementField::kFloat32},   {"red", 12, fg::PackedElementField::kUint8},
               {"green", 13, fg::PackedElementField::kUint8}, {"blue", 14, fg::PackedElementField::kUint8},
               {"alpha", 15, fg::PackedElementField::kUint8}};
  const std::size_t step = static_cast<std::size_t>(std::max(0, static_stride));
  pc.data.resize(frame.points.size() * 16);
  char* p = pc.data.data();
  std::size_t static_seen = 0;
  for (const LidarPoint& q : frame.points) {
    if (q.label == kLabelStatic && (step == 0 || static_seen++ % step != 0)) continue;
    std::memcpy(p, &q.x, 4);
    std::memcpy(p + 4, &q.y, 4);
    std::memcpy(p + 8, &q.z, 4);
    const auto c = label_color(q.label);
    std::memcpy(p + 12, c.data(), 4);
    p += 16;
  }
  pc.data.resize(static_cast<std::size_t>(p - pc.data.data()));
  return pc;
}

}  // namespace

RunMcapWriter::RunMcapWriter(const std::filesystem::path& path, RunMcapConfig config)
    : config_(std::move(config)), writer_(with_parent(path), config_.mcap) {
  if (config_.static_point_stride < 0) throw std::invalid_argument("run.mcap: static_point_stride must be >= 0");
  auto ros = [&](const ros2::Ros2Schema& s, const std::string& topic) {
    return writer_.add_channel(writer_.add_schema(s.name, "ros2msg", s.text), topic, "cdr");
  };
  auto json = [&](const fg::JsonSchema& s, const std::string& topic) {
    return writer_.add_channel(writer_.add_schema(s.name, "jsonschema", s.text), topic, "json");
  };
  ch_.lidar = ros(ros2::point_cloud2_schema(), config_.lidar_topic);
  ch_.imu = ros(ros2::imu_schema(), config_.imu_topic);
  ch_.odom = ros(ros2::odometry_schema(), "/ground_truth/odom");
  ch_.tf = json(fg::frame_transform_schema(), "/tf");
  ch_.people = json(fg::scene_update_schema(), "/people");
  ch_.points = json(fg::point_cloud_schema(), "/lidar/points");
  ch_.map = json(fg::grid_schema(), "/map");
}

void RunMcapWriter::write(std::uint16_t channel, double t, const std::string& data) {
  const std::uint64_t ns = formats::mcap_time_ns(t);
  writer_.write(channel, ns, ns, data);
}

void RunMcapWriter::write_static(const sim::Simulator& sim, double t) {
  write(ch_.tf, t, fg::to_json(fg::FrameTransform{t, config_.base_frame, config_.lidar_frame, sim.T_base_lidar()}));
  write(ch_.tf, t, fg::to_json(fg::FrameTransform{t, config_.base_frame, config_.imu_frame, sim.T_base_imu()}));
  const OccupancyGrid& grid = sim.world().footprint();
  if (grid.empty()) return;
  fg::Grid g;
  g.stamp = t;
  g.frame_id = config_.world_frame;
  g.pose = Pose3(Eigen::Quaterniond::Identity(), {grid.origin.x(), grid.origin.y(), 0.0});
  g.column_count = static_cast<std::uint32_t>(grid.width);
  g.cell_size = {grid.resolution, grid.resolution};
  g.cell_stride = 1;
  g.row_stride = static_cast<std::uint32_t>(grid.width);
  g.fields = {{"occupancy", 0, fg::PackedElementField::kInt8}};  // 0 free, 100 occupied, -1 unknown
  g.data.assign(reinterpret_cast<const char*>(grid.cells.data()), grid.cells.size());
  write(ch_.map, t, fg::to_json(g));
}

void RunMcapWriter::add(const sim::Simulator& sim, const sim::SensorData& data, const pipeline::Pipeline* pipeline) {
  const CpuTimer timer(cpu_seconds_);
  if (!started_) {
    double t0 = data.time;
    for (const auto& f : data.lidar_frames) t0 = std::min(t0, f.stamp);
    for (const auto& s : data.imu) t0 = std::min(t0, s.stamp);
    for (const auto& p : data.truth_poses) t0 = std::min(t0, p.t);
    if (!valid_time(t0)) {
      ++dropped_;
      return;
    }
    write_static(sim, t0);
    started_ = true;
  }
  for (const auto& f : data.lidar_frames) {
    if (!valid_time(f.stamp)) {
      ++dropped_;
      continue;
    }
    const ros2::PointCloud2Cdr cloud(f, config_.lidar_frame);
    const std::uint64_t ns = formats::mcap_time_ns(f.stamp);
    writer_.write(ch_.lidar, ns, ns, cloud.size(), [&](char* out) { cloud.write_to(out); });
    write(ch_.points, f.stamp, fg::to_json(coloured_points(f, config_.lidar_frame, config_.static_point_stride)));
  }
  for (const auto& s : data.imu) {
    if (!valid_time(s.stamp)) {
      ++dropped_;
      continue;
    }
    ros2::Imu m;
    m.header = {ros2::Time::from_seconds(s.stamp), config_.imu_frame};
    m.orientation_covariance[0] = -1.0;  // REP-145: no orientation estimate
    m.angular_velocity = s.gyro;
    m.linear_acceleration = s.accel;
    write(ch_.imu, s.stamp, ros2::encode(m));
  }
  for (const auto& p : data.truth_poses) {
    if (!valid_time(p.t)) {
      ++dropped_;
      continue;
    }
    write(ch_.tf, p.t, fg::to_json(fg::FrameTransform{p.t, config_.world_frame, config_.base_frame, p.pose}));
  }
  const double t = data.truth.t;
  if (!valid_time(t)) {
    ++dropped_;
    return;
  }
  ros2::Odometry odom;
  odom.header = {ros2::Time::from_seconds(t), config_.world_frame};
  odom.child_frame_id = config_.base_frame;
  odom.pose.position = data.truth.T_world_base.t;
  odom.pose.orientation = data.truth.T_world_base.q;
  odom.twist.linear = {data.truth.velocity.vx, data.truth.velocity.vy, 0.0};
  odom.twist.angular = {0.0, 0.0, data.truth.velocity.wz};
  write(ch_.odom, t, ros2::encode(odom));

  // People: the whole set is replaced each period (delete all, then who is present).
  fg::SceneUpdate people;
  people.deletions.push_back({t, fg::SceneEntityDeletion::kAll, ""});
  const auto& humans = sim.scenario().humans;
  for (const auto& p : data.truth.people) {
    if (!p.present) continue;
    const double height =
        p.id >= 1 && static_cast<std::size_t>(p.id) <= humans.size() ? humans[static_cast<std::size_t>(p.id - 1)].height : 1.75;
    fg::SceneEntity e;
    e.stamp = t;
    e.frame_id = config_.world_frame;
    e.id = "person/" + std::to_string(p.id);
    e.metadata = {{"speed_mps", std::to_string(p.velocity.norm())}};
    const fg::Color color = person_color(p.id);
    e.cylinders.push_back({Pose3(Eigen::Quaterniond::Identity(), {p.position.x(), p.position.y(), height / 2}),
                           {2 * p.radius, 2 * p.radius, height}, 1.0, 1.0, color});
    e.texts.push_back({Pose3(Eigen::Quaterniond::Identity(), {p.position.x(), p.position.y(), height + 0.2}), true,
                       14.0, true, {1, 1, 1, 1}, std::to_string(p.id)});
    const double speed = p.velocity.norm();
    if (speed > 0.05) {
      const double yaw = std::atan2(p.velocity.y(), p.velocity.x());
      e.arrows.push_back({Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
                                {p.position.x(), p.position.y(), 0.1}),
                          speed, 0.05, 0.15, 0.12, {color.r, color.g, color.b, 1.0}});
    }
    people.entities.push_back(std::move(e));
  }
  write(ch_.people, t, fg::to_json(people));
  if (!pipeline) return;
  if (!pipeline_topics_) pipeline_topics_.emplace(writer_, config_.world_frame, config_.pipeline);
  pipeline_topics_->write(*pipeline, t);
}

void RunMcapWriter::close() {
  const CpuTimer timer(cpu_seconds_);
  writer_.close();
}

}  // namespace stepaside::eval
