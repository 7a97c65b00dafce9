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

#include "sim/controller.hpp"
#include "sim/scenario.hpp"

namespace stepaside::sim {
class Simulator;
}

namespace stepaside::eval {

/// Controllers that `--controller` accepts.
std::vector<std::string> controller_names();
/// Builds a controller by name for a scenario; throws std::invalid_argument for an unknown name.
std::unique_ptr<sim::Controller> make_controller(const std::string& name, const sim::Scenario& scenario);

struct RunOptions {
  std::string controller = "passive";
  std::filesystem::path out_dir;                   ///< summary.json and report.html go here
  std::optional<std::filesystem::path> record_dir; ///< also write the sensor stream here
  bool counterfactual = true;                      ///< also run without the robot
  bool progress = true;                            ///< progress bar on stderr
  /// Called after every control period of the closed-loop run (e.g. to log it as MCAP).
  std::function<void(const sim::Simulator&, const sim::SensorData&)> on_period;
};

struct RunResult {
  nlohmann::json summary;  ///< what summary.json holds
  std::filesystem::path summary_path, report_path;
  double real_time_factor = 0.0;  ///< simulated seconds per wall-clock second (closed-loop run)
};

RunResult run_scenario(const sim::Scenario& scenario, const RunOptions& options);

}  // namespace stepaside::eval
