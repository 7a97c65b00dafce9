#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "core/cpu_time.hpp"
#include "eval/run_mcap.hpp"
#include "eval/run_report.hpp"
#include "eval/sim_run.hpp"
#include "formats/yaml_config.hpp"
#include "pipeline/perception_front_end.hpp"
#include "pipeline/pipeline_config.hpp"
#include "ros2/dds_sim.hpp"
#include "ros2/node_config.hpp"
#include "sim/scenario.hpp"

namespace stepaside::cli {

namespace {

// A message the log could not stamp is left out of it; say so rather than lose it silently.
void print_mcap_dropped(const eval::RunMcapWriter& mcap) {
  if (mcap.dropped() > 0)
    fmt::print("  MCAP log: {} messages left out (their time was not finite or negative)\n", mcap.dropped());
}

struct SimArgs {
  std::filesystem::path scenario;
  std::filesystem::path out = "out/sim";
  std::optional<int> seed;
  std::optional<double> duration;
  std::optional<std::string> controller;
  std::optional<std::filesystem::path> config;
  std::optional<std::string> perception;
  std::optional<std::filesystem::path> record;
  bool no_counterfactual = false;
  bool no_mcap = false;
  bool quiet = false;
  bool dds = false;
  ros2::DdsSimConfig dds_config;
  std::optional<int> domain;
};

// --dds: the robot's sensors and /cmd_vel on ROS 2 topics; someone else drives (stepaside node).
// The report and run.mcap are the in-process run's without the pipeline's layers: the truth,
// the LiDAR with its labels, clearances and collisions (the controller is another process).
void run_dds(const SimArgs& args, const sim::Scenario& sc) {
  ros2::DdsSimConfig c = args.dds_config;
  if (args.domain) c.domain_id = *args.domain;
  std::optional<eval::RunReportBuilder> report;
  std::optional<eval::RunMcapWriter> mcap;
  if (!args.no_mcap) mcap.emplace(args.out / "run.mcap");
  const auto on_period = [&](const sim::Simulator& s, const sim::SensorData& d) {
    if (!report) report.emplace(sc, s.world(), "dds", s.T_base_lidar());
    report->add(d, s.person_clearances());
    if (mcap) mcap->add(s, d);
  };
  const nlohmann::json s = ros2::run_dds_sim(sc, c, args.out, on_period);
  if (mcap) mcap->close();
  const std::filesystem::path report_path = args.out / "report.html";
  if (report) report->write(report_path, s);
  fmt::print("scenario {} (seed {}) over DDS, {}: {:.1f} s simulated in {:.1f} s\n", sc.name, sc.seed,
             s["pacing"].get<std::string>(), s["duration_s"].get<double>(), s["wall_time_s"].get<double>());
  fmt::print("  commands received: {}   collisions: {}   goal reached: {}\n", s["commands_received"].get<std::size_t>(),
             s["collisions"].get<std::size_t>(),
             s["goal_reached"].get<bool>() ? fmt::format("yes, at {:.1f} s", s["time_to_goal_s"].get<double>()) : "no");
  if (mcap) {
    fmt::print("  MCAP log (Foxglove): {}\n", (args.out / "run.mcap").string());
    print_mcap_dropped(*mcap);
  }
  fmt::print("  summary: {}\n", (args.out / "summary.json").string());
  if (report) fmt::print("report: {}\n", std::filesystem::absolute(report_path).string());
}

void run_sim(const SimArgs& args) {
  sim::Scenario sc = sim::load_scenario(args.scenario);
  if (args.seed) sc.seed = static_cast<std::uint64_t>(*args.seed);
  if (args.duration) sc.duration = *args.duration;
  if (args.dds) return run_dds(args, sc);
  eval::RunOptions options;
  options.controller = args.controller.value_or(sc.controller);
  if (args.config) formats::read_config(formats::YamlNode::load_file(*args.config), options.pipeline);
  if (args.perception) options.pipeline.perception = *args.perception;
  options.out_dir = args.out;
  options.record_dir = args.record;
  options.counterfactual = !args.no_counterfactual;
  options.progress = !args.quiet;
  std::optional<eval::RunMcapWriter> mcap;
  if (!args.no_mcap) {
    mcap.emplace(args.out / "run.mcap");
    options.on_period = [&mcap](const sim::Simulator& s, const sim::SensorData& d, const pipeline::Pipeline* p) {
      mcap->add(s, d, p);
    };
  }
  const double cpu_start = thread_cpu_seconds();
  const eval::RunResult r = eval::run_scenario(sc, options);
  if (mcap) mcap->close();
  const double cpu_total = thread_cpu_seconds() - cpu_start;
  const auto& s = r.summary;
  fmt::print("scenario {} (seed {}, controller {}, {:.1f} s simulated at {:.1f}x real time)\n", sc.name, sc.seed,
             s["controller"].get<std::string>(), sc.duration, r.real_time_factor);
  const nlohmann::json wall = s.contains("metrics") ? s["metrics"].value("min_static_clearance_m", nlohmann::json())
                                                    : nlohmann::json();
  fmt::print("  collisions: {}   min. clearance to a person: {}, to a wall: {}\n", s["collisions"].get<int>(),
             s["min_person_clearance_m"].is_null() ? std::string("no person met")
                                                   : fmt::format("{:.2f} m", s["min_person_clearance_m"].get<double>()),
             wall.is_number() ? fmt::format("{:.2f} m", wall.get<double>()) : std::string("no walls"));
  if (const auto m = s.find("metrics"); m != s.end() && m->contains("success") && m->at("success").is_boolean()) {
    const nlohmann::json& metrics = *m;
    const bool go_to = metrics.value("task", std::string()) == "go_to";
    std::string task = metrics["success"].get<bool>() ? (go_to ? "goal reached" : "home pose held or regained")
                                                      : (go_to ? "goal not reached" : "home pose not regained");
    if (go_to && metrics.contains("time_to_goal_s") && metrics["time_to_goal_s"].is_number())
      task += fmt::format(" at {:.1f} s", metrics["time_to_goal_s"].get<double>());
    fmt::print("  task: {}   avoid-resume cycles: {}\n", task, metrics.value("avoidance_episodes", 0));
  }
  if (args.record) fmt::print("  sensor recording: {}\n", args.record->string());
  if (mcap) {
    // What the log costs the run (simulation, controller, counterfactual, report: this thread),
    // and what its chunk thread spends beside it.
    const double rest = cpu_total - mcap->cpu_seconds();
    fmt::print("  MCAP log (Foxglove): {} ({:.0f} MB; {:.2f} s CPU in the loop = {:.1f} % of the run's {:.2f} s, "
               "{:.2f} s on its chunk thread)\n",
               (args.out / "run.mcap").string(), static_cast<double>(mcap->bytes()) / 1e6, mcap->cpu_seconds(),
               100.0 * mcap->cpu_seconds() / std::max(rest, 1e-9), rest, mcap->background_cpu_seconds());
    print_mcap_dropped(*mcap);
  }
  fmt::print("  summary: {}\n", r.summary_path.string());
  fmt::print("report: {}\n", std::filesystem::absolute(r.report_path).string());
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* sim = app.add_subcommand("sim", "Run a scenario in the simulator; write summary.json, report.html and run.mcap");
  sim->add_option("scenario", args->scenario, "Scenario YAML (see docs/scenarios.md)")->required()->check(CLI::ExistingFile);
  sim->add_option("--out", args->out, "Output directory")->capture_default_str();
  sim->add_option("--seed", args->seed, "Override the scenario's seed")->check(CLI::NonNegativeNumber);
  sim->add_option("--duration", args->duration, "Override the scenario's duration, s")->check(CLI::PositiveNumber);
  sim->add_option("--controller", args->controller,
                  "Who drives the robot (default: the scenario's `controller`, else passive)")
      ->check(CLI::IsMember(eval::controller_names()));
  sim->add_option("--config", args->config,
                  "Pipeline settings for the proactive, conventional and orca controllers (YAML, any subset of "
                  "the `pipeline:` keys of config/robot.yaml; every key is documented in "
                  "src/pipeline/pipeline_config.hpp)")
      ->check(CLI::ExistingFile);
  sim->add_option("--perception", args->perception,
                  "Where the pipeline controllers get people and the pose: truth (ground truth) or full (LiDAR "
                  "and IMU only); overrides --config (default: the --config's, else truth)")
      ->check(CLI::IsMember(pipeline::perception_names()));
  sim->add_option("--record", args->record,
                  "Also write the sensor stream (LiDAR with per-point time and labels, IMU, true poses, people) "
                  "to this directory (docs/recording.md)");
  sim->add_flag("--no-counterfactual", args->no_counterfactual,
                "Skip the run without the robot (people's extra travel time is then not reported)");
  sim->add_flag("--no-mcap", args->no_mcap, "Do not write run.mcap (the run as MCAP for Foxglove, docs/mcap.md)");
  sim->add_flag("-q,--quiet", args->quiet, "No progress bar");
  sim->add_flag("--dds", args->dds,
                "Publish the LiDAR and IMU on ROS 2 topics over DDS and take /cmd_vel as the controller "
                "(run `stepaside node` or any ROS 2 controller beside it; docs/ros2.md). The report and "
                "run.mcap then hold the truth and the LiDAR, not the controller's layers");
  auto& d = args->dds_config;
  sim->add_option("--lidar-format", d.lidar_format, "With --dds: pointcloud2 (per-point time) or livox_custom")
      ->check(CLI::IsMember({"pointcloud2", "livox_custom"}))
      ->capture_default_str();
  sim->add_flag("--publish-odometry", d.publish_odometry,
                "With --dds: also publish the true base odometry (nav_msgs/Odometry on /ground_truth/odom)");
  sim->add_flag("--lockstep", d.lockstep, "With --dds: wait for a command after each period instead of real time");
  sim->add_option("--rate", d.rate, "With --dds: real-time factor")->check(CLI::Range(0.01, 100.0))->capture_default_str();
  sim->add_option("--domain", args->domain, "With --dds: DDS domain id (default ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  sim->add_flag("--stop-at-goal", d.stop_at_goal, "With --dds: end the run when the robot reaches its goal");
  sim->callback([args] { run_sim(*args); });
}

void add_defaults_command(CLI::App& app) {
  struct DefaultsArgs {
    bool pipeline = false, node = false;
  };
  auto args = std::make_shared<DefaultsArgs>();
  CLI::App* defaults = app.add_subcommand(
      "defaults", "Print every tunable setting with its default value and documentation, as YAML to start a file from");
  defaults->add_flag("--pipeline", args->pipeline,
                     "The Pipeline's settings instead of the scenario's: a `--config` file of sim and bench, and "
                     "the `pipeline:` map of the node's and replay's");
  defaults->add_flag("--node", args->node,
                     "The ROS 2 node's settings, the Pipeline's under `pipeline:` (a `node --config` file, as "
                     "config/robot.yaml)")
      ->excludes("--pipeline");
  defaults->callback([args] {
    if (args->node) fmt::print("{}", formats::config_to_yaml(ros2::Ros2NodeConfig{}));
    else if (args->pipeline) fmt::print("{}", formats::config_to_yaml(pipeline::PipelineConfig{}));
    else fmt::print("{}", sim::scenario_defaults_yaml());
  });
}

}  // namespace stepaside::cli
