#include "perception/clusterer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "core/random.hpp"

namespace stepaside::perception {
namespace {

constexpr float kVoxel = 0.2f;

// A frame's hits built by hand: voxels with their ever-free flag and the points in them.
struct Frame {
  VoxelHits hits;
  PosedCloud cloud;

  void add(const VoxelIndex& v, bool ever_free, int points = 1, Rng* rng = nullptr) {
    hits.voxels.push_back(v);
    hits.ever_free.push_back(ever_free ? 1 : 0);
    hits.young.push_back(0);
    for (int i = 0; i < points; ++i) {
      Eigen::Vector3f offset = Eigen::Vector3f::Constant(0.5f);
      if (rng) offset = Eigen::Vector3f(static_cast<float>(rng->uniform()), static_cast<float>(rng->uniform()),
                                        static_cast<float>(rng->uniform()));
      cloud.points.push_back((v.cast<float>() + offset) * kVoxel);
      cloud.origins.push_back(Eigen::Vector3f::Zero());
      hits.point_voxel.push_back(static_cast<std::int32_t>(hits.voxels.size() - 1));
    }
  }
  /// A voxel with one point, occupied for only a few frames.
  void add_young(const VoxelIndex& v) {
    add(v, false);
    hits.young.back() = 1;
  }
};

ClusterConfig unfiltered() {
  ClusterConfig cfg;
  cfg.min_cluster_size = 0;
  cfg.min_extent = 0.0;
  cfg.max_extent = 1e9;
  cfg.max_cluster_size = 1 << 30;
  cfg.min_height = 0.0;
  cfg.max_object_width = 1e9;  // growth and merging alone
  return cfg;
}

using VoxelSet = std::set<std::tuple<int, int, int>>;

VoxelSet as_set(const std::vector<VoxelIndex>& vs) {
  VoxelSet s;
  for (const auto& v : vs) s.insert({v.x(), v.y(), v.z()});
  return s;
}

// Brute-force reference, straight from the definition: the cluster voxels are the ever-free hit
// voxels plus every other hit voxel face-adjacent to one of them (the rim); clusters are the
// groups of cluster voxels linked by chains of voxel centres at most `separation` apart
// (equation 3 at voxel level; for a separation of at least one voxel the growth's adjacency is
// included).
std::set<VoxelSet> reference_clusters(const VoxelHits& hits, float separation) {
  const int n = static_cast<int>(hits.voxels.size());
  auto l1 = [&](int a, int b) { return (hits.voxels[a] - hits.voxels[b]).cwiseAbs().sum(); };
  std::vector<int> members;
  for (int i = 0; i < n; ++i) {
    bool in = hits.ever_free[i];
    for (int j = 0; j < n && !in; ++j) in = hits.ever_free[j] && l1(i, j) == 1;
    if (in) members.push_back(i);
  }
  std::vector<int> parent(members.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i];
    return i;
  };
  const float s = separation / kVoxel + 1e-4f;
  for (std::size_t a = 0; a < members.size(); ++a)
    for (std::size_t b = a + 1; b < members.size(); ++b)
      if ((hits.voxels[members[a]] - hits.voxels[members[b]]).cast<float>().squaredNorm() <= s * s)
        parent[root(static_cast<int>(b))] = root(static_cast<int>(a));
  std::map<int, VoxelSet> groups;
  for (std::size_t a = 0; a < members.size(); ++a) {
    const VoxelIndex& v = hits.voxels[members[a]];
    groups[root(static_cast<int>(a))].insert({v.x(), v.y(), v.z()});
  }
  std::set<VoxelSet> out;
  for (auto& [r, g] : groups) out.insert(g);
  return out;
}

TEST(Clusterer, MatchesBruteForceReferenceOnRandomFrames) {
  Rng rng(3);
  for (const double separation : {0.2, 0.3}) {
    ClusterConfig cfg = unfiltered();
    cfg.min_cluster_separation = separation;
    Clusterer clusterer(cfg);
    for (int trial = 0; trial < 30; ++trial) {
      Frame f;
      const double density = rng.uniform(0.05, 0.4);
      for (int x = 0; x < 12; ++x)
        for (int y = -6; y < 6; ++y)
          for (int z = 0; z < 8; ++z)
            if (rng.uniform() < density)
              f.add({x, y, z}, rng.uniform() < 0.5, 1 + static_cast<int>(rng.uniform() * 3), &rng);
      const auto clusters = clusterer.cluster(f.hits, f.cloud, kVoxel);
      std::set<VoxelSet> got;
      for (const Cluster& c : clusters) {
        const VoxelSet vs = as_set(c.voxels);
        EXPECT_EQ(vs.size(), c.voxels.size()) << "a voxel in a cluster twice";
        got.insert(vs);
        // The cluster's points are exactly those in its voxels; box and centroid are theirs.
        std::vector<std::int32_t> expected_points;
        for (std::size_t i = 0; i < f.cloud.size(); ++i) {
          const VoxelIndex& v = f.hits.voxels[f.hits.point_voxel[i]];
          if (vs.count({v.x(), v.y(), v.z()})) expected_points.push_back(static_cast<std::int32_t>(i));
        }
        EXPECT_EQ(c.points, expected_points);
        BoundingBox box;
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        for (std::int32_t i : expected_points) {
          box.extend(f.cloud.points[i]);
          sum += f.cloud.points[i];
        }
        EXPECT_EQ(c.box.min, box.min);
        EXPECT_EQ(c.box.max, box.max);
        EXPECT_LT((c.centroid - sum / static_cast<float>(expected_points.size())).norm(), 1e-4f);
      }
      EXPECT_EQ(got.size(), clusters.size());
      EXPECT_EQ(got, reference_clusters(f.hits, static_cast<float>(separation)))
          << "separation " << separation << " trial " << trial;
    }
  }
}

// Dynablox tested `min.z - margin > other.max.x`: boxes one above the other overlapped as soon
// as the lower one was long in x.
TEST(BoundingBox, IntersectionComparesLikeAxes) {
  BoundingBox low, high;
  low.extend(Eigen::Vector3f(0.f, 0.f, 0.f));
  low.extend(Eigen::Vector3f(5.f, 1.f, 1.f));
  high.extend(Eigen::Vector3f(0.f, 0.f, 3.f));
  high.extend(Eigen::Vector3f(5.f, 1.f, 4.f));
  EXPECT_FALSE(low.intersects(high, 0.2f));
  EXPECT_FALSE(high.intersects(low, 0.2f));
  EXPECT_TRUE(low.intersects(high, 1.0f));  // gap 2 m: each box grown by 1 m touches
  BoundingBox beside = high;
  beside.min.z() = 0.5f;
  EXPECT_TRUE(low.intersects(beside, 0.f));
  beside.min.y() = 1.5f;
  beside.max.y() = 2.f;
  EXPECT_FALSE(low.intersects(beside, 0.2f));
  EXPECT_TRUE(low.intersects(beside, 0.25f));
}

// An object low and long in x and another right above it, 1.6 m higher: two clusters.
TEST(Clusterer, ClustersOneAboveTheOtherStaySeparate) {
  Frame f;
  for (int x = 0; x < 25; ++x) f.add({x, 0, 2}, true);
  for (int x = 0; x < 3; ++x) f.add({x, 0, 10}, true);
  Clusterer clusterer(unfiltered());
  EXPECT_EQ(clusterer.cluster(f.hits, f.cloud, kVoxel).size(), 2u);
}

// A merges with B through a shared rim, and C is close to B only. Merging must carry B's voxels
// into the merged cluster (Dynablox merged only the points, so C stayed apart and the box
// covered A alone).
TEST(Clusterer, MergedClustersKeepAllTheirVoxels) {
  Frame f;
  f.add({0, 0, 5}, true, 3);   // A's core
  f.add({1, 0, 5}, false, 3);  // rim between A and B (claimed by A)
  f.add({2, 0, 5}, true, 3);   // B's core
  f.add({3, 0, 5}, false, 3);  // B's rim
  f.add({4, 0, 6}, true, 3);   // C's core, diagonal to B's rim: not adjacent...
  f.add({4, 0, 5}, false, 3);  // ...but its rim is face-adjacent to B's rim
  Clusterer clusterer(unfiltered());
  const auto clusters = clusterer.cluster(f.hits, f.cloud, kVoxel);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].voxels.size(), 6u);
  EXPECT_EQ(clusters[0].points.size(), 18u);
  EXPECT_FLOAT_EQ(clusters[0].box.min.x(), 0.1f);
  EXPECT_FLOAT_EQ(clusters[0].box.max.x(), 0.9f);
  EXPECT_FLOAT_EQ(clusters[0].box.max.z(), 1.3f);
}

