#include "perception/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "core/random.hpp"

namespace stepaside::perception {
namespace {

constexpr double kPeriod = 0.1;  // s, the MID360's frame period

// A person-sized cluster around a centroid.
Cluster cluster_at(const Eigen::Vector2d& xy) {
  Cluster c;
  c.centroid = Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()), 0.9f);
  c.center = c.centroid;
  c.box.extend(c.centroid - Eigen::Vector3f(0.25f, 0.25f, 0.9f));
  c.box.extend(c.centroid + Eigen::Vector3f(0.25f, 0.25f, 0.9f));
  return c;
}

// The id of the track holding cluster `index` this frame, or 0.
int id_of_cluster(const Tracker& tracker, int index) {
  for (const Track& t : tracker.tracks())
    if (t.cluster == index) return t.id;
  return 0;
}

TEST(Tracker, ConfirmsAfterHitsDeletesAfterMissesAndNeverReusesIds) {
  TrackerConfig cfg;  // confirm after 2 hits, delete after 5 misses
  Tracker tracker(cfg);
  const Eigen::Vector2d p(2.0, 1.0);
  double t = 0.0;
  for (int k = 1; k <= 3; ++k, t += kPeriod) {
    ASSERT_EQ(tracker.update(t, {cluster_at(p)}), TrackerStatus::kOk);
    ASSERT_EQ(tracker.tracks().size(), 1u);
    EXPECT_EQ(tracker.tracks()[0].hits, k);
    EXPECT_EQ(tracker.tracks()[0].confirmed, k >= 2) << k;
  }
  const int id = tracker.tracks()[0].id;
  for (int k = 1; k <= 4; ++k, t += kPeriod) {
    tracker.update(t, {});
    ASSERT_EQ(tracker.tracks().size(), 1u) << "deleted after only " << k << " misses";
    EXPECT_EQ(tracker.tracks()[0].misses, k);
    EXPECT_EQ(tracker.tracks()[0].cluster, -1);
    EXPECT_EQ(tracker.confirmed().size(), 1u);  // still reported while it coasts
  }
  tracker.update(t, {});
  t += kPeriod;
  EXPECT_TRUE(tracker.tracks().empty());
  // The same place again: a new track with a new id, tentative again.
  tracker.update(t, {cluster_at(p)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_GT(tracker.tracks()[0].id, id);
  EXPECT_FALSE(tracker.tracks()[0].confirmed);
  EXPECT_TRUE(tracker.confirmed().empty());
}

TEST(Tracker, ClustersBeyondTheGateStartNewTracks) {
  TrackerConfig cfg;
  cfg.gate = 0.5;
  Tracker tracker(cfg);
  tracker.update(0.0, {cluster_at({0.0, 0.0})});
  tracker.update(0.1, {cluster_at({0.4, 0.0})});  // within the gate: the same track
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].hits, 2);
  tracker.update(0.2, {cluster_at({2.0, 0.0})});  // a jump of 1.6 m: someone else
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].cluster, -1);
  EXPECT_EQ(tracker.tracks()[1].cluster, 0);
}

