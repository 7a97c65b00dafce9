#include "prediction/conflict_risk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/random.hpp"

namespace stepaside::prediction {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr TrackId kId = 7;

std::vector<StampedPose> idle_robot_at(double x, double y) {
  return {StampedPose{0.0, Pose3::from_pose2(Pose2(x, y, 0.0))}};
}

// A person walking with constant velocity, measured at 10 Hz from t0 to t1.
void walk(Predictor& predictor, const Eigen::Vector2d& start, const Eigen::Vector2d& velocity, double t0,
          double t1) {
  for (double t = t0; t <= t1 + 1e-9; t += 0.1) predictor.update(kId, t, start + (t - t0) * velocity);
}

// Whether a person walking along +x at `speed` from x = -4 m, `side` m to the side of a robot
// walking along +x at 0.8 m/s from the origin, raises the risk flag within 8 s.
bool walker_beside_raises(const ConflictRiskConfig& config, double side, double speed) {
  Predictor predictor;
  ConflictRisk risk(config);
  const std::vector<TrackId> ids = {kId};
  bool any = false;
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.1 * k;
    predictor.update(kId, t, Eigen::Vector2d(-4.0 + speed * t, side));
    std::vector<StampedPose> robot;
    for (int i = 0; i <= 30; ++i)
      robot.push_back({t + 0.1 * i, Pose3::from_pose2(Pose2(0.8 * (t + 0.1 * i), 0.0, 0.0))});
    any = any || risk.update(t, predictor, ids, robot).risk;
  }
  return any;
}

TEST(ConflictRisk, HeadOnWalkerRaisesRiskAfterRiseTimeWithTheTimeOfClosestApproach) {
  Predictor predictor;
  // From 6 m ahead towards the idle robot at the origin at 1.2 m/s, observed for 1 s.
  walk(predictor, {6.0, 0.0}, {-1.2, 0.0}, 0.0, 1.0);
  ConflictRisk risk;
  const std::vector<TrackId> ids = {kId};
  const std::vector<StampedPose> robot = idle_robot_at(0.0, 0.0);
  const ConflictAssessment first = risk.update(1.0, predictor, ids, robot);
  ASSERT_EQ(first.status, ConflictStatus::kEvaluated);
  ASSERT_EQ(first.tracks.size(), 1u);
  const TrackConflict& c = first.tracks[0];
  EXPECT_NEAR(c.current_distance, 4.8, 0.1);
  ASSERT_TRUE(c.horizon_trusted);
  // In 3 s the mean comes to 1.2 m; with the spread of 1.5 s ahead well within the safety radius.
  EXPECT_NEAR(c.min_distance, 1.2, 0.1);
  EXPECT_LT(c.min_distance_with_uncertainty, c.min_distance - 0.3);
  EXPECT_LE(c.min_distance_for_clearing, c.min_distance_with_uncertainty) << "clearing asks more";
  EXPECT_TRUE(c.predicted_conflict);
  EXPECT_FALSE(c.in_safety_zone);
  EXPECT_GT(c.time_of_closest_approach, 3.0);
  EXPECT_LE(c.time_of_closest_approach, 4.0 + 1e-9);
  EXPECT_FALSE(first.risk) << "one evaluation is shorter than rise_time";
  predictor.update(kId, 1.1, Eigen::Vector2d(6.0 - 1.2 * 1.1, 0.0));
  const ConflictAssessment second = risk.update(1.1, predictor, ids, robot);
  EXPECT_TRUE(second.risk);
  EXPECT_TRUE(risk.risk());
}

TEST(ConflictRisk, PersonWalkingPastOutsideTheSafetyRadiusRaisesNoRisk) {
  Predictor predictor;
  ConflictRisk risk;
  const std::vector<TrackId> ids = {kId};
  const std::vector<StampedPose> robot = idle_robot_at(0.0, 0.0);
  // Walking along y = 3 m from x = -6 to 6 at 1.3 m/s: closest 3 m, the whole way assessed.
  double min_uncertain = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 92; ++k) {
    const double t = 0.1 * k;
    predictor.update(kId, t, Eigen::Vector2d(-6.0 + 1.3 * t, 3.0));
    const ConflictAssessment a = risk.update(t, predictor, ids, robot);
    ASSERT_EQ(a.status, ConflictStatus::kEvaluated);
    EXPECT_FALSE(a.risk) << "at t=" << t;
    if (k >= 10) min_uncertain = std::min(min_uncertain, a.tracks[0].min_distance_with_uncertainty);
  }
  EXPECT_GT(min_uncertain, risk.config().safety_radius);
  EXPECT_LT(min_uncertain, 3.0);  // the uncertainty was taken into account
}

