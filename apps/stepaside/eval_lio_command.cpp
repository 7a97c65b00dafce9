#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "eval/lio_eval.hpp"
#include "formats/yaml_config.hpp"
#include "lio/make_odometry.hpp"
#include "sim/scenario.hpp"

namespace stepaside::cli {
namespace {

struct EvalLioArgs {
  std::filesystem::path scenario;
  std::string odometry = "pointwise";
  std::filesystem::path out = "out/lio";
  std::optional<std::filesystem::path> config;
  std::optional<double> duration;
  std::optional<std::uint64_t> seed;
  std::string prior_map;
  bool quiet = false;
};

void run_eval_lio(const EvalLioArgs& args) {
  sim::Scenario sc = sim::load_scenario(args.scenario);
  if (args.duration) sc.duration = *args.duration;
  if (args.seed) sc.seed = *args.seed;
  eval::LioEvalOptions options;
  if (args.config) formats::read_config(formats::YamlNode::load_file(*args.config), options.config);
  options.config.odometry = args.odometry;
  options.out_dir = args.out;
  options.prior_map = args.prior_map;
  options.progress = !args.quiet;
  const eval::LioEvalResult r = eval::run_lio_eval(sc, options);
  const auto& s = r.summary;
  const auto num = [&](const char* key) {
    return s[key].is_null() ? std::string("n/a") : fmt::format("{:.4f}", s[key].get<double>());
  };
  fmt::print("{} {}: {} frames, {} divergences\n", args.odometry, sc.name, s["frames"].get<std::size_t>(),
             s["divergences"].get<int>());
  fmt::print("  ATE RMSE {} m, max {} m, RPE {} m / {} deg per 10 m, deskew {} m\n", num("ate_rmse_m"),
             num("max_error_m"), num("rpe_trans_m_per_10m"), num("rpe_rot_deg_per_10m"), num("deskew_error_m"));
  fmt::print("  {} ms per frame (median), {} ms (p99), odometry output {} Hz\n", num("ms_per_frame_median"),
             num("ms_per_frame_p99"), num("output_rate_hz"));
  fmt::print("summary: {}\nreport: {}\n", r.summary_path.string(), r.report_path.string());
}

}  // namespace

void add_eval_lio_command(CLI::App& app) {
  auto args = std::make_shared<EvalLioArgs>();
  CLI::App* cmd = eval_command(app).add_subcommand(
      "lio", "LiDAR-inertial odometry on a scenario simulated live, against ground truth; writes lio.json and report.html");
  cmd->add_option("scenario", args->scenario, "Scenario YAML (see docs/scenarios.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--odometry", args->odometry, "pointwise (Point-LIO style) or frame (the frame-based baseline)")
      ->capture_default_str()
      ->check(CLI::IsMember(lio::odometry_names()));
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--config", args->config, "YAML with LIO settings to override (see docs/lio.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", args->duration, "Simulate this many seconds instead of the scenario's")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "Override the scenario's seed")->check(CLI::NonNegativeNumber);
  cmd->add_option("--prior-map", args->prior_map,
                  "Seed the odometry's map first: 'known' (the scenario's world) or a PCD file (map frame) (default: none, the map starts empty)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar");
  cmd->callback([args] { run_eval_lio(*args); });
}

}  // namespace stepaside::cli
