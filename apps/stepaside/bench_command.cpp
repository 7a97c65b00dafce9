#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "eval/bench_acceptance.hpp"
#include "eval/bench_suite.hpp"
#include "eval/sim_run.hpp"
#include "eval/suite.hpp"
#include "formats/yaml_config.hpp"
#include "pipeline/perception_front_end.hpp"

namespace stepaside::cli {

namespace {

struct BenchArgs {
  std::filesystem::path suite = "scenarios/suite.yaml";
  std::filesystem::path out = "out/bench";
  int seeds = 1;
  std::vector<std::string> controllers;
  std::vector<std::string> perceptions = pipeline::perception_names();
  std::vector<std::string> scenarios;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool no_reports = false;
  bool quiet = false;
  std::optional<std::filesystem::path> config;
};

void run_bench_command(const BenchArgs& args) {
  const eval::Suite suite = eval::load_suite(args.suite);
  eval::BenchOptions options;
  options.out_dir = args.out;
  options.seeds = args.seeds;
  options.controllers = args.controllers;
  options.perceptions = args.perceptions;
  options.scenarios = args.scenarios;
  options.jobs = args.jobs;
  options.reports = !args.no_reports;
  options.progress = !args.quiet;
  if (args.config) formats::read_config(formats::YamlNode::load_file(*args.config), options.pipeline);
  for (const eval::SuiteScenario& s : suite.scenarios)
    if (!s.skip_reason.empty() &&
        (args.scenarios.empty() || std::find(args.scenarios.begin(), args.scenarios.end(), s.name) != args.scenarios.end()))
      fmt::print("skipping scenario {}: {}\n", s.name, s.skip_reason);
  const eval::BenchResult r = eval::run_bench(suite, options);

  int failed = 0;
  for (const eval::BenchRun& run : r.runs) failed += run.ok ? 0 : 1;
  fmt::print("{} runs ({} failed) and {} counterfactual runs in {:.0f} s ({:.1f} runs/min)\n", r.runs.size(), failed,
             r.counterfactual_runs, r.wall_s, r.wall_s > 0 ? 60.0 * static_cast<double>(r.runs.size()) / r.wall_s : 0.0);
  for (const eval::AcceptanceLine& l : eval::evaluate_acceptance(suite, r))
    fmt::print("  {:4}  {}: {}\n", eval::to_string(l.verdict), l.criterion, l.numbers);
  fmt::print("results: {}\nsummary: {}\nindex: {}\n", r.results_csv.string(), r.summary_md.string(),
             std::filesystem::absolute(r.index_html).string());
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Run every scenario x controller x perception x seed of a suite; write results.csv, summary.md, index.html");
  cmd->add_option("--suite", args->suite, "Suite YAML (scenarios/suite.yaml, see docs/benchmark.md)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", args->seeds, "Seeds 1..N per scenario (seed 1: the scenario as written)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--controllers", args->controllers,
                  fmt::format("Comma-separated controllers (default: {})",
                              fmt::join(eval::default_bench_controllers(), ",")))
      ->delimiter(',')
      ->check(CLI::IsMember(eval::controller_names()));
  cmd->add_option("--perception", args->perceptions,
                  "Perception modes of the pipeline controllers, comma-separated: truth, full or truth,full (other "
                  "controllers run once)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember(pipeline::perception_names()));
  cmd->add_option("--scenarios", args->scenarios, "Only these scenarios of the suite (comma-separated names)")
      ->delimiter(',');
  cmd->add_option("--config", args->config,
                  "Pipeline settings for every run of the proactive, conventional and orca controllers (YAML, "
                  "any subset of the `pipeline:` keys of config/robot.yaml); --perception still sets each run's mode")
      ->check(CLI::ExistingFile);
  cmd->add_option("--jobs", args->jobs, "Runs at the same time (default: one per core of this machine)")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_flag("--no-reports", args->no_reports, "Do not write each run's report.html (faster)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar");
  cmd->callback([args] { run_bench_command(*args); });
}

}  // namespace stepaside::cli