// The crowd's false alarm: the robot walks along +x at 0.8 m/s, and a person walking the same
// way at 1.4 m/s overtakes it 2.4 m to the side. Their means never come nearer than 2.4 m; only
// the 3 s prediction's spread does. At the one-sided 95% bound toward the robot that is no
// conflict; at the 95% ellipse's reach it was, and the robot stopped to yield.
TEST(ConflictRisk, APersonOvertakingWellToTheSideOfAWalkingRobotRaisesNoRisk) {
  EXPECT_FALSE(walker_beside_raises({}, 2.4, 1.4));
  ConflictRiskConfig ellipse;  // as before 8afecaa, over the whole horizon
  ellipse.uncertainty_sigmas = ellipse.clear_uncertainty_sigmas;
  ellipse.uncertainty_horizon = Predictor().config().horizon;
  EXPECT_TRUE(walker_beside_raises(ellipse, 2.4, 1.4)) << "the test no longer shows the false alarm";
}

// The crowd's stream: the robot walks along +x at 0.8 m/s and people walking the same way at
// 1.3 m/s pass 2 m to its side. Only the spread of their prediction brings them within the
// safety radius, and only late in the horizon: with the spread growing over all 3 s it did
// (about 0.6 m of standard deviation toward the robot there), and beside such a stream the
// robot never moved. The spread of 1.5 s ahead raises nothing.
TEST(ConflictRisk, AStreamPassingTwoMetresBesideAWalkingRobotRaisesNoRisk) {
  EXPECT_FALSE(walker_beside_raises({}, 2.0, 1.3));
  ConflictRiskConfig whole_horizon;
  whole_horizon.uncertainty_horizon = Predictor().config().horizon;
  EXPECT_TRUE(walker_beside_raises(whole_horizon, 2.0, 1.3)) << "the test no longer shows the stream's false alarm";
}

TEST(ConflictRisk, DoesNotFlipFlopWhenThePredictionWobblesAtTheThreshold) {
  // A person loitering 2.2 m away with 8 cm measurement noise: the noisy velocity estimate makes
  // the predicted conflict come and go; the flag changes far less often.
  Predictor predictor;
  ConflictRisk risk;
  Rng rng(11);
  const std::vector<TrackId> ids = {kId};
  const std::vector<StampedPose> robot = idle_robot_at(0.0, 0.0);
  int raw_changes = 0, flag_changes = 0;
  bool raw = false, flag = false;
  for (int k = 0; k < 300; ++k) {
    const double t = 0.1 * k;
    predictor.update(kId, t, Eigen::Vector2d(2.2 + 0.08 * rng.normal(), 0.08 * rng.normal()));
    const ConflictAssessment a = risk.update(t, predictor, ids, robot);
    ASSERT_EQ(a.tracks.size(), 1u);
    if (k < 10) continue;  // the track's start (at rest, wide velocity spread) is a conflict
    raw_changes += a.tracks[0].predicted_conflict != raw;
    flag_changes += a.risk != flag;
    raw = a.tracks[0].predicted_conflict;
    flag = a.risk;
  }
  EXPECT_GE(raw_changes, 6) << "the scene must make the raw prediction wobble";
  EXPECT_LE(flag_changes * 3, raw_changes);
}

TEST(ConflictRisk, ClearsOnlyAfterThePersonLeftTheSafetyZoneForClearTime) {
  Predictor predictor;
  ConflictRisk risk;
  const std::vector<TrackId> ids = {kId};
  const std::vector<StampedPose> robot = idle_robot_at(0.0, 0.0);
  // Stands 1.0 m from the robot for 5 s: inside the zone, the flag must stay up all along.
  double t = 0.0;
  for (; t < 5.0; t += 0.1) {
    predictor.update(kId, t, Eigen::Vector2d(1.0, 0.0));
    risk.update(t, predictor, ids, robot);
    if (t > 0.15) {
      EXPECT_TRUE(risk.risk()) << "at t=" << t;
    }
  }
  // Then walks away along +x at 1.3 m/s: the flag clears, but only once the person is well out.
  double cleared_at = -1.0, distance_at_clear = 0.0;
  const double t_leave = t;
  for (; t < t_leave + 6.0; t += 0.1) {
    const Eigen::Vector2d p(1.0 + 1.3 * (t - t_leave), 0.0);
    predictor.update(kId, t, p);
    const ConflictAssessment a = risk.update(t, predictor, ids, robot);
    if (!a.risk && cleared_at < 0.0) {
      cleared_at = t;
      distance_at_clear = p.norm();
    }
  }
  ASSERT_GT(cleared_at, 0.0) << "never cleared";
  EXPECT_GT(distance_at_clear, risk.config().safety_radius + risk.config().clear_margin);
  EXPECT_GE(cleared_at - t_leave, risk.config().clear_time);
}

