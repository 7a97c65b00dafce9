#include "ros2/node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "formats/format_error.hpp"
#include "formats/ros2_point_cloud.hpp"
#include "ros2/dds.hpp"
#include "ros2/initial_pose.hpp"
#include "ros2/livox_cdr.hpp"
#include "ros2/messages.hpp"

namespace stepaside::ros2 {

namespace {

constexpr double kStandardGravity = 9.80665;
// With `clock: sensor` a cycle due at t runs on the first stamp within this of t: stamps are
// quantised to ns and a simulator's periods are summed in floating point, so the stamp that
// completes a period may fall a hair short of it (and would otherwise skip a whole period).
constexpr double kCycleStampTolerance = 1e-3;  // s

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

void validate(const Ros2NodeConfig& c) {
  auto fail = [](std::string_view field, std::string why) {
    throw std::invalid_argument(fmt::format("node config: {}: {}", field, why));
  };
  if (c.domain_id < -1 || c.domain_id > 232) fail("domain_id", "must be -1 or 0..232");
  if (c.lidar_format != "pointcloud2" && c.lidar_format != "livox_custom")
    fail("lidar_format", fmt::format("'{}' is not pointcloud2 or livox_custom", c.lidar_format));
  if (!(c.control_rate > 0.0 && c.control_rate <= 1000.0)) fail("control_rate", "must be in (0, 1000] Hz");
  if (c.clock != "sensor" && c.clock != "system") fail("clock", fmt::format("'{}' is not sensor or system", c.clock));
  if (!(c.sensor_silence_timeout > 0.0)) fail("sensor_silence_timeout", "must be > 0 s");
  if (!(std::isfinite(c.sync_timeout) && c.sync_timeout >= 0.0)) fail("sync_timeout", "must be finite and >= 0 s");
  if (!c.goal.empty() && c.goal.size() != 3) fail("goal", "must be [x, y, yaw] or empty");
  for (const std::string* topic : {&c.lidar_topic, &c.imu_topic, &c.goal_topic, &c.cmd_vel_topic,
                                   &c.odometry_out_topic, &c.markers_topic, &c.avoidance_point_topic, &c.state_topic})
    dds_topic_name(*topic);
  if (!c.odometry_topic.empty()) dds_topic_name(c.odometry_topic);
  for (const std::string* q : {&c.lidar_qos, &c.imu_qos, &c.odometry_qos, &c.goal_qos}) QosProfile::from_name(*q);
  if (c.imu_queue_depth < 1) fail("imu_queue_depth", "must be at least 1");
  initial_pose_from(c.initial_pose, "node config: initial_pose");
  pipeline::validate(c.pipeline);
}

struct Ros2Node::Impl {
  Ros2NodeConfig config;
  Participant participant;
  std::optional<Reader<sensor_msgs_msg_dds__PointCloud2_>> cloud_in;
  std::optional<Reader<livox_ros_driver2_msg_dds__CustomMsg_>> livox_in;
  Reader<sensor_msgs_msg_dds__Imu_> imu_in;
  std::optional<Reader<nav_msgs_msg_dds__Odometry_>> odometry_in;
  Reader<geometry_msgs_msg_dds__PoseStamped_> goal_in;
  Writer<geometry_msgs_msg_dds__Twist_> cmd_out;
  Writer<nav_msgs_msg_dds__Odometry_> odometry_out;
  Writer<visualization_msgs_msg_dds__MarkerArray_> markers_out;
  Writer<geometry_msgs_msg_dds__PoseStamped_> avoidance_out;
  Writer<std_msgs_msg_dds__String_> state_out;
  WaitSet waitset;
  pipeline::Pipeline pipeline;

  /// A sensor stream as the wall-clock watchdog sees it: when its last usable message came.
  struct Arrivals {
    const char* name;
    std::optional<Clock::time_point> last;
    std::optional<double> covered;  ///< relative s up to which its data reach (sensor clock)
  };

