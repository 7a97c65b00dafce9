#include "eval/bench_suite.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "eval/bench_suite_report.hpp"
#include "eval/pipeline_controller.hpp"
#include "eval/progress.hpp"
#include "eval/sim_run.hpp"

namespace stepaside::eval {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Whether the perception mode changes what a controller does: true for the Pipeline's
// controllers. Probed on a one-goal open floor; a controller that cannot even be built there is
// treated as a pipeline one, so that its runs are made and fail with their own errors.
bool uses_perception(const std::string& controller) {
  sim::Scenario probe;
  probe.robot.task = Task::go_to(Pose2(1.0, 0.0, 0.0));
  try {
    const auto c = make_controller(controller, probe);
    return dynamic_cast<const PipelineController*>(c.get()) != nullptr;
  } catch (const std::exception&) {
    return true;
  }
}

// What every controller's run of one scenario and seed shares: the randomised scenario and the
// counterfactual run, made once by whichever run needs it first.
struct SeedGroup {
  const SuiteScenario* entry = nullptr;
  std::uint64_t seed = 1;
  std::once_flag once;
  sim::Scenario scenario;
  std::shared_ptr<const Counterfactual> counterfactual;
  std::string error;

  void prepare(std::atomic<int>& counterfactual_runs) {
    std::call_once(once, [&] {
      try {
        scenario = suite_scenario(*entry, seed);
        counterfactual = std::make_shared<const Counterfactual>(run_counterfactual(scenario));
        ++counterfactual_runs;
      } catch (const std::exception& e) {
        error = fmt::format("preparing the scenario: {}", e.what());
      }
    });
  }
};

void check_options(const Suite& suite, const BenchOptions& o) {
  if (o.seeds < 1) throw std::invalid_argument("--seeds must be at least 1");
  if (o.jobs < 1) throw std::invalid_argument("--jobs must be at least 1");
  if (o.out_dir.empty()) throw std::invalid_argument("an output directory is needed");
  if (o.perceptions.empty()) throw std::invalid_argument("--perception needs at least one mode");
  for (const std::string& p : o.perceptions)
    if (p.empty() || p == "none") throw std::invalid_argument(fmt::format("--perception: '{}' is not a mode", p));
  const auto names = controller_names();
  for (const std::string& c : o.controllers)
    if (std::find(names.begin(), names.end(), c) == names.end())
      throw std::invalid_argument(fmt::format("unknown controller '{}' (available: {})", c, fmt::join(names, ", ")));
  for (const std::string& s : o.scenarios)
    if (std::none_of(suite.scenarios.begin(), suite.scenarios.end(), [&](const SuiteScenario& e) { return e.name == s; }))
      throw std::invalid_argument(fmt::format("the suite {} has no scenario '{}'", suite.file.string(), s));
}

void write_error(const std::filesystem::path& dir, const std::string& error) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "error.txt") << error << "\n";
}

}  // namespace

std::vector<std::string> default_bench_controllers() {
  std::vector<std::string> names = controller_names();
  // `waypoints` walks its path blind to people: a recording tool, not a way to share space.
  names.erase(std::remove(names.begin(), names.end(), "waypoints"), names.end());
  return names;
}