// Someone found near a robot whose risk is up may be walking at it: until their velocity is
// known (max_velocity_sigma) the risk is held, then judged on their prediction.
TEST(ConflictRisk, ARaisedRiskIsHeldWhileSomeoneNearbyHasNoKnownVelocityYet) {
  constexpr TrackId kNewcomer = 8;
  const std::vector<StampedPose> robot = idle_robot_at(0.0, 0.0);
  // A person standing 1 m in front of the robot raises the risk, then walks off at 1 m/s. From
  // `newcomer_from` (0: never) someone is tracked 1.8 m behind the robot, walking at it at
  // 1.4 m/s or standing. The run says when the risk cleared (0: never) and whether it was held.
  struct Run {
    double cleared_at = 0.0;
    bool held = false, cleared_while_unknown = false, newcomer_raised = false;
  };
  const auto run = [&](double newcomer_from, bool walks) {
    Predictor predictor;
    ConflictRisk risk;
    Run r;
    for (int k = 0; k <= 80; ++k) {
      const double t = 0.1 * k;
      predictor.update(kId, t, Eigen::Vector2d(1.0 + std::max(0.0, t - 0.6), 0.0));
      std::vector<TrackId> ids = {kId};
      if (newcomer_from > 0.0 && t >= newcomer_from - 1e-9) {
        predictor.update(kNewcomer, t, Eigen::Vector2d(-1.8 + (walks ? 1.4 * (t - newcomer_from) : 0.0), 0.0));
        ids.push_back(kNewcomer);
      }
      const bool was = risk.risk();
      const ConflictAssessment a = risk.update(t, predictor, ids, robot);
      r.held = r.held || a.held;
      if (a.tracks.size() == 2) {
        r.cleared_while_unknown = r.cleared_while_unknown || (!a.tracks[1].horizon_trusted && !a.risk);
        r.newcomer_raised = r.newcomer_raised || a.tracks[1].risk;
      }
      if (was && !a.risk && r.cleared_at == 0.0) r.cleared_at = t;
    }
    return r;
  };
  const Run alone = run(0.0, false);
  ASSERT_GT(alone.cleared_at, 1.0);
  EXPECT_FALSE(alone.held);
  // Found just before the risk would have cleared.
  const Run walker = run(alone.cleared_at - 0.2, true);
  EXPECT_TRUE(walker.held);
  EXPECT_FALSE(walker.cleared_while_unknown);
  EXPECT_TRUE(walker.newcomer_raised) << "the walker's own flag takes over from the hold";
  const Run stander = run(alone.cleared_at - 0.2, false);
  EXPECT_TRUE(stander.held);
  EXPECT_FALSE(stander.cleared_while_unknown);
  EXPECT_FALSE(stander.newcomer_raised);
  EXPECT_GT(stander.cleared_at, alone.cleared_at) << "held until the standing person's velocity is known";
  EXPECT_LT(stander.cleared_at, alone.cleared_at + 0.8);
}

TEST(ConflictRisk, UsesTheRobotsPlannedPathWithItsTiming) {
  Predictor predictor;
  // A person standing 3 m ahead and 0.5 m to the left.
  for (int k = 0; k <= 10; ++k) predictor.update(kId, 0.1 * k, Eigen::Vector2d(3.0, 0.5));
  const std::vector<TrackId> ids = {kId};
  ConflictRisk idle_risk;
  const ConflictAssessment idle = idle_risk.update(1.0, predictor, ids, idle_robot_at(0.0, 0.0));
  ASSERT_EQ(idle.tracks.size(), 1u);
  EXPECT_FALSE(idle.tracks[0].predicted_conflict);
  // The robot walks along +x at 5/3 m/s from t = 1 s: it passes the person at t = 2.8 s.
  const std::vector<StampedPose> path = {StampedPose{1.0, Pose3::from_pose2(Pose2(0.0, 0.0, 0.0))},
                                         StampedPose{4.0, Pose3::from_pose2(Pose2(5.0, 0.0, 0.0))}};
  ConflictRisk moving_risk;
  const ConflictAssessment moving = moving_risk.update(1.0, predictor, ids, path);
  ASSERT_EQ(moving.tracks.size(), 1u);
  EXPECT_TRUE(moving.tracks[0].predicted_conflict);
  EXPECT_NEAR(moving.tracks[0].min_distance, 0.5, 0.05);
  EXPECT_GT(moving.tracks[0].time_of_closest_approach, 1.5);
  EXPECT_LE(moving.tracks[0].time_of_closest_approach, 2.8 + 1e-9);
}