  double accel_scale;
  std::optional<double> epoch;           ///< absolute s of relative time 0
  std::optional<double> newest_stamp;    ///< relative s (sensor clock)
  double last_cycle_t = -std::numeric_limits<double>::infinity();
  double next_cycle_t = -std::numeric_limits<double>::infinity();  ///< sensor clock: next cycle due
  Clock::time_point next_tick = Clock::now();  ///< wall: next control period (system clock, watchdog)
  Arrivals lidar_arrivals{"lidar", {}, {}}, imu_arrivals{"imu", {}, {}}, odometry_arrivals{"odometry", {}, {}};
  std::vector<const Arrivals*> needed;  ///< the streams the Pipeline needs (perception front end)
  std::optional<Clock::time_point> last_arrival;  ///< of any sensor message
  std::optional<Pose2> goal;
  bool task_set = false;
  std::optional<Pose3> initial_pose;  ///< given to the Pipeline with the first LiDAR frame, then cleared
  std::string last_stop_reason = "(start)";
  std::set<std::string> logged;  ///< rejection kinds already logged
  double pipeline_ms = 0.0;      ///< time inside the Pipeline during this spin
  double overhead_ms = 0.0;      ///< the node's own time since the last cycle
  MarkerArrayOut markers;

  Impl(const Ros2NodeConfig& c, const OccupancyGrid* map)
      : config((validate(c), c)),
        participant(c.domain_id >= 0 ? static_cast<std::uint32_t>(c.domain_id) : domain_from_environment()),
        imu_in(participant, sensor_msgs_msg_dds__Imu__desc, c.imu_topic,
               QosProfile{QosProfile::from_name(c.imu_qos).reliable, c.imu_queue_depth}),
        goal_in(participant, geometry_msgs_msg_dds__PoseStamped__desc, c.goal_topic, QosProfile::from_name(c.goal_qos)),
        cmd_out(participant, geometry_msgs_msg_dds__Twist__desc, c.cmd_vel_topic, QosProfile::default_profile()),
        odometry_out(participant, nav_msgs_msg_dds__Odometry__desc, c.odometry_out_topic, QosProfile::default_profile()),
        markers_out(participant, visualization_msgs_msg_dds__MarkerArray__desc, c.markers_topic,
                    QosProfile::default_profile()),
        avoidance_out(participant, geometry_msgs_msg_dds__PoseStamped__desc, c.avoidance_point_topic,
                      QosProfile::default_profile()),
        state_out(participant, std_msgs_msg_dds__String__desc, c.state_topic, QosProfile::default_profile()),
        waitset(participant),
        pipeline(c.pipeline, map),
        accel_scale(c.imu_accel_in_g ? kStandardGravity : 1.0) {
    const QosProfile lidar_qos = QosProfile::from_name(c.lidar_qos);
    if (c.lidar_format == "pointcloud2") {
      cloud_in.emplace(participant, sensor_msgs_msg_dds__PointCloud2__desc, c.lidar_topic, lidar_qos);
      waitset.attach(cloud_in->handle());
    } else {
      livox_in.emplace(participant, livox_ros_driver2_msg_dds__CustomMsg__desc, c.lidar_topic, lidar_qos);
      waitset.attach(livox_in->handle());
    }
    waitset.attach(imu_in.handle());
    waitset.attach(goal_in.handle());
    if (!c.odometry_topic.empty()) {
      odometry_in.emplace(participant, nav_msgs_msg_dds__Odometry__desc, c.odometry_topic,
                          QosProfile::from_name(c.odometry_qos));
      waitset.attach(odometry_in->handle());
    }
    for (const std::string& stream : pipeline.perception().needed_streams())
      for (const Arrivals* a : {&lidar_arrivals, &imu_arrivals, &odometry_arrivals})
        if (stream == a->name) needed.push_back(a);
    if (c.clock == "system") epoch = std::floor(system_now());
    if (!c.goal.empty()) goal = Pose2(c.goal[0], c.goal[1], c.goal[2]);
    initial_pose = initial_pose_from(c.initial_pose, "node config: initial_pose");
  }

