// `stepaside replay BAG.mcap --out DIR`: the Pipeline offline on a ROS 2 bag (src/ros2/bag_replay.hpp).
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "commands.hpp"
#include "eval/run_report.hpp"
#include "formats/yaml_config.hpp"
#include "pipeline/perception_front_end.hpp"
#include "ros2/bag_replay.hpp"

namespace stepaside::cli {

namespace {

struct ReplayArgs {
  std::filesystem::path bag;
  std::filesystem::path out = "out/replay";
  std::optional<std::filesystem::path> config;
  std::optional<std::string> lidar_topic, imu_topic, odometry_topic, perception;
  std::optional<bool> accel_in_g;
  std::vector<double> initial_pose, goal;
};

void run_replay(const ReplayArgs& args) {
  ros2::ReplayConfig c;
  if (args.config) formats::read_config(formats::YamlNode::load_file(*args.config), c);
  if (args.lidar_topic) c.lidar_topic = *args.lidar_topic;
  if (args.imu_topic) c.imu_topic = *args.imu_topic;
  if (args.odometry_topic) c.odometry_topic = *args.odometry_topic;
  if (args.perception) c.pipeline.perception = *args.perception;
  if (args.accel_in_g) c.imu_accel_in_g = *args.accel_in_g;
  if (!args.initial_pose.empty()) c.initial_pose = args.initial_pose;
  if (!args.goal.empty()) c.goal = args.goal;
  // The report draws what the Pipeline saw and decided; a bag has no ground truth and no map.
  sim::Scenario sc;
  sc.name = args.bag.stem().string();
  sc.description = fmt::format("replay of {}, {} perception, {}.", args.bag.filename().string(),
                               c.pipeline.perception, c.pipeline.strategy);
  if (c.initial_pose.size() == 4) sc.robot.start = Pose2(c.initial_pose[0], c.initial_pose[1], c.initial_pose[3]);
  if (c.goal.size() == 3) sc.robot.task = Task::go_to(Pose2(c.goal[0], c.goal[1], c.goal[2]));
  const sim::StaticWorld no_map;
  eval::RunReportBuilder report(sc, no_map, "replay", Pose3());
  double last_cycle = 0.0;
  const nlohmann::json s = ros2::replay_bag(args.bag, c, args.out, [&](const pipeline::Pipeline& p) {
    report.add_cycle(p);
    last_cycle = p.diagnostics().t;
  });
  report.set_duration(last_cycle);
  report.write(args.out / "report.html", s);
  fmt::print("replay {}: LiDAR {} ({} used, {} dropped), IMU {} ({} used, {} dropped), odometry {} ({} used, {} dropped)\n",
             args.bag.string(), s["topics"]["lidar"].get<std::string>(), s["lidar"]["used"].get<std::size_t>(),
             s["lidar"]["dropped"].get<std::size_t>(), s["topics"]["imu"].get<std::string>(),
             s["imu"]["used"].get<std::size_t>(), s["imu"]["dropped"].get<std::size_t>(),
             s["topics"]["odometry"].get<std::string>(), s["odometry"]["used"].get<std::size_t>(),
             s["odometry"]["dropped"].get<std::size_t>());
  fmt::print("  {} cycles ({} safety stops)\n", s["cycles"].get<std::size_t>(), s["stopped_cycles"].get<std::size_t>());
  if (!s["input_error"].get<std::string>().empty()) fmt::print("  input error: {}\n", s["input_error"].get<std::string>());
  fmt::print("  summary: {}\n  diagnostics: {}\n  MCAP log (Foxglove): {}\n", (args.out / "summary.json").string(),
             (args.out / "diagnostics.jsonl").string(), (args.out / "run.mcap").string());
  fmt::print("report: {}\n", std::filesystem::absolute(args.out / "report.html").string());
}

}  // namespace

void add_replay_command(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand("replay", "Run the Pipeline offline on a ROS 2 bag (MCAP); write report.html, summary.json, "
                                     "diagnostics.jsonl and a new run.mcap with the Pipeline's topics");
  cmd->add_option("bag", args->bag, "The bag (.mcap: CustomMsg or PointCloud2, Imu, optionally Odometry)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--config", args->config, "Replay configuration YAML (topics, goal, pipeline; docs/ros2.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--lidar-topic", args->lidar_topic, "LiDAR topic (default: detected by schema)");
  cmd->add_option("--imu-topic", args->imu_topic, "IMU topic (default: detected by schema)");
  cmd->add_option("--odometry-topic", args->odometry_topic, "External odometry topic (default: detected; none: not used)");
  cmd->add_option("--perception", args->perception,
                  "Pipeline perception mode: full (LiDAR and IMU) or truth (the pose from the bag's odometry, no "
                  "people); default: the --config's, else truth")
      ->check(CLI::IsMember(pipeline::perception_names()));
  cmd->add_option("--accel-in-g", args->accel_in_g,
                  "IMU acceleration is in g: true for the Livox driver, false for bags of `stepaside sim --dds`; "
                  "default: the --config's imu_accel_in_g, else true");
  cmd->add_option("--initial-pose", args->initial_pose,
                  "X Y Z YAW (m, rad): where the base stands at the bag's first LiDAR frame (full perception's odometry starts there)")
      ->expected(4);
  cmd->add_option("--goal", args->goal, "X Y YAW (m, rad): the goal to drive to (default: hold the start pose)")->expected(3);
  cmd->callback([args] { run_replay(*args); });
}

}  // namespace stepaside::cli