// Two people walk at 1.3 m/s on crossing lines and pass within 0.1 m; the centroids are noisy.
// Each keeps its id through the crossing.
TEST(Tracker, TwoPeopleCrossingKeepTheirIds) {
  Rng rng(3);
  Tracker tracker;
  const Eigen::Vector2d a0(-4.0, -0.15), va(1.3, 0.0);
  const Eigen::Vector2d b0(-3.0, 2.85), vb(1.0, -0.83);  // meets a's line near x = 0.2
  std::map<char, int> id;
  for (int k = 0; k <= 60; ++k) {
    const double t = kPeriod * k;
    const Eigen::Vector2d noise_a(rng.normal(0.0, 0.04), rng.normal(0.0, 0.04));
    const Eigen::Vector2d noise_b(rng.normal(0.0, 0.04), rng.normal(0.0, 0.04));
    // Alternate the order of the clusters, so that order gives nothing away.
    const bool swap = k % 2 == 1;
    std::vector<Cluster> clusters = {cluster_at(a0 + t * va + noise_a), cluster_at(b0 + t * vb + noise_b)};
    if (swap) std::swap(clusters[0], clusters[1]);
    ASSERT_EQ(tracker.update(t, clusters), TrackerStatus::kOk);
    const int ida = id_of_cluster(tracker, swap ? 1 : 0), idb = id_of_cluster(tracker, swap ? 0 : 1);
    ASSERT_NE(ida, 0);
    ASSERT_NE(idb, 0);
    if (k == 0) {
      id['a'] = ida;
      id['b'] = idb;
    }
    EXPECT_EQ(ida, id['a']) << "t = " << t;
    EXPECT_EQ(idb, id['b']) << "t = " << t;
  }
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

// A straight walk at 1.4 m/s with 3 cm centre noise (what clusters of simulated people give
// with true poses): after 2 s the velocity's RMS error is within the 0.15 m/s, and the
// covariance says the estimate has settled. (The track filter's acceleration noise is tuned to
// follow swerves, so it smooths less than the predictor's.)
TEST(Tracker, VelocityOfAStraightWalk) {
  Rng rng(11);
  Tracker tracker;
  const Eigen::Vector2d v(1.2, -0.73);  // 1.4 m/s
  double worst = 0.0, sum_sq = 0.0;
  int scored = 0;
  for (int k = 0; k <= 60; ++k) {
    const double t = kPeriod * k;
    const Eigen::Vector2d p = Eigen::Vector2d(-3.0, 2.0) + t * v +
                              Eigen::Vector2d(rng.normal(0.0, 0.03), rng.normal(0.0, 0.03));
    tracker.update(t, {cluster_at(p)});
    ASSERT_EQ(tracker.tracks().size(), 1u);
    if (t < 2.0) continue;
    const double e = (tracker.tracks()[0].velocity() - v).norm();
    worst = std::max(worst, e);
    sum_sq += e * e;
    ++scored;
  }
  EXPECT_LT(std::sqrt(sum_sq / scored), 0.1);
  EXPECT_LT(worst, 0.2);
  const Track& track = tracker.tracks()[0];
  EXPECT_TRUE(track.confirmed);
  EXPECT_LT(std::sqrt(track.covariance()(2, 2)), 0.2);
  EXPECT_NEAR(track.box.size().z(), 1.8f, 1e-4f);
}

TEST(Tracker, RejectsTimeGoingBackwardsAndNonFiniteCentroids) {
  Tracker tracker;
  ASSERT_EQ(tracker.update(1.0, {cluster_at({0.0, 0.0})}), TrackerStatus::kOk);
  EXPECT_EQ(tracker.update(1.0, {cluster_at({0.0, 0.0})}), TrackerStatus::kTimeNotIncreasing);
  EXPECT_EQ(tracker.update(0.5, {cluster_at({0.0, 0.0})}), TrackerStatus::kTimeNotIncreasing);
  EXPECT_EQ(tracker.update(std::numeric_limits<double>::quiet_NaN(), {}), TrackerStatus::kTimeNotIncreasing);
  EXPECT_EQ(tracker.rejected_frames(), 3);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].hits, 1);

  Cluster bad = cluster_at({0.0, 0.0});
  bad.centroid.x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(tracker.update(1.1, {bad, cluster_at({0.05, 0.0})}), TrackerStatus::kOk);
  EXPECT_EQ(tracker.rejected_clusters(), 1);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].hits, 2);
  EXPECT_EQ(tracker.tracks()[0].cluster, 1);
}

TEST(Tracker, RejectsInconsistentConfig) {
  TrackerConfig cfg;
  cfg.gate = 0.0;
  EXPECT_THROW(Tracker{cfg}, std::invalid_argument);
  cfg = {};
  cfg.hits_to_confirm = 0;
  EXPECT_THROW(Tracker{cfg}, std::invalid_argument);
  cfg = {};
  cfg.motion.measurement_noise = -1.0;
  EXPECT_THROW(Tracker{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::perception
