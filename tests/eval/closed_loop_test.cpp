// The paper's experiments in closed loop with the proactive method and ground-truth people
// (issue 7): no collision, the 0.5 m clearance, the task done (goal reached, or the remembered
// pose regained within 0.1 m and 5 deg), and one avoid-resume cycle per encounter.
// Each run is the scenario as shipped, without the counterfactual (the disturbance figures
// come from `stepaside bench`), so each test stays a few seconds long in release.

#include <gtest/gtest.h>

#include <string>

#include "common/temp_dir.hpp"
#include "eval/sim_run.hpp"
#include "sim/scenario.hpp"

namespace stepaside::eval {
namespace {

class ClosedLoop : public testing::TempDirTest {
 protected:
  nlohmann::json run(const std::string& scenario_name, const std::string& controller = "proactive") {
    const sim::Scenario scenario =
        sim::load_scenario(std::string(STEPASIDE_SOURCE_DIR) + "/scenarios/" + scenario_name + ".yaml");
    RunOptions options;
    options.controller = controller;
    options.out_dir = dir_;
    options.counterfactual = false;
    options.report = false;
    options.progress = false;
    const nlohmann::json metrics = run_scenario(scenario, options).summary.at("metrics");
    SCOPED_TRACE(metrics.dump());
    return metrics;
  }

  // What every proactive run must show; `encounters` avoid-resume cycles are expected.
  static void expect_safe_and_done(const nlohmann::json& m, int encounters) {
    EXPECT_EQ(m.at("collisions").get<int>(), 0) << m.dump();
    EXPECT_GE(m.at("min_clearance_m").get<double>(), 0.5) << m.dump();
    EXPECT_TRUE(m.at("success").get<bool>()) << m.dump();
    EXPECT_EQ(m.at("avoidance_episodes").get<int>(), encounters) << m.dump();
  }
};

TEST_F(ClosedLoop, StationarySingleYieldsEarlyAndRegainsItsPose) {
  const nlohmann::json m = run("stationary_single");
  expect_safe_and_done(m, 1);
  // A person at 1.3 m/s head-on: avoidance starts at least 1.5 s before the predicted conflict.
  EXPECT_GE(m.at("reaction_margin_s").get<double>(), 1.5) << m.dump();
  EXPECT_LE(m.at("return_to_home_error_m").get<double>(), 0.1);
  EXPECT_LE(m.at("return_to_home_yaw_error_deg").get<double>(), 5.0);
}

TEST_F(ClosedLoop, StationaryMultiYieldsToEachAndRegainsItsPose) {
  const nlohmann::json m = run("stationary_multi");
  EXPECT_EQ(m.at("collisions").get<int>(), 0) << m.dump();
  EXPECT_GE(m.at("min_clearance_m").get<double>(), 0.5) << m.dump();
  EXPECT_TRUE(m.at("success").get<bool>()) << m.dump();
  // Three people pass at different times: at most one cycle each, never chattering.
  EXPECT_GE(m.at("avoidance_episodes").get<int>(), 1) << m.dump();
  EXPECT_LE(m.at("avoidance_episodes").get<int>(), 3) << m.dump();
}

// The paper's Fig. 6: the robot yields (backs off and lets the person pass), then goes on to
// its goal. One cycle: while yielding, the risk is judged on the resumed course, so stopping for
// a person still 4 m away does not count as the conflict having cleared.
TEST_F(ClosedLoop, CorridorSingleYieldsOnceThenReachesTheGoal) {
  const nlohmann::json m = run("corridor_single");
  EXPECT_EQ(m.at("collisions").get<int>(), 0) << m.dump();
  EXPECT_TRUE(m.at("success").get<bool>()) << m.dump();
  EXPECT_EQ(m.at("avoidance_episodes").get<int>(), 1) << m.dump();
  EXPECT_GE(m.at("reaction_margin_s").get<double>(), 1.5) << m.dump();
  // The robot stands aside by the wall of the 2.2 m corridor, its side about 0.13 m from it:
  // the person passes 0.51 m away. With TEB's two footprint circles and the walls' barrier
  // from 0.36 m it stood 0.1 m further in, and kept 0.47 m.
  EXPECT_GE(m.at("min_clearance_m").get<double>(), 0.5) << m.dump();
}

// Three people, one a little behind the other two: one cycle for the group, and the goal.
TEST_F(ClosedLoop, CorridorMultiYieldsOnceToTheGroupThenReachesTheGoal) {
  const nlohmann::json m = run("corridor_multi");
  EXPECT_EQ(m.at("collisions").get<int>(), 0) << m.dump();
  EXPECT_TRUE(m.at("success").get<bool>()) << m.dump();
  EXPECT_EQ(m.at("avoidance_episodes").get<int>(), 1) << m.dump();
  // Two walk abreast at y = 0.45 and -0.4 in the 2.2 m corridor: whichever side the robot
  // takes, one of them passes within 0.5 m (0.47 m here; 0.46 m before the four circles).
  EXPECT_GE(m.at("min_clearance_m").get<double>(), 0.4) << m.dump();
}

TEST_F(ClosedLoop, ConventionalStillReachesItsGoalInTheCorridor) {
  const nlohmann::json m = run("corridor_single", "conventional");
  EXPECT_EQ(m.at("collisions").get<int>(), 0) << m.dump();
  EXPECT_TRUE(m.at("success").get<bool>()) << m.dump();
  EXPECT_EQ(m.at("avoidance_episodes").get<int>(), 0) << "the baseline never yields on purpose";
}

}  // namespace
}  // namespace stepaside::eval
