// `stepaside node --config robot.yaml`: the Pipeline live on ROS 2 topics over Cyclone DDS
// (src/ros2/node.hpp, docs/ros2.md). Runs until SIGINT or SIGTERM (or --duration).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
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

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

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

  const ros2::NodeStats& s = node.stats();
  const double median = percentile(s.overhead_ms, 0.5), p99 = percentile(s.overhead_ms, 0.99);
  fmt::print("node: {} cycles, {} LiDAR frames ({} points dropped), {} IMU samples, {} odometry, {} goals, {} "
             "messages rejected\n",
             s.cycles, s.lidar_frames, s.dropped_points, s.imu_samples, s.odometry, s.goals, s.rejected);
  fmt::print("node: its own time per cycle (DDS, conversion, publishing; Pipeline excluded): median {:.3f} ms, "
             "p99 {:.3f} ms\n",
             median, p99);
  if (args.stats) {
    const nlohmann::json j = {{"cycles", s.cycles},
                              {"lidar_frames", s.lidar_frames},
                              {"imu_samples", s.imu_samples},
                              {"odometry", s.odometry},
                              {"goals", s.goals},
                              {"rejected", s.rejected},
                              {"dropped_points", s.dropped_points},
                              {"overhead_ms_median", median},
                              {"overhead_ms_p99", p99}};
    std::ofstream(*args.stats) << j.dump(2) << "\n";
  }
}

}  // namespace

void add_node_command(CLI::App& app) {
  auto args = std::make_shared<NodeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "node", "Run the Pipeline live on ROS 2 topics over DDS (LiDAR + IMU [+ odometry] in, /cmd_vel out)");
  cmd->add_option("--config", args->config, "Node configuration YAML (see config/robot.yaml, docs/ros2.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", args->duration, "Stop after this many seconds of wall time")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--domain", args->domain, "DDS domain id (overrides the config and ROS_DOMAIN_ID)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--stats", args->stats, "Write message counts and the node's own time per cycle to this JSON file");
  cmd->callback([args] { run_node(*args); });
}

}  // namespace stepaside::cli