// clearance() judges a course the robot is not on: the flag of the course in force is untouched.
TEST(ConflictRisk, ClearanceTestsAnotherCourseWithoutTouchingTheFlag) {
  Predictor predictor;
  walk(predictor, {6.0, 0.0}, {-1.2, 0.0}, 0.0, 1.0);  // head-on at the idle robot
  const std::vector<TrackId> ids = {kId};
  ConflictRisk risk;
  risk.update(1.0, predictor, ids, idle_robot_at(0.0, 0.0));
  const ConflictAssessment at_risk = risk.update(1.1, predictor, ids, idle_robot_at(0.0, 0.0));
  ASSERT_TRUE(at_risk.risk);
  // The course in force gives what update()'s clearing test found; 4 m to the side the robot
  // is clear of the walker (beyond safety_radius + clear_margin).
  EXPECT_DOUBLE_EQ(risk.clearance(1.1, predictor, ids, idle_robot_at(0.0, 0.0)),
                   at_risk.tracks[0].min_distance_for_clearing);
  const double clear = risk.config().safety_radius + risk.config().clear_margin;
  EXPECT_GT(risk.clearance(1.1, predictor, ids, idle_robot_at(0.0, 4.0)), clear);
  // Walking towards them along y = 4 is clear too; walking back to y = 0 is not.
  const std::vector<StampedPose> aside = {StampedPose{1.1, Pose3::from_pose2(Pose2(0.0, 4.0, 0.0))},
                                          StampedPose{4.1, Pose3::from_pose2(Pose2(2.4, 4.0, 0.0))}};
  const std::vector<StampedPose> back = {StampedPose{1.1, Pose3::from_pose2(Pose2(0.0, 4.0, 0.0))},
                                         StampedPose{4.1, Pose3::from_pose2(Pose2(0.0, 0.0, 0.0))}};
  EXPECT_GT(risk.clearance(1.1, predictor, ids, aside), clear);
  EXPECT_LT(risk.clearance(1.1, predictor, ids, back), risk.config().safety_radius);
  EXPECT_TRUE(risk.risk()) << "clearance() left the flag alone";
  // An unknown id is skipped; no future or a time that is not finite is never clear.
  const std::vector<TrackId> unknown = {kId + 1};
  EXPECT_EQ(risk.clearance(1.1, predictor, unknown, idle_robot_at(0.0, 0.0)), std::numeric_limits<double>::infinity());
  EXPECT_EQ(risk.clearance(1.1, predictor, ids, {}), 0.0);
  EXPECT_EQ(risk.clearance(kNaN, predictor, ids, idle_robot_at(0.0, 4.0)), 0.0);
  EXPECT_EQ(risk.clearance(1.1, predictor, ids, idle_robot_at(kNaN, 4.0)), 0.0);
  const std::vector<StampedPose> backwards = {aside[1], aside[0]};
  EXPECT_EQ(risk.clearance(1.1, predictor, ids, backwards), 0.0);
}