  static double system_now() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  }

  void reject(NodeStats& stats, const std::string& kind, const std::string& why) {
    ++stats.rejected;
    if (logged.insert(kind).second) spdlog::warn("node: dropping {} ({}); further ones are only counted", kind, why);
  }

  /// A usable sensor message of `stream`, stamped `stamp_abs` (absolute s) with data reaching
  /// `extent` s beyond it (a LiDAR frame's last point): its time in the node's clock (feeding
  /// the sensor clock), or nullopt for a stamp that cannot be one.
  std::optional<double> arrived(Arrivals& stream, double stamp_abs, double extent = 0.0) {
    if (!std::isfinite(stamp_abs) || stamp_abs < 0.0) return std::nullopt;
    if (!epoch) epoch = std::floor(stamp_abs);
    const double t = stamp_abs - *epoch;
    if (!newest_stamp || t > *newest_stamp) newest_stamp = t;
    stream.covered = std::max(stream.covered.value_or(t + extent), t + extent);
    stream.last = last_arrival = Clock::now();
    return t;
  }

  /// Whether every stream the Pipeline needs has data reaching `t` (relative s).
  bool covered_to(double t) const {
    return std::all_of(needed.begin(), needed.end(), [t](const Arrivals* a) { return a->covered && *a->covered >= t; });
  }

  /// Why the robot must hold still at wall time `wall` because no sensor message has arrived
  /// for sensor_silence_timeout (naming each stream's silence), or nullopt.
  std::optional<std::string> silence(Clock::time_point wall) const {
    const auto seconds = [&](Clock::time_point since) { return std::chrono::duration<double>(wall - since).count(); };
    if (!last_arrival || seconds(*last_arrival) <= config.sensor_silence_timeout) return std::nullopt;
    std::string streams;
    for (const Arrivals* a : {&lidar_arrivals, &imu_arrivals, &odometry_arrivals}) {
      if (a == &odometry_arrivals && !odometry_in) continue;
      streams += fmt::format("{}{} {}", streams.empty() ? "" : ", ", a->name,
                             a->last ? fmt::format("{:.2f} s", seconds(*a->last)) : std::string("never"));
    }
    return fmt::format("sensors silent (no message for {:.2f} s of wall time, limit {:.2f} s; {}): stopped",
                       seconds(*last_arrival), config.sensor_silence_timeout, streams);
  }

  /// Logs a change of the stop reason (empty: moving), once per kind of reason: the figures in
  /// parentheses ("lidar stale (0.40 s since ...)") change every cycle of the same stop.
  void note_stop_reason(const std::string& reason, const std::string& when) {
    if (stop_kind(reason) == stop_kind(last_stop_reason)) return;
    if (!reason.empty())
      spdlog::warn("node: {}: stopping: {}", when, reason);
    else if (last_stop_reason != "(start)")
      spdlog::info("node: {}: moving again", when);
    last_stop_reason = reason;
  }

  /// The wall-clock watchdog's stop: a zero twist and the state with the reason, no cycle (the
  /// sensor clock has nothing new to run the Pipeline on).
  void hold(NodeStats& stats, const std::string& reason) {
    ++stats.silence_stops;
    cmd_out.write(to_dds(Command{}));
    note_stop_reason(reason, "wall-clock watchdog");
    std::string state = stepaside::pipeline::state_text(pipeline.diagnostics().state, reason);
    std_msgs_msg_dds__String_ s{state.data()};
    state_out.write(s);
  }

  template <class F>
  void timed(F&& f) {
    const auto start = Clock::now();
    f();
    pipeline_ms += ms_since(start);
  }

  void push_frame(NodeStats& stats, PointFrame frame, std::size_t dropped) {
    const auto t = arrived(lidar_arrivals, frame.stamp, last_point_dt(frame));
    if (!t) return reject(stats, "LiDAR frame with a bad stamp", fmt::format("stamp {}", frame.stamp));
    frame.stamp = *t;
    stats.dropped_points += dropped;
    ++stats.lidar_frames;
    // The odometry starts with the first frame (the IMU before it only waits in a queue).
    if (initial_pose) timed([&] { pipeline.set_initial_pose(*std::exchange(initial_pose, std::nullopt), frame.stamp); });
    timed([&] { pipeline.push_points(frame); });
  }

