#pragma once
// `stepaside bench`: every scenario x controller x perception x seed of a suite, on a pool of
// threads, each run a full `run_scenario` (closed loop, metrics, optional report) against one
// counterfactual run per scenario and seed, shared by every controller. Writes DIR/results.csv,
// DIR/summary.md and DIR/index.html (bench_suite_report.hpp) and each run's summary.json and
// report.html under DIR/runs/<scenario>/<controller>-<perception>/seed<NNN>/.
//
// A run that throws (e.g. a perception mode the pipeline does not accept yet) is recorded as a
// failed run with its error; it never stops the bench.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "eval/suite.hpp"
#include "pipeline/diagnostics.hpp"
#include "pipeline/pipeline_config.hpp"

namespace stepaside::eval {

struct BenchOptions {
  std::filesystem::path out_dir;
  int seeds = 1;                             ///< runs seeds 1..seeds
  /// Controller names (eval::controller_names()); empty: every closed-loop one (all but waypoints).
  std::vector<std::string> controllers;
  /// Perception modes of the pipeline controllers; the others run once, with perception "none".
  std::vector<std::string> perceptions = {"truth"};
  std::vector<std::string> scenarios;        ///< only these (by name); empty: all
  int jobs = 2;                              ///< runs at the same time
  /// Settings of every pipeline controller's run (the perception mode is each run's own).
  pipeline::PipelineConfig pipeline;
  bool reports = true;                       ///< write each run's report.html
  bool progress = true;                      ///< progress bar on stderr
};

/// The controllers `stepaside bench` runs by default: every closed-loop controller.
std::vector<std::string> default_bench_controllers();

/// One closed-loop run of the bench.
struct BenchRun {
  std::string scenario, controller, perception;
  std::uint64_t seed = 1;
  std::filesystem::path dir;  ///< relative to the bench's out_dir
  bool ok = false;
  std::string error;          ///< why it failed, when !ok
  nlohmann::json metrics;     ///< summary.json's "metrics" (null when !ok)
  std::optional<pipeline::StageTimings> stage_median_ms, stage_p99_ms;  ///< pipeline controllers
  double real_time_factor = 0.0;
  double wall_s = 0.0;        ///< closed loop, counterfactual share and files
  bool report = false;        ///< dir/report.html exists
};

struct SkippedScenario {
  std::string name, reason;
};

struct BenchResult {
  std::vector<BenchRun> runs;  ///< in scenario, controller, perception, seed order
  std::vector<SkippedScenario> skipped;
  /// Counterfactual runs made: one per scenario and seed, however many controllers.
  int counterfactual_runs = 0;
  double wall_s = 0.0;
  std::filesystem::path results_csv, summary_md, index_html;
};

/// Runs the bench and writes its files. Throws std::invalid_argument for options that cannot
/// work (unknown controller or scenario name, no seeds, no jobs, an empty perception list).
BenchResult run_bench(const Suite& suite, const BenchOptions& options);

}  // namespace stepaside::eval