// A person about 9 m away: the MID360's points on them are 0.15-0.3 m apart, so their voxels
// form pieces that touch along an edge only (centres 0.28 m apart). The default separation
// joins those into one cluster that passes the size filter; a piece only corner to corner
// (0.35 m) with them, or farther, stays apart.
TEST(Clusterer, DefaultSeparationJoinsPiecesTouchingAlongAnEdge) {
  Frame f;
  for (int z = 0; z < 4; ++z) f.add({0, 0, z}, true, 4);  // legs: 16 points
  for (int z = 4; z < 7; ++z) f.add({0, 1, z}, true, 4);  // torso, edge-adjacent to (0,0,3): 12
  f.add({1, 2, 7}, true, 4);                             // corner-adjacent to the torso's top only
  ClusterConfig cfg;
  const auto clusters = Clusterer(cfg).cluster(f.hits, f.cloud, kVoxel);
  ASSERT_EQ(clusters.size(), 2u);
  const Cluster& person = clusters[0].points.size() > clusters[1].points.size() ? clusters[0] : clusters[1];
  EXPECT_EQ(person.points.size(), 28u);
  EXPECT_TRUE(Clusterer(cfg).keep(person));  // 28 points, 1.4 m tall: a person
  cfg.min_cluster_separation = 0.2;          // Dynablox's: face neighbours only
  EXPECT_EQ(Clusterer(cfg).cluster(f.hits, f.cloud, kVoxel).size(), 3u);
}

