#include "ros2/dds_sim.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "ros2/dds.hpp"
#include "ros2/messages.hpp"
#include "sim/simulator.hpp"

namespace stepaside::ros2 {

namespace {

using Clock = std::chrono::steady_clock;

void validate(const DdsSimConfig& c) {
  auto fail = [](std::string_view field, std::string why) {
    throw std::invalid_argument(fmt::format("dds sim: {}: {}", field, why));
  };
  if (c.lidar_format != "pointcloud2" && c.lidar_format != "livox_custom")
    fail("lidar_format", fmt::format("'{}' is not pointcloud2 or livox_custom", c.lidar_format));
  if (!(c.rate > 0.0 && c.rate <= 100.0)) fail("rate", "must be in (0, 100]");
  if (!(c.command_timeout > 0.0)) fail("command_timeout", "must be > 0");
  if (!(c.start_timeout >= 0.0)) fail("start_timeout", "must be >= 0");
  if (c.domain_id < -1 || c.domain_id > 232) fail("domain_id", "must be -1 or 0..232");
}

// The robot's side of the wire: sensors out, commands in.
class SimEndpoint {
 public:
  SimEndpoint(const DdsSimConfig& c, const Participant& p)
      : config_(c),
        imu_(p, sensor_msgs_msg_dds__Imu__desc, c.imu_topic, QosProfile::sensor_data()),
        cmd_(p, geometry_msgs_msg_dds__Twist__desc, c.cmd_vel_topic, QosProfile::default_profile()),
        goal_(p, geometry_msgs_msg_dds__PoseStamped__desc, c.goal_topic, QosProfile::default_profile()),
        waitset_(p) {
    if (c.lidar_format == "pointcloud2")
      cloud_.emplace(p, sensor_msgs_msg_dds__PointCloud2__desc, c.lidar_topic, QosProfile::sensor_data());
    else
      livox_.emplace(p, livox_ros_driver2_msg_dds__CustomMsg__desc, c.lidar_topic, QosProfile::sensor_data());
    if (c.publish_odometry)
      odometry_.emplace(p, nav_msgs_msg_dds__Odometry__desc, c.odometry_topic, QosProfile::default_profile());
    waitset_.attach(cmd_.handle());
  }

  void publish(const sim::SensorData& d, const Pose2& goal, bool goal_due) {
    for (const PointFrame& f : d.lidar_frames) {
      if (cloud_) {
        to_dds(f, config_.lidar_frame, cloud_msg_);
        cloud_->write(cloud_msg_.message);
      } else {
        to_dds(f, config_.lidar_frame, livox_msg_);
        livox_->write(livox_msg_.message);
      }
    }
    // The simulator already reports acceleration in g when the scenario says so (imu.accel_in_g).
    for (const ImuSample& s : d.imu) imu_.write(to_dds(s, s.stamp, config_.imu_frame.c_str(), 1.0));
    if (odometry_)
      odometry_->write(to_dds_odometry(d.truth.T_world_base, d.truth.velocity, d.truth.t, config_.map_frame.c_str(),
                                       config_.base_frame.c_str()));
    if (goal_due) goal_.write(to_dds_pose(Pose3::from_pose2(goal), d.time, config_.map_frame.c_str()));
  }

  /// Takes the commands received; true when at least one (valid) arrived.
  bool take_commands() {
    bool got = false;
    cmd_.take([&](const geometry_msgs_msg_dds__Twist_& m) {
      if (const auto c = command_from_dds(m)) {
        command_ = *c;
        command_wall_ = Clock::now();
        got = true;
        ++received_;
      } else {
        ++rejected_;
      }
    });
    return got;
  }

  /// Waits (up to `until`) for a command; true when one arrived.
  bool wait_command(Clock::time_point until) {
    while (true) {
      if (take_commands()) return true;
      const auto left = until - Clock::now();
      if (left <= Clock::duration::zero()) return false;
      waitset_.wait(left);
    }
  }

  /// The latest command, or zero when it is older than command_timeout.
  Command command() const {
    if (!command_wall_ ||
        std::chrono::duration<double>(Clock::now() - *command_wall_).count() > config_.command_timeout)
      return {};
    return command_;
  }
  std::size_t received() const { return received_; }
  std::size_t rejected() const { return rejected_; }