  void take_all(NodeStats& stats) {
    if (cloud_in)
      cloud_in->take([&](const sensor_msgs_msg_dds__PointCloud2_& m) {
        try {
          std::size_t dropped = 0;
          PointFrame f = formats::ros2::from_point_cloud2(from_dds(m), &dropped);
          push_frame(stats, std::move(f), dropped);
        } catch (const formats::FormatError& e) {
          reject(stats, "PointCloud2 with a bad layout", e.what());
        }
      });
    if (livox_in)
      // The bytes, decoded in one pass: Cyclone's own deserialisation walks each of a frame's
      // ~20k CustomPoints field by field and frees them the same way (1 ms a frame).
      livox_in->take_cdr([&](std::string_view cdr) {
        try {
          std::size_t dropped = 0;
          PointFrame f = decode_livox_custom_msg(cdr, &dropped);
          push_frame(stats, std::move(f), dropped);
        } catch (const formats::FormatError& e) {
          reject(stats, "CustomMsg that does not decode", e.what());
        }
      });
    imu_in.take([&](const sensor_msgs_msg_dds__Imu_& m) {
      auto s = imu_from_dds(m, accel_scale);
      const auto t = s ? arrived(imu_arrivals, s->stamp) : std::nullopt;
      if (!t) return reject(stats, "Imu message", "non-finite reading or bad stamp");
      s->stamp = *t;
      ++stats.imu_samples;
      timed([&] { pipeline.push_imu(*s); });
    });
    if (odometry_in)
      odometry_in->take([&](const nav_msgs_msg_dds__Odometry_& m) {
        auto o = odometry_from_dds(m);
        const auto t = o ? arrived(odometry_arrivals, o->t) : std::nullopt;
        if (!t) return reject(stats, "Odometry message", "non-finite pose or twist, or bad stamp");
        o->t = *t;
        ++stats.odometry;
        timed([&] { pipeline.push_odometry(*o); });
      });
    goal_in.take([&](const geometry_msgs_msg_dds__PoseStamped_& m) {
      const std::string frame = m.header.frame_id ? m.header.frame_id : "";
      if (frame != config.map_frame)
        return reject(stats, "goal", fmt::format("frame '{}', expected '{}'", frame, config.map_frame));
      const auto g = goal_from_dds(m);
      if (!g) return reject(stats, "goal", "non-finite pose");
      ++stats.goals;
      // RViz and simulators may repeat a goal: only a new one restarts the task.
      if (goal && (goal->t - g->t).norm() < 1e-3 && std::abs(goal->yaw - g->yaw) < 1e-3) return;
      goal = *g;
      task_set = false;
    });
  }

