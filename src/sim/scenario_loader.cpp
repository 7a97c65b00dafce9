#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "formats/map_server.hpp"
#include "formats/pedestrian_trajectories.hpp"
#include "formats/yaml_config.hpp"
#include "sim/scenario.hpp"

namespace stepaside::sim {

using formats::YamlNode;

namespace {

double positive(const YamlNode& node) {
  const double v = node.as<double>();
  if (v <= 0.0) node.fail("must be positive");
  return v;
}

double non_negative(const YamlNode& node) {
  const double v = node.as<double>();
  if (!(v >= 0.0)) node.fail("must not be negative");
  return v;
}

Pose2 read_pose2(const YamlNode& node) {
  const auto items = node.elements();
  if (items.size() != 2 && items.size() != 3) node.fail("expected [x, y] or [x, y, yaw]");
  return {items[0].as<double>(), items[1].as<double>(), items.size() == 3 ? items[2].as<double>() : 0.0};
}

std::vector<Eigen::Vector2d> read_points(const YamlNode& node) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& e : node.elements()) out.push_back(e.as<Eigen::Vector2d>());
  return out;
}

template <class T>
std::vector<T> read_config_list(const YamlNode& node) {
  std::vector<T> out;
  for (const auto& e : node.elements()) {
    T item;
    formats::read_config(e, item);
    out.push_back(item);
  }
  return out;
}

void read_world(const YamlNode& node, WorldSpec& world) {
  node.expect_only({"map", "wall_height", "ceiling", "boxes", "cylinders"});
  if (auto map = node.find("map")) {
    world.map_file = map->resolve_path();
    if (!std::filesystem::exists(world.map_file))
      map->fail(fmt::format("map file '{}' does not exist", world.map_file.string()));
    world.map = formats::load_map(world.map_file);
  }
  if (auto h = node.find("wall_height")) world.wall_height = positive(*h);
  if (auto c = node.find("ceiling")) world.ceiling_height = positive(*c);
  if (auto boxes = node.find("boxes")) {
    world.boxes = read_config_list<Box>(*boxes);
    for (const auto& e : boxes->elements())
      if (auto size = e.find("size"); size && size->as<Eigen::Vector3d>().minCoeff() <= 0.0)
        size->fail("box sizes must be positive");
  }
  if (auto cylinders = node.find("cylinders")) {
    world.cylinders = read_config_list<Cylinder>(*cylinders);
    for (std::size_t i = 0; i < world.cylinders.size(); ++i)
      if (world.cylinders[i].radius <= 0.0 || world.cylinders[i].height <= 0.0)
        cylinders->elements()[i].fail("cylinder radius and height must be positive");
  }
}

void read_robot(const YamlNode& node, RobotSpec& robot) {
  node.expect_only({"start", "task", "path", "loop_path", "footprint", "limits", "gait"});
  robot.start = read_pose2(node["start"]);
  robot.task = Task::stay(robot.start);
  if (auto task = node.find("task")) {
    task->expect_only({"stay", "goal"});
    if (task->has("stay") == task->has("goal")) task->fail("give exactly one of 'stay: true' or 'goal: [x, y, yaw]'");
    if (auto stay = task->find("stay"); stay && !stay->as<bool>()) stay->fail("'stay' can only be true");
    if (auto goal = task->find("goal")) robot.task = Task::go_to(read_pose2(*goal));
  }
  if (auto path = node.find("path")) robot.path = read_points(*path);
  node.read("loop_path", robot.loop_path);
  if (auto fp = node.find("footprint")) {
    robot.footprint = fp->as<Eigen::Vector2d>();
    if (robot.footprint.minCoeff() <= 0.0) fp->fail("footprint length and width must be positive");
  }
  if (auto limits = node.find("limits")) formats::read_config(*limits, robot.limits);
  if (auto gait = node.find("gait")) formats::read_config(*gait, robot.gait);
  const BaseLimits& l = robot.limits;
  if (!(l.vx_min <= 0.0 && l.vx_max > 0.0 && l.vy_max >= 0.0 && l.wz_max > 0.0 && l.tau > 0.0 &&
        l.tau_accel > 0.0 && l.ax_max > 0.0 && l.ay_max > 0.0 && l.alpha_max > 0.0))
    node["limits"].fail("need vx_min <= 0 < vx_max, vy_max >= 0, and positive wz_max, accelerations and time constants");
  if (robot.gait.frequency <= 0.0 || robot.gait.fade_time <= 0.0 || robot.gait.impact_width <= 0.0)
    node["gait"].fail("frequency, fade_time and impact_width must be positive");
}

