#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "eval/prediction_eval.hpp"
#include "formats/yaml_config.hpp"
#include "prediction/predictor.hpp"

namespace stepaside::cli {

CLI::App& eval_command(CLI::App& app) {
  const auto found = app.get_subcommands([](const CLI::App* sub) { return sub->get_name() == "eval"; });
  if (!found.empty()) return *found.front();
  CLI::App* eval = app.add_subcommand("eval", "Measure one stage of the system on recorded or simulated data");
  eval->require_subcommand(1);
  return *eval;
}

namespace {

struct EvalPredictionArgs {
  std::filesystem::path data;
  double period = 0.0;
  std::filesystem::path out = "out/prediction";
  std::optional<std::filesystem::path> config;
  int observed = 8;
  int predicted = 12;
  bool no_calibration = false;
};

void run_eval_prediction(const EvalPredictionArgs& args) {
  eval::PredictionEvalOptions options;
  options.data = args.data;
  options.seconds_per_frame = args.period;
  options.out_dir = args.out;
  options.protocol = {args.observed, args.predicted};
  options.calibrate = !args.no_calibration;
  if (args.config) formats::read_config(formats::YamlNode::load_file(*args.config), options.prediction);
  const eval::PredictionEvalResult r = eval::run_prediction_eval(options);
  const auto& s = r.summary;
  std::vector<double> coverage, walking, slow;
  for (const auto& step : s["per_step"]) {
    coverage.push_back(step["coverage_95"].get<double>());
    if (!step["coverage_95_walking"].is_null()) walking.push_back(step["coverage_95_walking"].get<double>());
    if (!step["coverage_95_slow"].is_null()) slow.push_back(step["coverage_95_slow"].get<double>());
  }
  const auto range = [](const std::vector<double>& v) {
    return v.empty() ? std::string("-")
                     : fmt::format("{:.3f} .. {:.3f}", *std::min_element(v.begin(), v.end()),
                                   *std::max_element(v.begin(), v.end()));
  };
  fmt::print("{}: {} trajectories, {} observed + {} predicted steps of {:.3f} s\n", args.data.string(),
             s["trajectories"].get<std::size_t>(), args.observed, args.predicted, s["step_s"].get<double>());
  if (!s["noise_calibration"].is_null())
    fmt::print("  noise calibrated on the observed steps: process_noise {:.4f} m^2/s^3, measurement_noise {:.4f} m\n",
               s["noise_calibration"]["process_noise"].get<double>(),
               s["noise_calibration"]["measurement_noise"].get<double>());
  fmt::print("  EKF  ADE {:.3f} m  FDE {:.3f} m   coverage_95 {:.3f} (per step {})\n", s["ade_m"].get<double>(),
             s["fde_m"].get<double>(), s["coverage_95"].get<double>(), range(coverage));
  fmt::print("       per step: walking ({} trajectories) {}, slow {}\n", s["walking_trajectories"].get<std::size_t>(),
             range(walking), range(slow));
  fmt::print("  CV   ADE {:.3f} m  FDE {:.3f} m\n", s["cv"]["ade_m"].get<double>(), s["cv"]["fde_m"].get<double>());
  fmt::print("summary: {}\n", r.summary_path.string());
}

}  // namespace

void add_eval_prediction_command(CLI::App& app) {
  auto args = std::make_shared<EvalPredictionArgs>();
  CLI::App* cmd = eval_command(app).add_subcommand(
      "prediction",
      "Prediction EKF vs. constant velocity on recorded pedestrian trajectories (ETH/UCY); writes prediction.json");
  cmd->add_option("--data", args->data,
                  "Pedestrian file: obsmat.txt (8 columns) or frame/id/x/y (Social-GAN, Trajectron++)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--period", args->period,
                  "Seconds per unit of the file's frame numbers (not per row): 0.04 for Hotel, Zara and the "
                  "conventional ETH; ETH's true value is 0.4/6 = 0.0667 (biwi_eth.txt rows are 10 frames = "
                  "0.667 s apart)")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--config", args->config,
                  "YAML with prediction settings (velocity_deviation, heading_diffusion, motion: ...) to override; the calibration still replaces "
                  "motion.process_noise and motion.measurement_noise unless --no-calibration")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-calibration", args->no_calibration,
               "Run the configured process and measurement noise as they are, instead of calibrating them on the "
               "file's observed steps (method of moments, docs/prediction.md)");
  cmd->add_option("--observed", args->observed, "Observed steps per trajectory")->capture_default_str()->check(CLI::Range(2, 1000));
  cmd->add_option("--predicted", args->predicted, "Predicted steps per trajectory")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->callback([args] { run_eval_prediction(*args); });
}

}  // namespace stepaside::cli
