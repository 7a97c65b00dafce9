#include "eval/run_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One person walking +x at 1 m/s from x = 0 for `duration` s, optionally with a detour of
// `bulge` m to the side (-y) between x = 4 and x = 6; the robot stands at (5, 2).
std::vector<TraceSample> walk(double duration, double bulge, bool with_robot) {
  std::vector<TraceSample> trace;
  for (int k = 0; k * 0.1 <= duration + 1e-9; ++k) {
    const double t = 0.1 * k;
    const double x = t;
    const double y = (x > 4.0 && x < 6.0) ? -bulge * std::sin((x - 4.0) / 2.0 * M_PI) : 0.0;
    TraceSample s{t, Pose2(5.0, 2.0, 0.0), {}};
    const Eigen::Vector2d p(x, y);
    const double gap = with_robot ? (p - s.robot.t).norm() - 0.65 : kInf;
    s.people.push_back({7, p, 1.0, true, t < duration, gap});
    trace.push_back(s);
  }
  return trace;
}

TEST(RunMetrics, PathDeviationIsTheLargestDetour) {
  const std::vector<Eigen::Vector2d> reference{{0, 0}, {10, 0}};
  EXPECT_DOUBLE_EQ(path_deviation({{1, 0.5}, {5, -1.5}, {9, 0}}, reference), 1.5);
  EXPECT_DOUBLE_EQ(path_deviation({}, reference), 0.0);
  EXPECT_TRUE(std::isinf(path_deviation({{0, 0}}, {})));
  // Beyond the reference's end: the distance to its end point.
  EXPECT_DOUBLE_EQ(path_deviation({{13, 4}}, reference), 5.0);
}

