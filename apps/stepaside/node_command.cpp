// `stepaside node --config robot.yaml`: the Pipeline live on ROS 2 topics over Cyclone DDS
// (src/ros2/node.hpp, docs/ros2.md). Runs until SIGINT or SIGTERM (or --duration).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "formats/map_server.hpp"
#include "formats/yaml_config.hpp"
#include "ros2/node.hpp"

namespace stepaside::cli {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop = true; }

struct NodeArgs {
  std::filesystem::path config;
  std::optional<double> duration;
  std::optional<int> domain;
  std::optional<std::filesystem::path> stats;
};

void run_node(const NodeArgs& args) {
  ros2::Ros2NodeConfig config;
  const formats::YamlNode yaml = formats::YamlNode::load_file(args.config);
  formats::read_config(yaml, config);
  if (args.domain) config.domain_id = *args.domain;
  std::optional<OccupancyGrid> map;
  if (!config.map.empty()) {
    std::filesystem::path p = config.map;
    if (p.is_relative()) p = args.config.parent_path() / p;
    map = formats::load_map(p);
  }
  ros2::Ros2Node node(config, map ? &*map : nullptr);
  spdlog::info("node: running (lidar {} as {}, imu {}, cmd_vel {}); Ctrl-C stops", config.lidar_topic,
               config.lidar_format, config.imu_topic, config.cmd_vel_topic);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto start = std::chrono::steady_clock::now();
  while (!g_stop) {
    node.spin_once(std::chrono::milliseconds(50));
    if (args.duration &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= *args.duration)
      break;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  // The counters and what the robot did go to stdout whether it ended on a signal or --duration.
  fmt::print("{}", ros2::describe(node.stats()));
  nlohmann::json transitions = nlohmann::json::array();
  for (const behavior::Transition& tr : node.pipeline().behavior().transitions()) {
    fmt::print("node: behaviour at t={:.2f} s: {} -> {} ({})\n", tr.t, behavior::to_string(tr.from),
               behavior::to_string(tr.to), tr.reason);
    transitions.push_back({{"t", tr.t}, {"from", behavior::to_string(tr.from)}, {"to", behavior::to_string(tr.to)},
                           {"reason", tr.reason}});
  }
  if (args.stats) {
    nlohmann::json j = ros2::to_json(node.stats());
    j["behaviour_transitions"] = transitions;
    std::ofstream(*args.stats) << j.dump(2) << "\n";
  }
}

}  // namespace

void add_node_command(CLI::App& app) {
  auto args = std::make_shared<NodeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "node", "Run the Pipeline live on ROS 2 topics over DDS (LiDAR + IMU [+ odometry] in, /cmd_vel out)");
  cmd->footer(
      "In: the LiDAR (PointCloud2 or Livox CustomMsg), the IMU, optionally odometry, goals on /goal_pose. Out: "
      "/cmd_vel, the pose used, the tracks as markers, the avoidance point, the behaviour state. A sensor stale "
      "against the others, or silence on the wall clock, stops the robot with a zero twist and says why. On exit "
      "it prints its counters: messages, cycles stopped by the Pipeline (by reason), control periods held by the "
      "wall-clock watchdog, its own time per cycle, and each behaviour transition with its reason.");
  cmd->add_option("--config", args->config, "Node configuration YAML (sample: config/robot.yaml; every key with its default: src/ros2/node_config.hpp, explained in docs/ros2.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", args->duration,
                  "Stop after this many seconds of wall time (default: run until Ctrl-C or SIGTERM)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--domain", args->domain, "DDS domain id (overrides the config's domain_id and ROS_DOMAIN_ID)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--stats", args->stats,
                  "Also write the exit counters (messages, Pipeline stops by reason, wall-clock watchdog stops, "
                  "the node's own time per cycle) and the behaviour transitions to this JSON file");
  cmd->callback([args] { run_node(*args); });
}

}  // namespace stepaside::cli