TEST(ConflictRisk, RobotPositionIsInterpolatedAndHeld) {
  const std::vector<StampedPose> path = {StampedPose{1.0, Pose3::from_pose2(Pose2(0.0, 0.0, 0.0))},
                                         StampedPose{2.0, Pose3::from_pose2(Pose2(2.0, 1.0, 0.0))}};
  EXPECT_TRUE(robot_position_at(path, 0.0).isApprox(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(robot_position_at(path, 1.5).isApprox(Eigen::Vector2d(1.0, 0.5)));
  EXPECT_TRUE(robot_position_at(path, 9.0).isApprox(Eigen::Vector2d(2.0, 1.0)));
}

TEST(ConflictRisk, RejectsBadInputAndKeepsItsState) {
  Predictor predictor;
  walk(predictor, {3.0, 0.0}, {-1.0, 0.0}, 0.0, 1.0);
  ConflictRisk risk;
  const std::vector<TrackId> ids = {kId, 99};
  const std::vector<StampedPose> robot = idle_robot_at(0.0, 0.0);
  risk.update(1.0, predictor, ids, robot);
  const ConflictAssessment up = risk.update(1.1, predictor, ids, robot);
  ASSERT_TRUE(up.risk);
  EXPECT_EQ(up.unknown_tracks, 1);
  EXPECT_EQ(up.tracks.size(), 1u);

  EXPECT_EQ(risk.update(kNaN, predictor, ids, robot).status, ConflictStatus::kRejectedNotFinite);
  EXPECT_EQ(risk.update(1.0, predictor, ids, robot).status, ConflictStatus::kRejectedTimeBackwards);
  EXPECT_EQ(risk.update(1.2, predictor, ids, {}).status, ConflictStatus::kRejectedNoRobotPose);
  const std::vector<StampedPose> nan_robot = idle_robot_at(kNaN, 0.0);
  EXPECT_EQ(risk.update(1.2, predictor, ids, nan_robot).status, ConflictStatus::kRejectedNotFinite);
  const std::vector<StampedPose> backwards = {robot[0], StampedPose{-1.0, robot[0].pose}};
  const ConflictAssessment rejected = risk.update(1.2, predictor, ids, backwards);
  EXPECT_EQ(rejected.status, ConflictStatus::kRejectedRobotOutOfOrder);
  EXPECT_TRUE(rejected.risk) << "a rejected call reports the flag as it was";
  EXPECT_TRUE(rejected.tracks.empty());
  EXPECT_TRUE(risk.risk());
  EXPECT_STRNE(to_string(rejected.status), "unknown");

  // A track at risk that is no longer listed holds the flag for clear_time (1 s), then is
  // forgotten.
  const ConflictAssessment lost = risk.update(1.2, predictor, std::vector<TrackId>{}, robot);
  EXPECT_TRUE(lost.risk);
  EXPECT_TRUE(lost.tracks.empty());
  EXPECT_TRUE(risk.update(2.1, predictor, std::vector<TrackId>{}, robot).risk);
  EXPECT_FALSE(risk.update(2.25, predictor, std::vector<TrackId>{}, robot).risk);
  EXPECT_FALSE(risk.risk());
}

// A person lost for a few frames and found again under a new id: the flag stays up throughout,
// so the robot does not resume in the gap; a track that was never at risk is forgotten at once.
TEST(ConflictRisk, ALostTrackKeepsItsFlagForClearTime) {
  Predictor predictor;
  walk(predictor, {4.0, 0.0}, {-1.0, 0.0}, 0.0, 1.0);
  ConflictRisk risk;
  const std::vector<StampedPose> robot = idle_robot_at(0.0, 0.0);
  const std::vector<TrackId> ids = {kId};
  risk.update(1.0, predictor, ids, robot);
  ASSERT_TRUE(risk.update(1.1, predictor, ids, robot).risk);
  for (double t = 1.2; t < 1.85; t += 0.1)
    EXPECT_TRUE(risk.update(t, predictor, std::vector<TrackId>{}, robot).risk) << "lost at t = " << t;

  ConflictRisk never;
  Predictor far;
  walk(far, {4.0, 5.0}, {-1.0, 0.0}, 0.0, 1.0);  // passes 5 m to the side: never at risk
  EXPECT_FALSE(never.update(1.0, far, ids, robot).risk);
  EXPECT_FALSE(never.update(1.1, far, std::vector<TrackId>{}, robot).risk);
  EXPECT_FALSE(never.risk());
}

TEST(ConflictRisk, RejectsAConfigThatCannotWork) {
  ConflictRiskConfig config;
  config.safety_radius = -1.0;
  EXPECT_THROW(ConflictRisk{config}, std::invalid_argument);
  config = {};
  config.clear_time = kNaN;
  EXPECT_THROW(ConflictRisk{config}, std::invalid_argument);
  config = {};
  config.clear_uncertainty_sigmas = -1.0;
  EXPECT_THROW(ConflictRisk{config}, std::invalid_argument);
  config = {};
  config.uncertainty_horizon = -0.5;
  EXPECT_THROW(ConflictRisk{config}, std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::prediction