// Two people walking side by side, 0.8 m apart, touching at the hands: one cluster 1.2 m wide,
// which the default splits into the two people; one person alone is not split, and neither is a
// cluster whose parts would fall under min_cluster_size.
TEST(Clusterer, PeopleSideBySideAreSplitAndOnePersonIsNot) {
  Rng rng(7);
  auto person = [&](Frame& f, int y0) {
    for (int x = 0; x < 2; ++x)
      for (int y = y0; y < y0 + 2; ++y)
        for (int z = 0; z < 8; ++z) f.add({x, y, z}, true, 2, &rng);  // 0.4 x 0.4 x 1.6 m, 64 points
  };
  Frame pair;
  person(pair, 0);
  person(pair, 4);
  pair.add({0, 2, 4}, true, 2, &rng);  // the hands
  pair.add({0, 3, 4}, true, 2, &rng);
  ASSERT_EQ(Clusterer(unfiltered()).cluster(pair.hits, pair.cloud, kVoxel).size(), 1u);
  auto clusters = Clusterer().cluster(pair.hits, pair.cloud, kVoxel);
  ASSERT_EQ(clusters.size(), 2u);
  std::sort(clusters.begin(), clusters.end(),
            [](const Cluster& a, const Cluster& b) { return a.centroid.y() < b.centroid.y(); });
  EXPECT_NEAR(clusters[0].centroid.y(), 0.2f, 0.05f);
  EXPECT_NEAR(clusters[1].centroid.y(), 1.0f, 0.05f);
  EXPECT_EQ(clusters[0].points.size() + clusters[1].points.size(), pair.cloud.size());
  for (const Cluster& c : clusters) {
    EXPECT_TRUE(std::is_sorted(c.points.begin(), c.points.end()));
    EXPECT_LT(c.box.size().y(), 0.75f);
  }

  Frame one;
  person(one, 0);
  EXPECT_EQ(Clusterer().cluster(one.hits, one.cloud, kVoxel).size(), 1u);

  ClusterConfig strict;
  strict.min_cluster_size = 80;  // each person has 64 points (plus half the hands)
  EXPECT_EQ(Clusterer(strict).cluster(pair.hits, pair.cloud, kVoxel).size(), 1u);
}

TEST(Clusterer, RimIsOneVoxelDeepAndNeedsAnEverFreeSeed) {
  Frame f;
  f.add({0, 0, 0}, true);
  f.add({1, 0, 0}, false);  // rim
  f.add({2, 0, 0}, false);  // beyond the rim: static
  f.add({9, 0, 0}, false);  // occupied, no ever-free seed anywhere near: static
  Clusterer clusterer(unfiltered());
  const auto clusters = clusterer.cluster(f.hits, f.cloud, kVoxel);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(as_set(clusters[0].voxels), (VoxelSet{{0, 0, 0}, {1, 0, 0}}));
}

// A person against an open background: only their legs are in ever-free space; the body above
// is young (occupied only since it arrived). Growth goes up and down through it, but not
// sideways along young space (the floor and wall a person's shadow gives back), which only
// joins as the rim.
TEST(Clusterer, GrowthGoesUpThroughYoungVoxelsNotAlongThem) {
  Frame f;
  f.add({0, 0, 0}, true);  // legs
  f.add({0, 0, 1}, true);
  for (int z = 2; z <= 8; ++z) f.add_young({0, 0, z});  // the body
  f.add({1, 0, 5}, false);  // an arm in older space: the rim
  f.add_young({0, 1, 0});   // young floor beside the legs: the rim
  f.add_young({0, 2, 0});   // young floor beyond it: not grown along
  f.add_young({0, 0, -1});  // young space under the legs: grown down through
  f.add_young({1, 0, -1});  // beside it: the rim
  f.add_young({2, 0, -1});  // and beyond: not grown along
  Clusterer clusterer(unfiltered());
  const auto clusters = clusterer.cluster(f.hits, f.cloud, kVoxel);
  ASSERT_EQ(clusters.size(), 1u);
  VoxelSet expected{{1, 0, 5}, {0, 1, 0}, {0, 0, -1}, {1, 0, -1}};
  for (int z = 0; z <= 8; ++z) expected.insert({0, 0, z});
  EXPECT_EQ(as_set(clusters[0].voxels), expected);
  // Without an ever-free seed nothing grows, however young.
  Frame alone;
  for (int z = 2; z <= 8; ++z) alone.add_young({5, 5, z});
  EXPECT_TRUE(clusterer.cluster(alone.hits, alone.cloud, kVoxel).empty());
}

