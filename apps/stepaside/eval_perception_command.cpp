#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "eval/perception_eval.hpp"
#include "formats/yaml_config.hpp"
#include "sim/scenario.hpp"

namespace stepaside::cli {

namespace {

struct EvalPerceptionArgs {
  std::optional<std::filesystem::path> scenario;
  std::string pose_source = "truth";
  std::optional<std::filesystem::path> kitti, poses, config;
  std::filesystem::path out = "out/perception";
  std::optional<double> duration;
};

std::string figure(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = j.at(key);
  return v.is_null() ? "-" : v.is_number_float() ? fmt::format("{:.3f}", v.get<double>()) : v.dump();
}

void run_eval_perception(const EvalPerceptionArgs& args) {
  perception::PerceptionConfig config;
  if (args.config) formats::read_config(formats::YamlNode::load_file(*args.config), config);
  if (args.kitti) {
    if (!args.poses) throw CLI::ValidationError("--kitti", "needs --poses FILE");
    const auto scans = perception::read_kitti_sequence(*args.kitti, *args.poses);
    const eval::PerceptionEvalResult r = eval::run_kitti_perception_eval(scans, args.out, config);
    fmt::print("{}: {} scans, {} confirmed (all false: static scene)\n", args.kitti->string(), scans.size(),
               r.details["confirmed_tracks"].dump());
    for (const char* key : {"false_tracks_per_min", "dynamic_points_per_scan", "ms_per_frame_median", "ms_per_frame_p99"})
      fmt::print("  {:<26} {}\n", key, figure(r.summary, key));
    fmt::print("summary: {}\n", r.summary_path.string());
    return;
  }
  if (!args.scenario) throw CLI::ValidationError("SCENARIO", "give a scenario file, or --kitti DIR --poses FILE");
  sim::Scenario sc = sim::load_scenario(*args.scenario);
  if (args.duration) sc.duration = *args.duration;
  const eval::PerceptionEvalResult r = eval::run_perception_eval(sc, args.pose_source, args.out, config);
  fmt::print("{} ({} s, poses: {}):\n", sc.name, sc.duration, args.pose_source);
  for (const auto& [key, value] : r.summary.items()) fmt::print("  {:<26} {}\n", key, figure(r.summary, key.c_str()));
  fmt::print("  points tp/fp/fn {}; confirmed tracks {}, false {}\n", r.details["points"].dump(),
             r.details["confirmed_tracks"].dump(), r.details["false_tracks"].dump());
  fmt::print("  velocity rmse over {} walking pairs (above); over all {} pairs {}\n",
             r.details["velocity_pairs_walking"].dump(), r.details["velocity_pairs_all"].dump(),
             figure(r.details, "velocity_rmse_all_mps"));
  fmt::print("summary: {}\nreport: {}\n", r.summary_path.string(), r.report_path.string());
}

}  // namespace

void add_eval_perception_command(CLI::App& app) {
  auto args = std::make_shared<EvalPerceptionArgs>();
  CLI::App* cmd = eval_command(app).add_subcommand(
      "perception",
      "Dynamic object detection and tracking against the simulator's labels (perception.json, report.html), "
      "or over a real static scan sequence (--kitti)");
  cmd->add_option("scenario", args->scenario, "Scenario YAML (see docs/scenarios.md); required unless --kitti")->check(CLI::ExistingFile);
  cmd->add_option("--pose-source", args->pose_source,
                  "LiDAR poses: truth (upper bound), pointwise (PointwiseLio), frame (FrameLio)")
      ->capture_default_str()
      ->check(CLI::IsMember(eval::pose_source_names()));
  cmd->add_option("--kitti", args->kitti, "Folder of KITTI velodyne .bin scans (10 Hz) instead of a scenario")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--poses", args->poses, "With --kitti (required there): KITTI-format pose file, one 3x4 matrix per scan")->check(CLI::ExistingFile);
  cmd->add_option("--config", args->config, "YAML with perception settings (detection, tracking) to override")
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", args->duration, "Override the scenario's duration, s")->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->callback([args] { run_eval_perception(*args); });
}

}  // namespace stepaside::cli