 private:
  const DdsSimConfig& config_;
  std::optional<Writer<sensor_msgs_msg_dds__PointCloud2_>> cloud_;
  std::optional<Writer<livox_ros_driver2_msg_dds__CustomMsg_>> livox_;
  Writer<sensor_msgs_msg_dds__Imu_> imu_;
  std::optional<Writer<nav_msgs_msg_dds__Odometry_>> odometry_;
  Reader<geometry_msgs_msg_dds__Twist_> cmd_;
  Writer<geometry_msgs_msg_dds__PoseStamped_> goal_;
  WaitSet waitset_;
  PointCloud2Out cloud_msg_;
  CustomMsgOut livox_msg_;
  Command command_;
  std::optional<Clock::time_point> command_wall_;
  std::size_t received_ = 0, rejected_ = 0;
};

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

nlohmann::json run_dds_sim(const sim::Scenario& sc, const DdsSimConfig& config, const std::filesystem::path& out_dir,
                           const PeriodHook& on_period) {
  validate(config);
  Participant participant(config.domain_id >= 0 ? static_cast<std::uint32_t>(config.domain_id)
                                                : domain_from_environment());
  SimEndpoint endpoint(config, participant);
  sim::Simulator sim(sc);
  const bool has_goal = sc.robot.task.kind == Task::Kind::kGoTo;
  const Pose2 goal = sc.robot.task.goal;

  // Nothing happens before a controller is there: wait for its first command (it publishes
  // zero twists while it waits for sensors), publishing the start state meanwhile.
  {
    sim::SensorData start;
    start.time = sim.time();
    start.truth = sim.truth();
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(config.start_timeout));
    bool found = false;
    while (!found && Clock::now() < until) {
      if (config.publish_odometry) endpoint.publish(start, goal, has_goal && config.publish_goal);
      found = endpoint.wait_command(std::min(until, Clock::now() + std::chrono::milliseconds(200)));
    }
    if (found)
      spdlog::info("dds sim: a controller is there; starting");
    else
      spdlog::warn("dds sim: no {} within {:.1f} s; starting anyway", config.cmd_vel_topic, config.start_timeout);
  }

  const auto wall_start = Clock::now();
  std::optional<Time> reached;
  double last_goal_sent = -1e9;
  std::size_t periods = 0, lockstep_timeouts = 0;
  Command cmd;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance(cmd);
    ++periods;
    if (on_period) on_period(sim, data);
    const bool goal_due = has_goal && config.publish_goal && data.time - last_goal_sent >= 1.0;
    if (goal_due) last_goal_sent = data.time;
    endpoint.publish(data, goal, goal_due);
    if (has_goal && !reached && (data.truth.base.t - goal.t).norm() <= config.goal_tolerance) reached = data.time;
    if (reached && config.stop_at_goal) break;
    if (config.lockstep) {
      const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(config.command_timeout));
      if (!endpoint.wait_command(until)) ++lockstep_timeouts;
    } else {
      const auto due = wall_start + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(sim.time() / config.rate));
      while (Clock::now() < due) endpoint.wait_command(due);
    }
    cmd = endpoint.command();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();

  nlohmann::json collisions = nlohmann::json::array();
  for (const auto& c : sim.collisions())
    collisions.push_back({{"t", c.t},
                          {"with", c.kind == sim::CollisionEvent::Kind::kPerson ? "person" : "static"},
                          {"person_id", c.person_id},
                          {"where", {c.where.x(), c.where.y()}}});
  const sim::GroundTruth end = sim.truth();
  nlohmann::json summary = {
      {"scenario", sc.name},
      {"scenario_file", sc.file.string()},
      {"seed", sc.seed},
      {"controller", "dds"},
      {"pacing", config.lockstep ? "lockstep" : fmt::format("real time x{}", config.rate)},
      {"duration_s", sim.time()},
      {"collisions", collisions.size()},
      {"collision_events", collisions},
      {"min_person_clearance_m", number_or_null(sim.min_person_clearance())},
      {"final_pose", {end.base.x(), end.base.y(), end.base.yaw}},
      {"goal_reached", reached.has_value()},
      {"time_to_goal_s", reached ? nlohmann::json(*reached) : nlohmann::json()},
      {"final_goal_distance_m", has_goal ? nlohmann::json((end.base.t - goal.t).norm()) : nlohmann::json()},
      {"periods", periods},
      {"commands_received", endpoint.received()},
      {"commands_rejected", endpoint.rejected()},
      {"lockstep_timeouts", lockstep_timeouts},
      {"wall_time_s", wall}};
  std::filesystem::create_directories(out_dir);
  std::ofstream(out_dir / "summary.json") << summary.dump(2) << "\n";
  return summary;
}

}  // namespace stepaside::ros2