TEST(Clusterer, DefaultFiltersKeepPersonSizedClusters) {
  Clusterer clusterer;  // 15-2500 points, 0.25-2.5 m extent
  auto column = [](int voxels, int points_each) {
    Frame f;
    for (int z = 0; z < voxels; ++z) f.add({0, 0, z}, true, points_each);
    return f;
  };
  Frame person = column(8, 2);  // 16 points, 1.4 m tall: a person 9-10 m away
  auto cs = clusterer.cluster(person.hits, person.cloud, kVoxel);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_TRUE(clusterer.keep(cs[0]));
  Frame sparse = column(7, 2);  // 14 points: too few
  cs = clusterer.cluster(sparse.hits, sparse.cloud, kVoxel);
  EXPECT_FALSE(clusterer.keep(cs[0]));
  Frame speck = column(1, 30);  // all points at one place: extent 0
  cs = clusterer.cluster(speck.hits, speck.cloud, kVoxel);
  EXPECT_FALSE(clusterer.keep(cs[0]));
  Frame pole = column(15, 4);  // 2.8 m
  cs = clusterer.cluster(pole.hits, pole.cloud, kVoxel);
  EXPECT_FALSE(clusterer.keep(cs[0]));
  Frame floor;  // a 1.0 x 0.6 m patch one voxel high, 30 points: the size filters alone keep it
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 3; ++y) floor.add({x, y, 0}, true, 2);
  cs = clusterer.cluster(floor.hits, floor.cloud, kVoxel);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_FALSE(clusterer.keep(cs[0]));
  ClusterConfig any_height;
  any_height.min_height = 0.0;
  EXPECT_TRUE(Clusterer(any_height).keep(cs[0]));
}


// The LiDAR sees the near half of a round body: the centroid of those points lies in front of
// the body's axis, on the sensor's side, by about pi r / 4. The centre is moved back by
// visible_side_depth along the line of sight, whichever side the sensor looks from, so a
// tracker does not read the robot walking past a person as the person moving.
TEST(Clusterer, CentreOfAPartialViewIsBehindTheCentroidAwayFromTheSensor) {
  const Eigen::Vector2f axis(3.0f, 1.0f);
  const float radius = 0.127f;  // pi r / 4 = 0.1 m, the default visible_side_depth
  for (const Eigen::Vector2f& sensor : {Eigen::Vector2f(0.f, 0.f), Eigen::Vector2f(6.f, 2.f), Eigen::Vector2f(3.f, 5.f)}) {
    const Eigen::Vector2f toward = (sensor - axis).normalized(), across(-toward.y(), toward.x());
    VoxelHits hits;
    PosedCloud cloud;
    // Parallel rays, evenly across the body, each at three heights: the near surface.
    for (int k = -20; k <= 20; ++k) {
      const float s = radius * static_cast<float>(k) / 20.5f;
      const Eigen::Vector2f p = axis + s * across + std::sqrt(radius * radius - s * s) * toward;
      for (float z : {0.9f, 1.0f, 1.1f}) {
        const Eigen::Vector3f point(p.x(), p.y(), z);
        const VoxelIndex v = voxel_index_of(point, 1.f / kVoxel);
        auto it = std::find(hits.voxels.begin(), hits.voxels.end(), v);
        if (it == hits.voxels.end()) {
          hits.voxels.push_back(v);
          hits.ever_free.push_back(1);
          it = hits.voxels.end() - 1;
        }
        hits.point_voxel.push_back(static_cast<std::int32_t>(it - hits.voxels.begin()));
        cloud.points.push_back(point);
        cloud.origins.emplace_back(sensor.x(), sensor.y(), 0.4f);
      }
    }
    Clusterer clusterer(unfiltered());
    const auto clusters = clusterer.cluster(hits, cloud, kVoxel);
    ASSERT_EQ(clusters.size(), 1u);
    const Cluster& c = clusters[0];
    EXPECT_GT((c.centroid.head<2>() - axis).dot(toward), 0.08f) << "the centroid lies on the sensor's side";
    EXPECT_LT((c.center.head<2>() - axis).norm(), 0.01f) << "sensor at " << sensor.transpose();
    EXPECT_FLOAT_EQ(c.center.z(), c.centroid.z());
  }
}

}  // namespace
}  // namespace stepaside::perception