TEST(RunMetrics, DisturbanceAgainstTheCounterfactual) {
  RunTraces tr;
  tr.run = walk(10.0, 0.4, true);
  tr.counterfactual = walk(10.0, 0.0, false);
  tr.run_outcomes = {{7, 10.6}};
  tr.counterfactual_outcomes = {{7, 10.0}};
  tr.task = Task::stay(Pose2(5.0, 2.0, 0.0));
  const nlohmann::json m = compute_metrics(tr);

  EXPECT_EQ(m["collisions"], 0);
  EXPECT_NEAR(m["mean_extra_travel_time_s"].get<double>(), 0.6, 1e-9);
  EXPECT_NEAR(m["people"][0]["path_deviation_m"].get<double>(), 0.4, 1e-3);
  EXPECT_FALSE(m["people"][0]["blocked"].get<bool>());
  // Closest approach where the detour starts, (4, 0): sqrt(5) m centre to centre.
  EXPECT_NEAR(m["min_clearance_m"].get<double>(), std::sqrt(5.0) - 0.65, 1e-9);
  EXPECT_DOUBLE_EQ(m["time_in_personal_space_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(m["time_in_social_space_s"].get<double>(), 0.0);
  // The task: the robot never left home.
  EXPECT_TRUE(m["success"].get<bool>());
  EXPECT_DOUBLE_EQ(m["return_to_home_error_m"].get<double>(), 0.0);
}

TEST(RunMetrics, TimeInPersonalAndSocialSpace) {
  RunTraces tr;
  tr.run = walk(10.0, -1.0, true);  // the detour goes toward the robot: y up to +1.0
  tr.task = Task::stay(Pose2(5.0, 2.0, 0.0));
  const nlohmann::json m = compute_metrics(tr);
  // Gap = |p - (5, 2)| - 0.65: under 0.5 m and under 1.2 m for a while around x = 5.
  double personal = 0.0, social = 0.0;
  for (std::size_t k = 1; k < tr.run.size(); ++k) {
    const double gap = tr.run[k].people[0].clearance;
    personal += gap < 0.5 ? 0.1 : 0.0;
    social += gap < 1.2 ? 0.1 : 0.0;
  }
  EXPECT_GT(personal, 0.0);
  EXPECT_GT(social, personal);
  EXPECT_NEAR(m["time_in_personal_space_s"].get<double>(), personal, 1e-9);
  EXPECT_NEAR(m["time_in_social_space_s"].get<double>(), social, 1e-9);
  EXPECT_TRUE(m["mean_extra_travel_time_s"].is_null());  // no counterfactual given
}

TEST(RunMetrics, ABlockedPersonAndTheLowestSpeed) {
  RunTraces tr;
  tr.run = walk(5.0, 0.0, true);
  tr.run[20].people[0].speed = 0.05;  // nearly stopped once
  tr.counterfactual = walk(10.0, 0.0, false);
  tr.run_outcomes = {{7, std::nullopt}};
  tr.counterfactual_outcomes = {{7, 10.0}};
  tr.task = Task::stay(Pose2(5.0, 2.0, 0.0));
  const nlohmann::json m = compute_metrics(tr);
  EXPECT_TRUE(m["people"][0]["blocked"].get<bool>());
  EXPECT_TRUE(m["people"][0]["extra_travel_time_s"].is_null());
  EXPECT_DOUBLE_EQ(m["people"][0]["lowest_speed_mps"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(m["people"][0]["counterfactual_lowest_speed_mps"].get<double>(), 1.0);
}

TEST(RunMetrics, NavigationTaskAndBehaviour) {
  RunTraces tr;
  for (int k = 0; k <= 100; ++k) tr.run.push_back({0.1 * k, Pose2(0.1 * k, 0.0, 0.0), {}});
  tr.task = Task::go_to(Pose2(8.0, 0.0, 0.0));
  using behavior::State;
  tr.transitions = {{0.0, State::kIdle, State::kNavigating, "new task: go to a goal", {}},
                    {2.0, State::kNavigating, State::kAvoiding, "conflict predicted in 2.2 s", 2.2},
                    {4.0, State::kAvoiding, State::kResuming, "risk cleared", {}},
                    {5.0, State::kResuming, State::kNavigating, "back on the interrupted course", {}},
                    {8.0, State::kNavigating, State::kIdle, "goal reached; holding it", {}}};
  const nlohmann::json m = compute_metrics(tr);
  EXPECT_TRUE(m["success"].get<bool>());
  EXPECT_NEAR(m["time_to_goal_s"].get<double>(), 7.8, 1e-9);  // within 0.25 m at x = 7.8
  EXPECT_DOUBLE_EQ(m["time_yielding_s"].get<double>(), 3.0);
  EXPECT_EQ(m["behaviour_switches"], 4);
  EXPECT_EQ(m["avoidance_episodes"], 1);
  EXPECT_DOUBLE_EQ(m["reaction_margin_s"].get<double>(), 2.2);
  EXPECT_TRUE(m["min_clearance_m"].is_null());  // nobody there
  EXPECT_TRUE(m["min_static_clearance_m"].is_null());  // no walls
}

TEST(RunMetrics, TheClosestTheRobotCameToAWall) {
  // Walking along a wall, 0.3 m from it and 0.04 m at the closest.
  RunTraces tr;
  for (int k = 0; k <= 20; ++k) {
    TraceSample s{0.1 * k, Pose2(0.1 * k, 0.0, 0.0), {}};
    s.static_clearance = 0.3 - 0.26 * std::exp(-std::pow(k - 12, 2));
    tr.run.push_back(s);
  }
  tr.task = Task::go_to(Pose2(2.0, 0.0, 0.0));
  EXPECT_NEAR(compute_metrics(tr)["min_static_clearance_m"].get<double>(), 0.04, 1e-12);
}

TEST(RunMetrics, FailedReturnHome) {
  RunTraces tr;
  tr.run = {{0.0, Pose2(0, 0, 0), {}}, {1.0, Pose2(0.3, 0, 0.2), {}}};
  tr.task = Task::stay(Pose2(0, 0, 0));
  const nlohmann::json m = compute_metrics(tr);
  EXPECT_FALSE(m["success"].get<bool>());
  EXPECT_NEAR(m["return_to_home_error_m"].get<double>(), 0.3, 1e-12);
}

TEST(RunMetrics, RejectsMismatchedTraces) {
  RunTraces tr;
  EXPECT_THROW(compute_metrics(tr), std::invalid_argument);  // empty run
  tr.run = walk(2.0, 0.0, true);
  tr.run[3].people.clear();
  EXPECT_THROW(compute_metrics(tr), std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::eval
