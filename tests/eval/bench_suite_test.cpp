#include "eval/bench_suite.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "eval/bench_acceptance.hpp"
#include "eval/bench_suite_report.hpp"

namespace stepaside::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) out.push_back(line);
  return out;
}

// One short scenario: the robot stands in the hall, a person starts walking at it (3 s).
Suite tiny_suite(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path map = fs::path(STEPASIDE_SOURCE_DIR) / "scenarios/maps/hall.yaml";
  std::ofstream(dir / "tiny.yaml") << "duration: 3.0\nworld: {map: " << map.string() << "}\n"
                                   << "robot: {start: [0, 0, 0], task: {stay: true}}\n"
                                   << "humans:\n  - {start: [4.0, 0.1], goal: [-6.0, 0.1], speed: 1.3}\n";
  return parse_suite("scenarios:\n  - file: tiny.yaml\n    head_on: true\n    randomise: {person_offset: [0.3, 0.3]}\n",
                     dir / "suite.yaml");
}

TEST(BenchSuite, WritesEveryRunAndReportsAFailingRunInsteadOfStopping) {
  const fs::path dir = fs::temp_directory_path() / "stepaside_bench_test";
  fs::remove_all(dir);
  const Suite suite = tiny_suite(dir / "suite");
  BenchOptions o;
  o.out_dir = dir / "out";
  o.seeds = 2;
  // `waypoints` cannot drive a robot whose task is to stay: each of its runs throws.
  o.controllers = {"proactive", "waypoints"};
  o.perceptions = {"truth"};
  o.progress = false;
  const BenchResult r = run_bench(suite, o);

  ASSERT_EQ(r.runs.size(), 4u);  // proactive x 2 seeds, waypoints (no perception) x 2 seeds
  EXPECT_EQ(r.counterfactual_runs, 2) << "one counterfactual per seed, shared by both controllers";
  for (const BenchRun& run : r.runs) {
    if (run.controller == "proactive") {
      EXPECT_TRUE(run.ok) << run.error;
      EXPECT_EQ(run.perception, "truth");
      EXPECT_TRUE(run.stage_median_ms.has_value());
      EXPECT_TRUE(fs::exists(o.out_dir / run.dir / "summary.json"));
      EXPECT_TRUE(fs::exists(o.out_dir / run.dir / "report.html"));
    } else {
      EXPECT_FALSE(run.ok);
      EXPECT_EQ(run.perception, "none");
      EXPECT_THAT(run.error, HasSubstr("needs robot.path or a goal"));
      EXPECT_THAT(slurp(o.out_dir / run.dir / "error.txt"), HasSubstr("needs robot.path"));
    }
  }
  EXPECT_EQ(r.runs[0].dir.generic_string(), "runs/tiny/proactive-truth/seed001");

  const auto csv = lines_of(slurp(r.results_csv));
  ASSERT_EQ(csv.size(), 5u);
  const std::vector<std::string> cols = results_columns(r);
  EXPECT_EQ(csv[0], fmt::format("{}", fmt::join(cols, ",")));
  for (const char* c : {"scenario", "controller", "perception", "seed", "min_clearance_m", "mean_extra_travel_time_s",
                        "success", "avoidance_episodes", "total_ms_median", "planning_ms_median", "real_time_factor"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << c;
  EXPECT_THAT(csv[1], ::testing::StartsWith("tiny,proactive,truth,1,ok,,"));
  EXPECT_THAT(csv[3], ::testing::StartsWith("tiny,waypoints,none,1,failed,"));
  for (const std::string& row : csv) EXPECT_EQ(std::count(row.begin(), row.end(), ','), cols.size() - 1) << row;

  const std::string md = slurp(r.summary_md);
  EXPECT_THAT(md, HasSubstr("## Acceptance"));
  EXPECT_THAT(md, HasSubstr("proactive (truth): no collision in any run"));
  EXPECT_THAT(md, HasSubstr("## Failed runs"));
  EXPECT_THAT(md, HasSubstr("### tiny"));
  EXPECT_THAT(md, HasSubstr("| proactive (truth) | 2 | 0 |"));
  EXPECT_THAT(md, HasSubstr("| waypoints | 2 | 2 |"));
  const std::string html = slurp(r.index_html);
  EXPECT_THAT(html, HasSubstr("<svg"));
  EXPECT_THAT(html, HasSubstr("href=\"runs/tiny/proactive-truth/seed002/report.html\""));
  EXPECT_THAT(html, HasSubstr("href=\"runs/tiny/waypoints-none/seed001/error.txt\""));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("http")));  // self-contained
}

// `stepaside bench --config`: the settings reach every pipeline run, and each run keeps its own
// perception mode. A risk that must hold for 10 s before it rises never rises in this 3 s run,
// so the proactive robot that yields with the defaults stands still.
TEST(BenchSuite, PipelineSettingsReachEveryRun) {
  const fs::path dir = fs::temp_directory_path() / "stepaside_bench_config_test";
  fs::remove_all(dir);
  const Suite suite = tiny_suite(dir / "suite");
  BenchOptions o;
  o.seeds = 1;
  o.controllers = {"proactive"};
  o.perceptions = {"truth"};
  o.reports = false;
  o.progress = false;
  o.out_dir = dir / "defaults";
  const BenchResult defaults = run_bench(suite, o);
  o.out_dir = dir / "configured";
  o.pipeline.risk.rise_time = 10.0;
  o.pipeline.perception = "full";  // the run's own mode (truth) wins
  const BenchResult configured = run_bench(suite, o);
  ASSERT_EQ(defaults.runs.size(), 1u);
  ASSERT_EQ(configured.runs.size(), 1u);
  ASSERT_TRUE(defaults.runs[0].ok) << defaults.runs[0].error;
  ASSERT_TRUE(configured.runs[0].ok) << configured.runs[0].error;
  EXPECT_EQ(configured.runs[0].perception, "truth");
  EXPECT_GE(defaults.runs[0].metrics["avoidance_episodes"].get<int>(), 1);
  EXPECT_EQ(configured.runs[0].metrics["avoidance_episodes"].get<int>(), 0);
  EXPECT_EQ(configured.runs[0].metrics["time_yielding_s"].get<double>(), 0.0);
}

