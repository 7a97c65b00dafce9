// The orca strategy inside the Pipeline: the same perception and goal handling as the other
// strategies, ORCA instead of the TEB for the motion.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/pipeline.hpp"

namespace stepaside::pipeline {
namespace {

TEST(OrcaStrategy, ReachesItsGoalPastAPersonComingHeadOnWithoutYieldingOnPurpose) {
  PipelineConfig config;
  config.strategy = "orca";
  Pipeline p(config);
  const Pose2 goal(6.0, 0.0, 0.0);
  p.set_task(Task::go_to(goal), 0.0);
  // The robot follows its commands exactly (a perfect base); the person walks at it, 0.2 m off
  // its line, and does not reciprocate (ORCA assumes they take half the avoidance).
  Pose2 robot;
  Command velocity;
  double min_distance = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 250; ++k) {
    const Time t = 0.1 * k;
    p.push_odometry({t, Pose3::from_pose2(robot), velocity});
    PointFrame frame;
    frame.stamp = t;
    p.push_points(frame);
    const ObservedPerson person{1, Eigen::Vector2d(8.0 - 1.0 * t, 0.2)};
    p.push_people(t, std::span(&person, 1));
    velocity = p.step(t);
    EXPECT_NE(p.diagnostics().state, behavior::State::kAvoiding);
    const Eigen::Vector2d v_map = robot.rotation() * Eigen::Vector2d(velocity.vx, velocity.vy);
    robot = Pose2(robot.t + 0.1 * v_map, robot.yaw + 0.1 * velocity.wz);
    min_distance = std::min(min_distance, (robot.t - person.position).norm());
  }
  EXPECT_LT((robot.t - goal.t).norm(), 0.3) << robot.t.transpose();
  // Robot disc 0.36 m + person 0.3 m: ORCA keeps them apart.
  EXPECT_GT(min_distance, 0.6);
}

}  // namespace
}  // namespace stepaside::pipeline