BenchResult run_bench(const Suite& suite, const BenchOptions& options) {
  check_options(suite, options);
  const Clock::time_point start = Clock::now();
  const std::vector<std::string> controllers =
      options.controllers.empty() ? default_bench_controllers() : options.controllers;

  BenchResult result;
  std::vector<const SuiteScenario*> scenarios;
  for (const SuiteScenario& e : suite.scenarios) {
    if (!options.scenarios.empty() &&
        std::find(options.scenarios.begin(), options.scenarios.end(), e.name) == options.scenarios.end())
      continue;
    if (!e.skip_reason.empty()) result.skipped.push_back({e.name, e.skip_reason});
    else scenarios.push_back(&e);
  }

  // Runs in report order (scenario, controller, perception, seed); they execute seed group by
  // seed group, so that a group's counterfactual is made once and then shared.
  std::vector<std::unique_ptr<SeedGroup>> groups;
  std::vector<std::size_t> group_of;
  for (const SuiteScenario* e : scenarios)
    for (int s = 1; s <= options.seeds; ++s) {
      groups.push_back(std::make_unique<SeedGroup>());
      groups.back()->entry = e;
      groups.back()->seed = static_cast<std::uint64_t>(s);
    }
  std::vector<std::vector<std::string>> modes;  // per controller
  for (const std::string& c : controllers)
    modes.push_back(uses_perception(c) ? options.perceptions : std::vector<std::string>{"none"});
  for (std::size_t si = 0; si < scenarios.size(); ++si)
    for (std::size_t ci = 0; ci < controllers.size(); ++ci) {
      const std::string& c = controllers[ci];
      for (const std::string& p : modes[ci])
        for (int s = 1; s <= options.seeds; ++s) {
          BenchRun r;
          r.scenario = scenarios[si]->name;
          r.controller = c;
          r.perception = p;
          r.seed = static_cast<std::uint64_t>(s);
          r.dir = std::filesystem::path("runs") / r.scenario / fmt::format("{}-{}", c, p) / fmt::format("seed{:03d}", s);
          result.runs.push_back(std::move(r));
          group_of.push_back(si * static_cast<std::size_t>(options.seeds) + static_cast<std::size_t>(s - 1));
        }
    }
  std::vector<std::size_t> execution(result.runs.size());  // indices into result.runs
  for (std::size_t i = 0; i < execution.size(); ++i) execution[i] = i;
  std::stable_sort(execution.begin(), execution.end(),
                   [&](std::size_t a, std::size_t b) { return group_of[a] < group_of[b]; });

  std::atomic<std::size_t> next{0};
  std::atomic<int> counterfactual_runs{0};
  std::mutex progress_mutex;
  std::size_t done = 0;
  ProgressBar bar(fmt::format("bench {} runs", result.runs.size()), options.progress);

  const auto worker = [&] {
    for (std::size_t k = next++; k < execution.size(); k = next++) {
      BenchRun& run = result.runs[execution[k]];
      SeedGroup& group = *groups[group_of[execution[k]]];
      const Clock::time_point t0 = Clock::now();
      try {
        group.prepare(counterfactual_runs);
        if (!group.error.empty()) throw std::runtime_error(group.error);
        RunOptions ro;
        ro.controller = run.controller;
        ro.out_dir = options.out_dir / run.dir;
        ro.precomputed_counterfactual = group.counterfactual;
        ro.pipeline = options.pipeline;
        if (run.perception != "none") ro.pipeline.perception = run.perception;
        ro.report = options.reports;
        ro.progress = false;
        const RunResult rr = run_scenario(group.scenario, ro);
        run.ok = true;
        run.metrics = rr.summary.at("metrics");
        run.stage_median_ms = rr.stage_median_ms;
        run.stage_p99_ms = rr.stage_p99_ms;
        run.real_time_factor = rr.real_time_factor;
        run.report = !rr.report_path.empty();
      } catch (const std::exception& e) {
        run.ok = false;
        run.error = e.what();
        write_error(options.out_dir / run.dir, run.error);
      }
      run.wall_s = seconds_since(t0);
      const std::lock_guard lock(progress_mutex);
      ++done;
      bar.update(static_cast<double>(done) / static_cast<double>(execution.size()),
                 fmt::format("{}/{} {} {}-{} seed {}{}", done, execution.size(), run.scenario, run.controller,
                             run.perception, run.seed, run.ok ? "" : " FAILED"));
    }
  };
  std::vector<std::jthread> pool;
  const int threads = std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(1, execution.size())));
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  pool.clear();  // joins
  bar.finish();

  result.counterfactual_runs = counterfactual_runs.load();
  result.wall_s = seconds_since(start);
  std::filesystem::create_directories(options.out_dir);
  result.results_csv = options.out_dir / "results.csv";
  result.summary_md = options.out_dir / "summary.md";
  result.index_html = options.out_dir / "index.html";
  write_results_csv(result, result.results_csv);
  write_summary_md(suite, options, result, result.summary_md);
  write_index_html(suite, options, result, result.index_html);
  return result;
}

}  // namespace stepaside::eval
