#include "ros2/bag_replay.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>

#include "formats/format_error.hpp"
#include "formats/mcap_reader.hpp"
#include "formats/mcap_writer.hpp"
#include "formats/ros2_msg_schemas.hpp"
#include "formats/ros2_msgs.hpp"
#include "formats/ros2_point_cloud.hpp"
#include "pipeline/mcap_topics.hpp"
#include "pipeline/pipeline.hpp"
#include "ros2/initial_pose.hpp"
#include "ros2/livox_cdr.hpp"

namespace stepaside::ros2 {

namespace {

constexpr double kStandardGravity = 9.80665;
constexpr double kMaxStampJump = 3600.0;  // s past the replay's clock: a stamp beyond is unusable
constexpr std::string_view kPointCloud2 = "sensor_msgs/msg/PointCloud2", kImu = "sensor_msgs/msg/Imu",
                           kOdometry = "nav_msgs/msg/Odometry";
constexpr std::string_view kCmdVelTopic = "/cmd_vel";  // the replay's commands (a bag's own are replaced)

struct StreamCount {
  std::size_t messages = 0, used = 0, dropped = 0;
  std::string first_error;
  nlohmann::json json() const {
    return {{"messages", messages}, {"used", used}, {"dropped", dropped}, {"first_error", first_error}};
  }
};

std::string schema_name(const formats::McapReader& r, const formats::McapChannel& c) {
  const auto it = r.schemas().find(c.schema_id);
  return it == r.schemas().end() ? std::string() : it->second.name;
}

// The topic to use for a stream: the configured one (which must exist), or the only channel
// with one of `schemas` (in order of preference); empty when `optional` and none exists.
std::string resolve(const formats::McapReader& r, const std::string& configured,
                    std::initializer_list<std::string_view> schemas, std::string_view what, bool optional) {
  if (!configured.empty()) {
    for (const auto& [id, c] : r.channels())
      if (c.topic == configured) return configured;
    throw std::invalid_argument(fmt::format("replay: the bag has no topic '{}' (for the {})", configured, what));
  }
  for (const std::string_view schema : schemas) {
    std::vector<std::string> topics;
    for (const auto& [id, c] : r.channels())
      if (c.message_encoding == "cdr" && schema_name(r, c) == schema) topics.push_back(c.topic);
    if (topics.size() == 1) return topics.front();
    if (topics.size() > 1)
      throw std::invalid_argument(fmt::format("replay: several {} topics for the {} ({}); choose one with an option",
                                              schema, what, fmt::join(topics, ", ")));
  }
  if (optional) return {};
  throw std::invalid_argument(
      fmt::format("replay: the bag has no {} topic (looked for {})", what, fmt::join(schemas, " or ")));
}

// The cycle's tracks for diagnostics.jsonl: id, filtered position and velocity.
nlohmann::json tracks_json(const pipeline::CycleDiagnostics& d) {
  nlohmann::json tracks = nlohmann::json::array();
  for (const auto& tr : d.tracks)
    tracks.push_back({{"id", tr.id},
                      {"p", {tr.position.x(), tr.position.y()}},
                      {"v", {tr.velocity.x(), tr.velocity.y()}}});
  return tracks;
}

}  // namespace

nlohmann::json replay_bag(const std::filesystem::path& bag, const ReplayConfig& config,
                          const std::filesystem::path& out_dir,
                          const std::function<void(const pipeline::Pipeline&)>& on_cycle) {
  if (!(config.control_period > 0.0 && config.control_period <= 10.0))
    throw std::invalid_argument("replay: control_period must be in (0, 10] s");
  if (!config.goal.empty() && config.goal.size() != 3) throw std::invalid_argument("replay: goal must be [x, y, yaw]");
  const std::optional<Pose3> initial_pose = initial_pose_from(config.initial_pose, "replay: initial_pose");
  formats::McapReader reader = formats::McapReader::open(bag);
  const std::string lidar_topic =
      resolve(reader, config.lidar_topic, {kCustomMsgSchemaName, kPointCloud2}, "LiDAR", false);
  const std::string imu_topic = resolve(reader, config.imu_topic, {kImu}, "IMU", true);
  const std::string odometry_topic =
      config.odometry_topic == "none" ? std::string() : resolve(reader, config.odometry_topic, {kOdometry}, "odometry", true);
  spdlog::info("replay: LiDAR {}, IMU {}, odometry {}", lidar_topic, imu_topic.empty() ? "(none)" : imu_topic,
               odometry_topic.empty() ? "(none)" : odometry_topic);

  pipeline::Pipeline pipe(config.pipeline);
  const double accel_scale = config.imu_accel_in_g ? kStandardGravity : 1.0;
  StreamCount lidar, imu, odometry;
  std::size_t dropped_points = 0, cycles = 0, stopped_cycles = 0;
  std::optional<double> epoch;
  std::int64_t next_cycle = 0;  ///< the next cycle runs at next_cycle * control_period
  std::optional<double> newest;  ///< the newest usable stamp, relative s
  bool initial_pose_set = false;

  std::filesystem::create_directories(out_dir);
  std::ofstream diagnostics(out_dir / "diagnostics.jsonl");
  formats::McapWriter out(out_dir / "run.mcap");
  std::map<std::uint16_t, std::uint16_t> copied_channel;  // input channel -> output channel
  std::map<std::uint16_t, std::uint16_t> copied_schema;
  const auto twist = formats::ros2::twist_schema();
  const std::uint16_t cmd_channel = out.add_channel(out.add_schema(twist.name, "ros2msg", twist.text), kCmdVelTopic, "cdr");
  pipeline::McapTopics topics(out, config.map_frame);

  // Every cycle due before a message stamped t, i.e. at most t - kCycleStampTolerance.
  auto step_until = [&](double t) {
    if (!epoch) return;
    for (double ts = static_cast<double>(next_cycle) * config.control_period; ts + kCycleStampTolerance < t;
         ts = static_cast<double>(++next_cycle) * config.control_period) {
      const Command cmd = pipe.step(ts);
      const auto& d = pipe.diagnostics();
      ++cycles;
      if (!d.stop_reason.empty()) ++stopped_cycles;
      const std::uint64_t ns = formats::mcap_time_ns(ts + *epoch);
      formats::ros2::Twist tw;
      tw.linear = {cmd.vx, cmd.vy, 0.0};
      tw.angular = {0.0, 0.0, cmd.wz};
      out.write(cmd_channel, ns, ns, formats::ros2::encode(tw));
      topics.write(pipe, ts + *epoch);
      if (on_cycle) on_cycle(pipe);
      diagnostics << nlohmann::json{{"t", ts},
                                    {"robot", {d.robot.x(), d.robot.y(), d.robot.yaw}},
                                    {"command", {d.command.vx, d.command.vy, d.command.wz}},
                                    {"state", behavior::to_string(d.state)},
                                    {"stop_reason", d.stop_reason},
                                    {"tracks", tracks_json(d)},
                                    {"step_ms", d.timings.total}}
                         .dump()
                  << "\n";
    }
  };

  // A stamp (absolute s) on the replay's clock; nullopt when unusable. The first one fixes the
  // epoch, and the Pipeline starts then, as the simulator's starts before its first period.
  auto relative = [&](double stamp) -> std::optional<double> {
    if (!std::isfinite(stamp) || stamp < 0.0) return std::nullopt;
    if (!epoch) {
      epoch = std::floor(stamp);
      const double t = stamp - *epoch;
      next_cycle = static_cast<std::int64_t>(std::floor(t / config.control_period)) + 1;
      if (!config.goal.empty()) pipe.set_task(Task::go_to(Pose2(config.goal[0], config.goal[1], config.goal[2])), t);
    }
    const double t = stamp - *epoch;
    // A stamp far past the clock is a broken one (stepping up to it would run for ever).
    if (t > static_cast<double>(next_cycle) * config.control_period + kMaxStampJump) return std::nullopt;
    if (!newest || t > *newest) newest = t;
    return t;
  };

  auto drop = [](StreamCount& s, const std::string& why) {
    ++s.dropped;
    if (s.first_error.empty()) s.first_error = why;
  };

  std::size_t replaced_messages = 0;
  auto on_message = [&](const formats::McapMessageView& m) {
    // Every message is kept in the output as it was, but for the topics the replay writes
    // itself (a bag that is a run.mcap of ours has them): those are the replay's now.
    auto it = copied_channel.find(m.channel.id);
    if (m.channel.topic == kCmdVelTopic || topics.writes(m.channel.topic)) {
      ++replaced_messages;
    } else if (it == copied_channel.end()) {
      std::uint16_t schema_id = 0;
      if (m.schema) {
        auto s = copied_schema.find(m.schema->id);
        if (s == copied_schema.end())
          s = copied_schema.emplace(m.schema->id, out.add_schema(m.schema->name, m.schema->encoding, m.schema->data)).first;
        schema_id = s->second;
      }
      it = copied_channel.emplace(m.channel.id, out.add_channel(schema_id, m.channel.topic, m.channel.message_encoding)).first;
    }
    if (it != copied_channel.end()) out.write(it->second, m.log_time, m.publish_time, m.data);

    const std::string& topic = m.channel.topic;
    StreamCount* stream = topic == lidar_topic ? &lidar : topic == imu_topic ? &imu
                          : topic == odometry_topic ? &odometry : nullptr;
    if (stream == nullptr) return;
    ++stream->messages;
    try {
      if (stream == &lidar) {
        std::size_t dropped = 0;
        PointFrame f = m.schema && m.schema->name == kCustomMsgSchemaName
                           ? decode_livox_custom_msg(m.data, &dropped)
                           : formats::ros2::from_point_cloud2(formats::ros2::decode_point_cloud2(m.data), &dropped);
        const auto t = relative(f.stamp);
        if (!t) return drop(lidar, "bad stamp");
        step_until(*t);
        f.stamp = *t;
        // The odometry starts with the first frame (the IMU before it only waits in a queue),
        // so that is when the base stands at initial_pose.
        if (!initial_pose_set && initial_pose) pipe.set_initial_pose(*initial_pose, f.stamp);
        initial_pose_set = true;
        dropped_points += dropped;
        pipe.push_points(f);
      } else if (stream == &imu) {
        const auto msg = formats::ros2::decode_imu(m.data);
        ImuSample s{msg.header.stamp.seconds(), msg.angular_velocity, accel_scale * msg.linear_acceleration};
        const auto t = relative(s.stamp);
        if (!t || !s.gyro.allFinite() || !s.accel.allFinite()) return drop(imu, "non-finite reading or bad stamp");
        step_until(*t);
        s.stamp = *t;
        pipe.push_imu(s);
      } else {
        const auto msg = formats::ros2::decode_odometry(m.data);
        const auto t = relative(msg.header.stamp.seconds());
        const Eigen::Quaterniond q = msg.pose.orientation;
        if (!t || !msg.pose.position.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-6)
          return drop(odometry, "non-finite pose or bad stamp");
        step_until(*t);
        pipe.push_odometry({*t, Pose3(q.normalized(), msg.pose.position),
                            Command{msg.twist.linear.x(), msg.twist.linear.y(), msg.twist.angular.z()}});
      }
      ++stream->used;
    } catch (const formats::FormatError& e) {
      drop(*stream, e.what());
    }
  };

  std::string input_error;
  if (reader.indexed()) {
    reader.read_indexed(on_message);
  } else {
    spdlog::warn("replay: {} has no index; reading it linearly", bag.string());
    try {
      reader.read_linear(on_message);
    } catch (const formats::FormatError& e) {
      input_error = e.what();
      spdlog::error("replay: {} (replayed what came before)", input_error);
    }
  }
  // The bag's last period ends with its newest stamp: its cycle runs too.
  if (newest) step_until(*newest + 2.0 * kCycleStampTolerance);
  out.close();

  nlohmann::json transitions = nlohmann::json::array();
  for (const behavior::Transition& tr : pipe.behavior().transitions())
    transitions.push_back({{"t", tr.t}, {"from", behavior::to_string(tr.from)}, {"to", behavior::to_string(tr.to)},
                           {"reason", tr.reason}});
  nlohmann::json perception_input = nlohmann::json::object();
  for (const auto& [reason, count] : pipe.perception().input_counts()) perception_input[reason] = count;
  nlohmann::json summary = {{"bag", bag.string()},
                            {"topics", {{"lidar", lidar_topic}, {"imu", imu_topic}, {"odometry", odometry_topic}}},
                            {"lidar", lidar.json()},
                            {"imu", imu.json()},
                            {"odometry", odometry.json()},
                            {"dropped_points", dropped_points},
                            {"replaced_messages", replaced_messages},
                            {"cycles", cycles},
                            {"stopped_cycles", stopped_cycles},
                            {"perception", config.pipeline.perception},
                            {"perception_input", perception_input},
                            {"input_error", input_error},
                            {"behaviour_transitions", transitions}};
  std::ofstream(out_dir / "summary.json") << summary.dump(2) << "\n";
  return summary;
}

}  // namespace stepaside::ros2
