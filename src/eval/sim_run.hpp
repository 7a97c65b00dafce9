#pragma once
// `stepaside sim`: runs a scenario in closed loop with a controller, then the counterfactual run
// (the same scenario and seed without the robot), and writes summary.json and report.html.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eval/run_metrics.hpp"
#include "pipeline/diagnostics.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/pipeline_config.hpp"
#include "sim/controller.hpp"
#include "sim/scenario.hpp"

namespace stepaside::sim {
class Simulator;
}

namespace stepaside::eval {

/// Controllers that `--controller` accepts.
std::vector<std::string> controller_names();
/// Builds a controller by name for a scenario; throws std::invalid_argument for an unknown name.
/// The pipeline controllers start from `pipeline` (e.g. its `perception` mode) with the strategy
/// the name says.
std::unique_ptr<sim::Controller> make_controller(const std::string& name, const sim::Scenario& scenario,
                                                 const pipeline::PipelineConfig& pipeline = {});

/// The people of a scenario run without the robot (and without sensors). It depends only on
/// the scenario and its seed, so one such run serves every controller of a benchmark.
struct Counterfactual {
  std::vector<sim::PersonState> final_states;
  std::vector<TraceSample> trace;  ///< one sample per control period, from t = 0
};
Counterfactual run_counterfactual(const sim::Scenario& scenario);

struct RunOptions {
  std::string controller = "passive";
  std::filesystem::path out_dir;                   ///< summary.json and report.html go here
  std::optional<std::filesystem::path> record_dir; ///< also write the sensor stream here
  bool counterfactual = true;                      ///< also run without the robot
  /// That run done beforehand for this scenario and seed (run_counterfactual); when set it is
  /// used instead of running it again (only with `counterfactual`).
  std::shared_ptr<const Counterfactual> precomputed_counterfactual;
  /// Configuration of the pipeline controllers (make_controller sets the strategy).
  pipeline::PipelineConfig pipeline;
  bool report = true;                              ///< write report.html (summary.json always)
  bool progress = true;                            ///< progress bar on stderr
  /// Called after every control period of the closed-loop run (e.g. to log it as MCAP), with
  /// the controller's Pipeline after its cycle on that period's data (null for the others).
  std::function<void(const sim::Simulator&, const sim::SensorData&, const pipeline::Pipeline*)> on_period;
};

struct RunResult {
  nlohmann::json summary;  ///< what summary.json holds
  std::filesystem::path summary_path, report_path;  ///< report_path is empty without `report`
  double real_time_factor = 0.0;  ///< simulated seconds per wall-clock second (closed-loop run)
  /// Pipeline controllers: the median and 99th percentile over the run's cycles of each stage's
  /// wall-clock time, ms (not in summary.json, which stays identical for a seed).
  std::optional<pipeline::StageTimings> stage_median_ms, stage_p99_ms;
};

RunResult run_scenario(const sim::Scenario& scenario, const RunOptions& options);

}  // namespace stepaside::eval
