#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "eval/run_mcap.hpp"
#include "eval/sim_run.hpp"
#include "sim/scenario.hpp"

namespace stepaside::cli {

namespace {

struct SimArgs {
  std::filesystem::path scenario;
  std::filesystem::path out = "out/sim";
  std::optional<int> seed;
  std::optional<double> duration;
  std::optional<std::string> controller;
  std::optional<std::filesystem::path> record;
  bool no_counterfactual = false;
  bool no_mcap = false;
  bool quiet = false;
};

void run_sim(const SimArgs& args) {
  sim::Scenario sc = sim::load_scenario(args.scenario);
  if (args.seed) sc.seed = static_cast<std::uint64_t>(*args.seed);
  if (args.duration) sc.duration = *args.duration;
  eval::RunOptions options;
  options.controller = args.controller.value_or(sc.controller);
  options.out_dir = args.out;
  options.record_dir = args.record;
  options.counterfactual = !args.no_counterfactual;
  options.progress = !args.quiet;
  std::optional<eval::RunMcapWriter> mcap;
  if (!args.no_mcap) {
    mcap.emplace(args.out / "run.mcap");
    options.on_period = [&mcap](const sim::Simulator& s, const sim::SensorData& d) { mcap->add(s, d); };
  }
  const eval::RunResult r = eval::run_scenario(sc, options);
  if (mcap) mcap->close();
  const auto& s = r.summary;
  fmt::print("scenario {} (seed {}, controller {}, {:.1f} s simulated at {:.1f}x real time)\n", sc.name, sc.seed,
             s["controller"].get<std::string>(), sc.duration, r.real_time_factor);
  fmt::print("  collisions: {}   min. clearance to a person: {}\n", s["collisions"].get<int>(),
             s["min_person_clearance_m"].is_null() ? std::string("no person met")
                                                   : fmt::format("{:.2f} m", s["min_person_clearance_m"].get<double>()));
  if (args.record) fmt::print("  sensor recording: {}\n", args.record->string());
  if (mcap) fmt::print("  MCAP log (Foxglove): {}\n", (args.out / "run.mcap").string());
  fmt::print("  summary: {}\n", r.summary_path.string());
  fmt::print("report: {}\n", std::filesystem::absolute(r.report_path).string());
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* sim = app.add_subcommand("sim", "Run a scenario in the simulator; write summary.json and report.html");
  sim->add_option("scenario", args->scenario, "Scenario YAML (see docs/scenarios.md)")->required()->check(CLI::ExistingFile);
  sim->add_option("--out", args->out, "Output directory")->capture_default_str();
  sim->add_option("--seed", args->seed, "Override the scenario's seed")->check(CLI::NonNegativeNumber);
  sim->add_option("--duration", args->duration, "Override the scenario's duration, s")->check(CLI::PositiveNumber);
  sim->add_option("--controller", args->controller,
                  fmt::format("Who drives the robot: {} (default: the scenario's `controller`, else passive)",
                              fmt::join(eval::controller_names(), ", ")))
      ->check(CLI::IsMember(eval::controller_names()));
  sim->add_option("--record", args->record,
                  "Also write the sensor stream (LiDAR with per-point time and labels, IMU, true poses) to this "
                  "directory (docs/recording.md)");
  sim->add_flag("--no-counterfactual", args->no_counterfactual,
                "Skip the run without the robot (people's extra travel time is then not reported)");
  sim->add_flag("--no-mcap", args->no_mcap, "Do not write run.mcap (the run as MCAP for Foxglove, docs/mcap.md)");
  sim->add_flag("-q,--quiet", args->quiet, "No progress bar");
  sim->callback([args] { run_sim(*args); });
}

void add_defaults_command(CLI::App& app) {
  CLI::App* defaults =
      app.add_subcommand("defaults", "Print every tunable scenario setting with its default value and unit, as YAML");
  defaults->callback([] { fmt::print("{}", sim::scenario_defaults_yaml()); });
}

}  // namespace stepaside::cli