TEST(BenchSuite, RejectsOptionsThatCannotWork) {
  const Suite suite = tiny_suite(fs::temp_directory_path() / "stepaside_bench_options");
  BenchOptions o;
  o.out_dir = fs::temp_directory_path() / "stepaside_bench_options_out";
  o.progress = false;
  o.controllers = {"teleport"};
  EXPECT_THROW(run_bench(suite, o), std::invalid_argument);
  o.controllers = {"passive"};
  o.scenarios = {"nowhere"};
  EXPECT_THROW(run_bench(suite, o), std::invalid_argument);
  o.scenarios = {};
  o.seeds = 0;
  EXPECT_THROW(run_bench(suite, o), std::invalid_argument);
  o.seeds = 1;
  o.perceptions = {};
  EXPECT_THROW(run_bench(suite, o), std::invalid_argument);
}

TEST(BenchSuite, DefaultControllersAreTheClosedLoopOnes) {
  const auto names = default_bench_controllers();
  EXPECT_EQ(std::find(names.begin(), names.end(), "waypoints"), names.end());
  for (const char* c : {"passive", "proactive", "conventional"})
    EXPECT_NE(std::find(names.begin(), names.end(), c), names.end()) << c;
}

// Acceptance on hand-made runs.
BenchRun made_run(const std::string& scenario, const std::string& controller, const std::string& perception,
                  nlohmann::json metrics) {
  BenchRun r;
  r.scenario = scenario;
  r.controller = controller;
  r.perception = perception;
  r.ok = true;
  r.metrics = std::move(metrics);
  return r;
}

const AcceptanceLine& line(const std::vector<AcceptanceLine>& lines, const std::string& prefix) {
  for (const AcceptanceLine& l : lines)
    if (l.criterion.rfind(prefix, 0) == 0) return l;
  throw std::runtime_error("no acceptance line " + prefix);
}

TEST(BenchAcceptance, JudgesSafetyDisturbanceAndMissingBaselines) {
  Suite suite;
  SuiteScenario paper;
  paper.name = "corridor";
  paper.disturbance = true;
  paper.head_on = true;
  suite.scenarios.push_back(paper);
  BenchResult r;
  const auto m = [](double clearance, double extra, double deviation, int collisions, double margin) {
    return nlohmann::json{{"collisions", collisions},       {"min_clearance_m", clearance},
                          {"mean_extra_travel_time_s", extra}, {"mean_path_deviation_m", deviation},
                          {"success", true},                 {"avoidance_episodes", 1},
                          {"reaction_margin_s", margin},     {"people", nlohmann::json::array()}};
  };
  for (int seed = 1; seed <= 20; ++seed) {
    // one proactive run in 20 at 0.45 m: exactly the 95 % allowed
    r.runs.push_back(made_run("corridor", "proactive", "truth", m(seed == 3 ? 0.45 : 0.9, 0.2, 0.1, 0, 2.5)));
    r.runs.push_back(made_run("corridor", "conventional", "truth", m(0.3, 1.0, 0.5, seed == 1 ? 1 : 0, 1.0)));
  }
  auto lines = evaluate_acceptance(suite, r);
  EXPECT_EQ(line(lines, "proactive (truth): no collision").verdict, Verdict::kPass);
  EXPECT_EQ(line(lines, "proactive (truth): min. clearance").verdict, Verdict::kPass);
  EXPECT_EQ(line(lines, "proactive (truth): reaction margin").verdict, Verdict::kPass);
  EXPECT_EQ(line(lines, "disturbance (truth): people's mean extra travel time under proactive <=").verdict, Verdict::kPass);
  EXPECT_EQ(line(lines, "disturbance (truth): people's mean path deviation under proactive < orca").verdict,
            Verdict::kNotApplicable) << "no orca runs";
  EXPECT_EQ(line(lines, "proactive: full perception").verdict, Verdict::kNotApplicable);

  // A second tight pass, a collision, and a failed full-perception run all fail their lines.
  r.runs[2].metrics["min_clearance_m"] = 0.4;
  r.runs[4].metrics["collisions"] = 1;
  BenchRun full = made_run("corridor", "proactive", "full", nullptr);
  full.ok = false;
  full.error = "perception 'full' is not available yet";
  r.runs.push_back(full);
  lines = evaluate_acceptance(suite, r);
  EXPECT_EQ(line(lines, "proactive (truth): no collision").verdict, Verdict::kFail);
  EXPECT_THAT(line(lines, "proactive (truth): no collision").numbers, HasSubstr("19 of 20"));
  EXPECT_EQ(line(lines, "proactive (truth): min. clearance").verdict, Verdict::kFail);
  EXPECT_EQ(line(lines, "proactive: full perception").verdict, Verdict::kFail);
  EXPECT_THAT(line(lines, "proactive: full perception").numbers, HasSubstr("not available yet"));
  EXPECT_EQ(line(lines, "proactive (full): task success").verdict, Verdict::kFail);
}

}  // namespace
}  // namespace stepaside::eval
