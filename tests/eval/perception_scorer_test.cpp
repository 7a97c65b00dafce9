// The rules behind `stepaside eval perception`'s figures (perception_scorer.hpp), on hand-made
// frames: which points count, when a track is false, id switches, first-detection latency and
// which pairs the velocity RMSE is over.

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "eval/perception_scorer.hpp"

namespace stepaside::eval {
namespace {

constexpr double kPeriod = 0.1;  // s, 10 Hz frames

// A frame under construction: points with their truth labels and whether the detector marked
// them dynamic, and the confirmed tracks after it.
struct Frame {
  perception::PosedCloud cloud;
  std::vector<std::int32_t> labels;
  perception::PerceptionFrame out;

  // n points at (x, y), from the sensor's height up, seen from 0.5 m above the origin; the first
  // `detected` of them marked dynamic.
  void add_points(int label, const Eigen::Vector2d& at, int n, int detected) {
    for (int i = 0; i < n; ++i) {
      cloud.points.emplace_back(static_cast<float>(at.x()), static_cast<float>(at.y()), 0.5f + 0.01f * static_cast<float>(i));
      cloud.origins.emplace_back(0.0f, 0.0f, 0.5f);
      labels.push_back(label);
      out.detection.dynamic.push_back(i < detected ? 1 : 0);
    }
  }
  // A confirmed track seen this frame at `at`, at rest (a fresh filter has zero velocity).
  void add_track(int id, const Eigen::Vector2d& at, Time t) {
    const Eigen::Vector3f center(static_cast<float>(at.x()), static_cast<float>(at.y()), 1.0f);
    perception::Track tr{.id = id,
                         .centroid = center,
                         .center = center,
                         .box = {},
                         .filter = perception::ConstantVelocityEkf({}, t, at, 0.01 * Eigen::Matrix2d::Identity())};
    tr.confirmed = true;
    tr.cluster = 0;
    out.tracks.push_back(tr);
  }
};

PersonInFrame walker(int id, const Eigen::Vector2d& at, const Eigen::Vector2d& velocity) {
  return {id, at, velocity, velocity.norm() > PerceptionEvalConfig{}.moving_speed};
}

TEST(PerceptionScorer, PointsOfAMovingPersonAreScoredThoseOfAStandingOneAndUnlabelledOnesAreNot) {
  PerceptionScorer scorer(PerceptionEvalConfig{});
  Frame f;
  f.add_points(1, {5.0, 0.0}, 30, 20);   // walking: 20 detected, 10 missed
  f.add_points(0, {6.0, 2.0}, 10, 2);    // static: 2 false detections
  f.add_points(-1, {6.0, -2.0}, 5, 5);   // unscored label
  f.add_points(2, {4.0, 3.0}, 20, 20);   // standing person: static space, not scored
  f.add_points(1, {0.1, 0.0}, 5, 0);     // on the walker but nearer than min_range: not scored
  scorer.add(1.0, f.cloud, f.labels, {walker(1, {5.0, 0.0}, {-1.2, 0.0}), walker(2, {4.0, 3.0}, {0.0, 0.0})}, f.out);
  const nlohmann::json s = scorer.summary(), d = scorer.details();
  EXPECT_EQ(d["points"]["tp"].get<long>(), 20);
  EXPECT_EQ(d["points"]["fp"].get<long>(), 2);
  EXPECT_EQ(d["points"]["fn"].get<long>(), 10);
  EXPECT_DOUBLE_EQ(s["precision"].get<double>(), 20.0 / 22.0);
  EXPECT_DOUBLE_EQ(s["recall"].get<double>(), 20.0 / 30.0);
  EXPECT_DOUBLE_EQ(s["iou"].get<double>(), 20.0 / 32.0);
}

TEST(PerceptionScorer, ATrackOnALittleSeenPersonIsNotFalseButADuplicateBesideAPairedOneIs) {
  const PerceptionEvalConfig config;
  PerceptionScorer scorer(config);
  for (int k = 0; k < 10; ++k) {
    const Time t = 1.0 + kPeriod * k;
    Frame f;
    f.add_points(1, {5.0, 0.0}, config.min_points_in_view + 5, 0);  // in view
    f.add_points(2, {5.0, 3.0}, config.min_points_in_view - 5, 0);  // too few points to be in view
    f.add_track(1, {5.0, 0.0}, t);                                  // paired with person 1
    f.add_track(2, {5.2, 3.1}, t);                                  // on person 2: nothing could pair it
    f.add_track(3, {5.4, 0.3}, t);                                  // beside person 1, who has track 1
    f.add_track(4, {8.0, -3.0}, t);                                 // on nobody
    scorer.add(t, f.cloud, f.labels, {walker(1, {5.0, 0.0}, {-1.2, 0.0}), walker(2, {5.0, 3.0}, {-1.2, 0.0})}, f.out);
  }
  const nlohmann::json d = scorer.details();
  EXPECT_EQ(d["confirmed_tracks"].get<int>(), 4);
  EXPECT_EQ(d["false_tracks"].get<int>(), 2);  // tracks 3 and 4
  // 2 false tracks over the 1.0 s the ten frames cover.
  EXPECT_NEAR(scorer.summary()["false_tracks_per_min"].get<double>(), 2.0 / (1.0 / 60.0), 1e-9);
  EXPECT_DOUBLE_EQ(scorer.summary()["detection_rate"].get<double>(), 1.0);  // person 2 was never in view
}

TEST(PerceptionScorer, IdSwitchesAndFirstDetectionLatencyFollowThePairing) {
  const PerceptionEvalConfig config;
  PerceptionScorer scorer(config);
  for (int k = 0; k < 8; ++k) {
    const Time t = 1.0 + kPeriod * k;
    const Eigen::Vector2d at(6.0 - 1.2 * kPeriod * k, 0.0);
    Frame f;
    f.add_points(1, at, 40, 40);
    if (k >= 2) f.add_track(k < 5 ? 7 : 9, at, t);  // unpaired for two frames, then track 7, then 9
    scorer.add(t, f.cloud, f.labels, {walker(1, at, {-1.2, 0.0})}, f.out);
  }
  const nlohmann::json s = scorer.summary();
  EXPECT_EQ(s["id_switches"].get<int>(), 1);
  EXPECT_NEAR(s["first_detection_latency_s"].get<double>(), 2 * kPeriod, 1e-9);
  EXPECT_DOUBLE_EQ(s["detection_rate"].get<double>(), 6.0 / 8.0);
}

TEST(PerceptionScorer, VelocityRmseIsOverPeopleWalkingSteadilyAtAWalkingSpeed) {
  const PerceptionEvalConfig config;
  // A track at rest on each person: its velocity error is the person's speed.
  const auto run = [&](const Eigen::Vector2d& velocity) {
    PerceptionScorer scorer(config);
    for (int k = 0; k < 10; ++k) {
      const Time t = 1.0 + kPeriod * k;
      const Eigen::Vector2d at = Eigen::Vector2d(6.0, 0.0) + kPeriod * k * velocity;
      Frame f;
      f.add_points(1, at, 40, 40);
      f.add_track(1, at, t);
      scorer.add(t, f.cloud, f.labels, {walker(1, at, velocity)}, f.out);
    }
    return scorer;
  };
  const PerceptionScorer walking = run({-1.2, 0.0});
  EXPECT_NEAR(walking.summary()["velocity_rmse_mps"].get<double>(), 1.2, 1e-9);
  // The first steady_window of a person's frames is not yet known to be steady.
  EXPECT_EQ(walking.details()["velocity_pairs_walking"].get<std::size_t>(), 5u);
  EXPECT_EQ(walking.details()["velocity_pairs_all"].get<std::size_t>(), 10u);
  // A runner is outside [walking_speed_min, walking_speed_max]: paired, but not in the figure.
  const PerceptionScorer running = run({-2.5, 0.0});
  EXPECT_TRUE(running.summary()["velocity_rmse_mps"].is_null());
  EXPECT_NEAR(running.details()["velocity_rmse_all_mps"].get<double>(), 2.5, 1e-9);
}

TEST(PerceptionScorer, LabelsOrDetectionFlagsThatDoNotMatchTheCloudAreRefused) {
  PerceptionScorer scorer(PerceptionEvalConfig{});
  Frame f;
  f.add_points(1, {5.0, 0.0}, 10, 10);
  Frame missing_label = f, missing_flag = f;
  missing_label.labels.pop_back();
  missing_flag.out.detection.dynamic.pop_back();
  const std::vector<PersonInFrame> people{walker(1, {5.0, 0.0}, {-1.2, 0.0})};
  EXPECT_THROW(scorer.add(1.0, missing_label.cloud, missing_label.labels, people, missing_label.out), std::invalid_argument);
  EXPECT_THROW(scorer.add(1.0, missing_flag.cloud, missing_flag.labels, people, missing_flag.out), std::invalid_argument);
  EXPECT_EQ(scorer.details()["frames_scored"].get<int>(), 0);  // nothing half-counted
}

TEST(PerceptionScorer, FramesBeforeScoreFromAreNotScoredAndNothingScoredIsNull) {
  PerceptionEvalConfig config;
  config.score_from = 2.0;
  PerceptionScorer scorer(config);
  Frame f;
  f.add_points(1, {5.0, 0.0}, 40, 40);
  scorer.add(1.0, f.cloud, f.labels, {walker(1, {5.0, 0.0}, {-1.2, 0.0})}, f.out);
  EXPECT_EQ(scorer.details()["frames_scored"].get<int>(), 0);
  const nlohmann::json s = scorer.summary();
  for (const char* key : {"precision", "recall", "iou", "detection_rate", "false_tracks_per_min", "velocity_rmse_mps",
                          "first_detection_latency_s", "ms_per_frame_median"})
    EXPECT_TRUE(s[key].is_null()) << key;
}

}  // namespace
}  // namespace stepaside::eval