void read_lidar(const YamlNode& node, Mid360Config& lidar) {
  // `model` names the sensor; the MID360 is the one modelled so far.
  if (auto model = node.find("model"); model && model->as<std::string>() != "mid360")
    model->fail(fmt::format("unknown sensor model '{}' (supported: mid360)", model->as<std::string>()));
  formats::read_config(node, lidar, {"model"});
  if (lidar.frame_rate <= 0.0 || lidar.points_per_second <= 0.0) node.fail("rate and points_per_second must be positive");
  if (!(lidar.elevation_min_deg < lidar.elevation_max_deg)) node.fail("elevation_min_deg must be below elevation_max_deg");
  if (!(0.0 <= lidar.range_min && lidar.range_min < lidar.range_max)) node.fail("need 0 <= range_min < range_max");
  if (!(0.0 <= lidar.dropout_probability && lidar.dropout_probability < 1.0)) node.fail("dropout must be in [0, 1)");
  if (lidar.range_noise_sigma < 0.0 || lidar.angular_noise_sigma_deg < 0.0) node.fail("noise must be non-negative");
}

HumanSpec read_walker(const YamlNode& node, HumanSpec::Model model) {
  node.expect_only({"model", "start", "goal", "waypoints", "speed", "start_time", "height", "radius", "remain_at_goal"});
  HumanSpec h;
  h.model = model;
  h.start = node["start"].as<Eigen::Vector2d>();
  if (auto wps = node.find("waypoints")) h.waypoints = read_points(*wps);
  if (auto goal = node.find("goal")) h.waypoints.push_back(goal->as<Eigen::Vector2d>());
  if (h.waypoints.empty()) node.fail("a walker needs a 'goal' or 'waypoints'");
  if (auto s = node.find("speed")) h.speed = positive(*s);
  if (auto t = node.find("start_time")) {
    h.start_time = t->as<double>();
    if (h.start_time < 0.0) t->fail("must be >= 0");
  }
  if (auto hh = node.find("height")) {
    h.height = hh->as<double>();
    if (h.height < 1.0 || h.height > 2.2) hh->fail("a person between 1.0 and 2.2 m tall, please");
  }
  if (auto r = node.find("radius")) h.radius = positive(*r);
  node.read("remain_at_goal", h.remain_at_goal);
  return h;
}

// A recording's people appear where its camera first sees them and vanish where it last does.
// Around a robot that walks in and out of that view, they would appear next to it. So a person
// walking (>= 0.3 m/s over their first or last recorded second) at either end is extended by
// one straight sample at that velocity, `walk_in` seconds before the first and `walk_out`
// seconds after the last: they walk into and out of the recording from afar.
void extend_walk(std::vector<std::pair<Time, Eigen::Vector2d>>& samples, double walk_in, double walk_out) {
  constexpr double kVelocitySpan = 1.0, kMinWalkingSpeed = 0.3;
  // Mean velocity from sample `from` to the first sample at least kVelocitySpan away in time,
  // stepping by `dir` (+1 or -1; the other end if the track is shorter).
  const auto velocity = [&](std::ptrdiff_t from, std::ptrdiff_t dir) {
    const auto n = static_cast<std::ptrdiff_t>(samples.size());
    std::ptrdiff_t to = from + dir;
    while (to + dir >= 0 && to + dir < n && std::abs(samples[to].first - samples[from].first) < kVelocitySpan) to += dir;
    return Eigen::Vector2d((samples[to].second - samples[from].second) / (samples[to].first - samples[from].first));
  };
  const Eigen::Vector2d v_in = velocity(0, 1), v_out = velocity(static_cast<std::ptrdiff_t>(samples.size()) - 1, -1);
  if (walk_in > 0.0 && v_in.norm() >= kMinWalkingSpeed) {
    const auto [t, p] = samples.front();
    samples.insert(samples.begin(), {t - walk_in, p - walk_in * v_in});
  }
  if (walk_out > 0.0 && v_out.norm() >= kMinWalkingSpeed) {
    const auto [t, p] = samples.back();
    samples.emplace_back(t + walk_out, p + walk_out * v_out);
  }
}