  void cycle(NodeStats& stats, double t) {
    if (goal && !task_set) {
      spdlog::info("node: goal ({:.2f}, {:.2f}, {:.2f})", goal->x(), goal->y(), goal->yaw);
      timed([&] { pipeline.set_task(Task::go_to(*goal), t); });
      task_set = true;
    }
    Command cmd;
    timed([&] { cmd = pipeline.step(t); });
    ++stats.cycles;
    const pipeline::CycleDiagnostics& d = pipeline.diagnostics();
    if (!d.stop_reason.empty()) {
      ++stats.stopped_cycles;
      ++stats.stop_reasons[stop_kind(d.stop_reason)];
    }
    cmd_out.write(to_dds(cmd));
    note_stop_reason(d.stop_reason, fmt::format("t={:.2f} s", t));
    const double t_abs = t + *epoch;
    const Pose3 pose = Pose3::from_pose2(d.robot);
    odometry_out.write(to_dds_odometry(pose, d.command, t_abs, config.map_frame.c_str(), config.base_frame.c_str()));
    to_dds(d.tracks, t_abs, config.map_frame, markers);
    markers_out.write(markers.message);
    if (d.avoidance)
      avoidance_out.write(to_dds_pose(Pose3::from_pose2(Pose2(d.avoidance->point, 0.0)), t_abs,
                                      config.map_frame.c_str()));
    std::string state = stepaside::pipeline::state_text(d.state, d.stop_reason);
    std_msgs_msg_dds__String_ s{state.data()};
    state_out.write(s);
  }
};

Ros2Node::Ros2Node(const Ros2NodeConfig& config, const OccupancyGrid* known_map)
    : impl_(std::make_unique<Impl>(config, known_map)) {}

Ros2Node::~Ros2Node() = default;

const pipeline::Pipeline& Ros2Node::pipeline() const { return impl_->pipeline; }

void Ros2Node::spin_once(std::chrono::milliseconds max_wait) {
  Impl& n = *impl_;
  const auto until = std::min(n.next_tick, Clock::now() + max_wait);
  n.waitset.wait(std::max(Clock::duration::zero(), until - Clock::now()));
  const auto start = Clock::now();
  n.pipeline_ms = 0.0;
  n.take_all(stats_);
  const double period = 1.0 / n.config.control_rate;
  const auto wall = Clock::now();
  const bool tick = wall >= n.next_tick;
  if (tick) {
    const auto wall_period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    n.next_tick += wall_period;
    if (n.next_tick < wall) n.next_tick = wall + wall_period;  // overran: do not burst
  }
  std::optional<double> cycle_t;
  if (!n.last_arrival) {
    // Nothing received yet: hold still, say so once.
    if (tick) n.cmd_out.write(to_dds(Command{}));
    if (tick && n.logged.insert("waiting").second) spdlog::info("node: waiting for the first sensor message");
  } else if (const auto why = n.silence(wall)) {
    if (tick) n.hold(stats_, *why);
  } else if (n.config.clock == "sensor") {
    // A cycle per control period of sensor time, on the stamp that completes it: a slow but
    // steady stream slows the cycles instead of making the data look old. It waits up to
    // sync_timeout for the needed streams to cover the period (to within half of it). The
    // first is due at the first stamp, and so also waits for every needed stream: run on a
    // first LiDAR frame that came before its period's IMU, it started the odometry without
    // them, and the run took another course (Ros2NodeConfig::sync_timeout).
    if (!std::isfinite(n.next_cycle_t)) n.next_cycle_t = *n.newest_stamp;
    const bool due = *n.newest_stamp >= n.next_cycle_t - kCycleStampTolerance;
    if (due && (n.covered_to(n.next_cycle_t - 0.5 * period) ||
                *n.newest_stamp >= n.next_cycle_t + n.config.sync_timeout - kCycleStampTolerance)) {
      cycle_t = *n.newest_stamp;
      // On the grid of periods, unless the stamps jumped past it (the first cycle, a gap, a
      // wait for a stream that did not come): then from here.
      n.next_cycle_t = *n.newest_stamp - n.next_cycle_t < period - kCycleStampTolerance ? n.next_cycle_t + period
                                                                                       : *n.newest_stamp + period;
    }
  } else if (tick) {
    cycle_t = Impl::system_now() - *n.epoch;
  }
  if (cycle_t) {
    // Time never goes backwards for the Pipeline (the system clock may be stepped back).
    const double tc = std::max(*cycle_t, n.last_cycle_t + 1e-6);
    n.last_cycle_t = tc;
    n.cycle(stats_, tc);
  }
  n.overhead_ms += ms_since(start) - n.pipeline_ms;
  if (cycle_t) {
    // The last hour at 10 Hz is plenty for statistics; older entries go.
    if (stats_.overhead_ms.size() >= 36000) stats_.overhead_ms.erase(stats_.overhead_ms.begin(), stats_.overhead_ms.begin() + 18000);
    stats_.overhead_ms.push_back(n.overhead_ms);
    n.overhead_ms = 0.0;
  }
}

}  // namespace stepaside::ros2