// A replay entry expands into one HumanSpec per recorded person inside the time window.
void read_replay(const YamlNode& node, std::vector<HumanSpec>& humans) {
  node.expect_only(
      {"replay", "frame_period", "offset", "rotation", "time_offset", "window", "ids", "height", "walk_in", "walk_out"});
  const YamlNode file_node = node["replay"];
  const std::filesystem::path file = file_node.resolve_path();
  if (!std::filesystem::exists(file)) file_node.fail(fmt::format("replay file '{}' does not exist", file.string()));
  const double period = positive(node["frame_period"]);
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  node.read("offset", offset);
  double rotation = 0.0, time_offset = 0.0, height = 1.75;
  node.read("rotation", rotation);
  node.read("time_offset", time_offset);
  node.read("height", height);
  double walk_in = 0.0, walk_out = 0.0;
  if (auto w = node.find("walk_in")) walk_in = non_negative(*w);
  if (auto w = node.find("walk_out")) walk_out = non_negative(*w);
  Eigen::Vector2d window(0.0, std::numeric_limits<double>::infinity());
  if (auto w = node.find("window")) {
    window = w->as<Eigen::Vector2d>();
    if (!(window.x() < window.y())) w->fail("expected [start, end] with start < end, s");
  }
  std::set<int> ids;
  if (auto list = node.find("ids"))
    for (const auto& e : list->elements()) ids.insert(e.as<int>());

  const auto tracks = formats::read_pedestrian_tracks(file.string());
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(rotation).toRotationMatrix();
  for (const auto& track : tracks) {
    if (!ids.empty() && !ids.count(static_cast<int>(track.id))) continue;
    HumanSpec h;
    h.model = HumanSpec::Model::kReplay;
    h.height = height;
    for (const auto& s : track.points) {
      const double t_rec = static_cast<double>(s.frame) * period;
      if (t_rec < window.x() || t_rec > window.y()) continue;
      h.samples.emplace_back(t_rec - window.x() + time_offset, R * s.position + offset);
    }
    if (h.samples.size() < 2) continue;
    extend_walk(h.samples, walk_in, walk_out);
    h.start = h.samples.front().second;
    humans.push_back(std::move(h));
  }
}

Scenario read_scenario(const YamlNode& root, const std::filesystem::path& path) {
  if (!root.is_map()) root.fail("expected a scenario (a map with world, robot, ...)");
  root.expect_only({"name", "description", "duration", "seed", "controller", "world", "robot", "sensor",
                    "imu", "humans", "social_force", "waypoints", "sim"});
  Scenario sc;
  sc.file = path;
  sc.name = path.stem().string();
  root.read("name", sc.name);
  root.read("description", sc.description);
  root.read("controller", sc.controller);
  sc.duration = positive(root["duration"]);
  if (auto seed = root.find("seed")) {
    const int s = seed->as<int>();
    if (s < 0) seed->fail("must be >= 0");
    sc.seed = static_cast<std::uint64_t>(s);
  }
  if (auto world = root.find("world")) read_world(*world, sc.world);
  read_robot(root["robot"], sc.robot);
  if (auto sensor = root.find("sensor")) read_lidar(*sensor, sc.lidar);
  if (auto imu = root.find("imu")) {
    formats::read_config(*imu, sc.imu);
    if (sc.imu.rate <= 0.0 || sc.imu.gyro_range <= 0.0 || sc.imu.accel_range <= 0.0)
      imu->fail("rate and ranges must be positive");
  }
  if (auto sf = root.find("social_force")) formats::read_config(*sf, sc.social_force);
  if (auto wp = root.find("waypoints")) formats::read_config(*wp, sc.waypoints);
  if (auto s = root.find("sim")) {
    formats::read_config(*s, sc.sim);
    const double ratio = sc.sim.crowd_step / sc.sim.physics_step;
    if (sc.sim.physics_step <= 0.0 || ratio < 1.0 || std::abs(ratio - std::round(ratio)) > 1e-9)
      s->fail("physics_step must be positive and crowd_step a whole multiple of it");
  }
  if (auto humans = root.find("humans")) {
    for (const auto& h : humans->elements()) {
      if (!h.is_map()) h.fail("expected a person: {model: social_force, start: ..., goal: ...} or {replay: FILE, ...}");
      if (h.has("replay")) {
        read_replay(h, sc.humans);
        continue;
      }
      std::string model = "social_force";
      h.read("model", model);
      if (model == "social_force") sc.humans.push_back(read_walker(h, HumanSpec::Model::kSocialForce));
      else if (model == "scripted") sc.humans.push_back(read_walker(h, HumanSpec::Model::kScripted));
      else h["model"].fail(fmt::format("unknown model '{}' (expected social_force or scripted)", model));
    }
  }
  for (std::size_t i = 0; i < sc.humans.size(); ++i) sc.humans[i].id = static_cast<std::int32_t>(i + 1);
  return sc;
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& path) { return read_scenario(YamlNode::load_file(path), path); }

Scenario parse_scenario(const std::string& text, const std::filesystem::path& as_file) {
  return read_scenario(YamlNode::load_string(text, as_file.string(), as_file.parent_path()), as_file);
}

std::string scenario_defaults_yaml() {
  using formats::config_to_yaml;
  return "robot:\n  limits:\n" + config_to_yaml(BaseLimits{}, 4) + "  gait:\n" + config_to_yaml(GaitConfig{}, 4) +
         "sensor:\n  model: mid360\n" + config_to_yaml(Mid360Config{}, 2) + "imu:\n" + config_to_yaml(ImuConfig{}, 2) +
         "social_force:\n" + config_to_yaml(SocialForceConfig{}, 2) +
         "waypoints:\n" + config_to_yaml(WaypointsConfig{}, 2) + "sim:\n" + config_to_yaml(SimSettings{}, 2);
}

}  // namespace stepaside::sim
