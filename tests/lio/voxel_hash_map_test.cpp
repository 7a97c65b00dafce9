#include "lio/voxel_hash_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "core/random.hpp"

namespace stepaside::lio {
namespace {

std::vector<Eigen::Vector3d> random_cloud(Rng& rng, int n, double half_extent) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i)
    pts.emplace_back(rng.uniform(-half_extent, half_extent), rng.uniform(-half_extent, half_extent),
                     rng.uniform(-half_extent, half_extent));
  return pts;
}

// The radius around q inside which the searched voxels cover every point, so knn must agree
// with brute force there: the ball must not reach a voxel that is not searched, i.e. a voxel
// with more non-zero offsets than nearby_type allows, nor one two voxels away.
double covered_radius(const Eigen::Vector3d& q, double voxel, int nearby_type) {
  Eigen::Vector3d d;  // distance to the nearest face of q's voxel along each axis
  for (int i = 0; i < 3; ++i) {
    const double f = q[i] / voxel - std::floor(q[i] / voxel);
    d[i] = voxel * std::min(f, 1.0 - f);
  }
  std::sort(d.data(), d.data() + 3);
  const double corner = nearby_type == 0 ? d[0] : nearby_type == 6 ? std::hypot(d[0], d[1])
                        : nearby_type == 18 ? d.norm() : voxel;
  return std::min(corner, voxel);
}

class KnnAgainstBruteForce : public ::testing::TestWithParam<int> {};

TEST_P(KnnAgainstBruteForce, AgreesWithinTheSearchedVoxels) {
  VoxelHashMapConfig cfg;
  cfg.nearby_type = GetParam();
  cfg.voxel_size = 0.5;
  cfg.min_point_spacing = 0.0;      // store everything, so brute force sees the same points
  cfg.max_points_per_voxel = 10000;
  VoxelHashMap map(cfg);
  Rng rng(derive_seed(7, "knn", GetParam()));
  const auto cloud = random_cloud(rng, 20000, 2.0);
  ASSERT_EQ(map.insert(cloud), cloud.size());
  const auto stored = map.points();
  ASSERT_EQ(stored.size(), cloud.size());

  std::vector<Neighbor> found;
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d q(rng.uniform(-1.8, 1.8), rng.uniform(-1.8, 1.8), rng.uniform(-1.8, 1.8));
    const int k = 5;
    map.knn(q, k, found);
    std::vector<double> truth;
    for (const auto& p : stored) truth.push_back((p - q).squaredNorm());
    std::sort(truth.begin(), truth.end());

    // Distances are computed in float (the map stores float points): compare at 1e-6 m^2.
    const double tol = 1e-6;
    ASSERT_LE(found.size(), static_cast<std::size_t>(k));
    for (std::size_t i = 0; i < found.size(); ++i) {
      EXPECT_NEAR(found[i].squared_distance, (found[i].point - q).squaredNorm(), tol);
      if (i > 0) {
        EXPECT_LE(found[i - 1].squared_distance, found[i].squared_distance);
      }
    }
    // Every true neighbour inside the covered ball must be found, in order.
    const double r = covered_radius(q, cfg.voxel_size, cfg.nearby_type);
    for (int i = 0; i < k && truth[i] < r * r; ++i, ++compared) {
      ASSERT_LT(static_cast<std::size_t>(i), found.size());
      EXPECT_NEAR(found[i].squared_distance, truth[i], tol) << "trial " << trial << " rank " << i;
    }
  }
  EXPECT_GT(compared, 200) << "the test compared too few neighbours to mean anything";
}

INSTANTIATE_TEST_SUITE_P(NearbyTypes, KnnAgainstBruteForce, ::testing::Values(0, 6, 18, 26));

TEST(VoxelHashMap, MoreNearbyVoxelsFindNeighboursAcrossACorner) {
  // A query just inside a voxel corner; the only map point sits diagonally across it.
  for (const auto& [type, expect_found] : {std::tuple{6, false}, std::tuple{18, false}, std::tuple{26, true}}) {
    VoxelHashMapConfig cfg;
    cfg.nearby_type = type;
    VoxelHashMap map(cfg);
    map.insert(Eigen::Vector3d(-0.01, -0.01, -0.01));
    std::vector<Neighbor> found;
    map.knn(Eigen::Vector3d(0.01, 0.01, 0.01), 5, found);
    EXPECT_EQ(!found.empty(), expect_found) << "nearby_type " << type;
  }
}

TEST(VoxelHashMap, DownsamplingKeepsTheSpacingAndStillCoversEveryInput) {
  VoxelHashMapConfig cfg;
  cfg.voxel_size = 0.5;
  cfg.min_point_spacing = 0.1;
  cfg.max_points_per_voxel = 1000;  // large, so only the spacing rule drops points
  VoxelHashMap map(cfg);
  Rng rng(11);
  const auto cloud = random_cloud(rng, 30000, 1.0);
  const std::size_t kept = map.insert(cloud);
  EXPECT_EQ(kept, map.point_count());
  EXPECT_LT(kept, cloud.size() / 4);  // dense input, so most points are dropped

  std::map<std::tuple<int, int, int>, std::vector<Eigen::Vector3d>> by_voxel;
  for (const auto& p : map.points()) {
    const Eigen::Vector3i k = (p / cfg.voxel_size).array().floor().cast<int>();
    by_voxel[{k.x(), k.y(), k.z()}].push_back(p);
  }
  EXPECT_EQ(by_voxel.size(), map.voxel_count());
  for (const auto& [key, pts] : by_voxel)
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (std::size_t j = i + 1; j < pts.size(); ++j)
        EXPECT_GE((pts[i] - pts[j]).norm(), cfg.min_point_spacing - 1e-6);

  // A dropped point had a kept point within the spacing in its voxel: the map still covers it.
  std::vector<Neighbor> nn;
  VoxelHashMapConfig all = cfg;
  all.nearby_type = 26;
  VoxelHashMap wide(all);
  wide.insert(map.points());
  for (int i = 0; i < 2000; ++i) {
    wide.knn(cloud[i], 1, nn);
    ASSERT_EQ(nn.size(), 1u);
    EXPECT_LE(std::sqrt(nn[0].squared_distance), cfg.min_point_spacing + 1e-6);
  }
}

TEST(VoxelHashMap, AFullVoxelTakesNoMorePoints) {
  VoxelHashMapConfig cfg;
  cfg.max_points_per_voxel = 3;
  cfg.min_point_spacing = 0.0;
  VoxelHashMap map(cfg);
  for (int i = 0; i < 10; ++i) map.insert(Eigen::Vector3d(0.01 * i, 0.1, 0.1));
  EXPECT_EQ(map.point_count(), 3u);
  EXPECT_EQ(map.voxel_count(), 1u);
}

TEST(VoxelHashMap, MemoryStaysBoundedAlongALongWalk) {
  VoxelHashMapConfig cfg;
  cfg.max_voxels = 2000;
  cfg.max_points_per_voxel = 8;
  VoxelHashMap map(cfg);
  Rng rng(3);
  const double radius = 15.0;
  std::vector<Neighbor> nn;
  for (int step = 0; step < 400; ++step) {
    // Walking 0.5 m per step along +x through a corridor: floor and two walls around the robot.
    const Eigen::Vector3d robot(0.5 * step, 0.0, 0.0);
    std::vector<Eigen::Vector3d> scan;
    for (int i = 0; i < 1500; ++i) {
      const double x = robot.x() + rng.uniform(-10.0, 10.0);
      switch (i % 3) {
        case 0: scan.emplace_back(x, rng.uniform(-2.0, 2.0), -0.3); break;
        case 1: scan.emplace_back(x, 2.0, rng.uniform(-0.3, 2.0)); break;
        default: scan.emplace_back(x, -2.0, rng.uniform(-0.3, 2.0)); break;
      }
    }
    map.insert(scan);
    map.remove_far(robot, radius);
    ASSERT_LE(map.voxel_count(), static_cast<std::size_t>(cfg.max_voxels));
    ASSERT_LE(map.point_count(), static_cast<std::size_t>(cfg.max_voxels * cfg.max_points_per_voxel));
    // What was just seen is still there (the oldest voxels go first, not the newest).
    map.knn(robot + Eigen::Vector3d(0.0, 2.0, 1.0), 5, nn);
    ASSERT_EQ(nn.size(), 5u) << "step " << step;
  }
  const double half_diagonal = std::sqrt(3.0) * 0.5 * cfg.voxel_size;
  const Eigen::Vector3d robot(0.5 * 399, 0.0, 0.0);
  for (const auto& p : map.points()) EXPECT_LE((p - robot).norm(), radius + half_diagonal);
  EXPECT_GT(map.point_count(), 1000u);
}

// Removal from the open-addressing table moves entries back along their probe runs: after
// growing the table several times and cutting most of the map away (twice, around two centres),
// every point that is left must still be found at its own place, and none that was removed.
TEST(VoxelHashMap, EveryRemainingPointIsFoundAfterRemovals) {
  VoxelHashMapConfig cfg;
  cfg.voxel_size = 0.2;
  cfg.max_points_per_voxel = 2;
  cfg.min_point_spacing = 1e-4;  // a point inserted again is a duplicate
  VoxelHashMap map(cfg);
  Rng rng(11);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 30000; ++i) cloud.emplace_back(rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-1, 1));
  map.insert(cloud);
  ASSERT_GT(map.voxel_count(), 10000u);
  map.remove_far(Eigen::Vector3d(2.0, 0.0, 0.0), 4.0);
  map.remove_far(Eigen::Vector3d(0.0, 1.0, 0.0), 3.5);
  const std::vector<Eigen::Vector3d> left = map.points();
  ASSERT_GT(left.size(), 1000u);
  ASSERT_LT(left.size(), cloud.size() / 4);
  std::vector<Neighbor> nn;
  for (const auto& p : left) {
    map.knn(p, 1, nn);
    ASSERT_EQ(nn.size(), 1u);
    ASSERT_LT(nn[0].squared_distance, 1e-10) << p.transpose();
  }
  // Re-inserting everything gives back what removal took (the freed entries are reused).
  map.insert(cloud);
  EXPECT_EQ(map.points().size(), VoxelHashMap(cfg).insert(cloud));
}

TEST(VoxelHashMap, NonFinitePointsAreIgnored) {
  VoxelHashMap map;
  EXPECT_EQ(map.insert(Eigen::Vector3d(NAN, 0.0, 0.0)), 0u);
  EXPECT_EQ(map.insert(Eigen::Vector3d(0.0, INFINITY, 0.0)), 0u);
  EXPECT_TRUE(map.empty());
  std::vector<Neighbor> nn;
  map.insert(Eigen::Vector3d(0.1, 0.1, 0.1));
  map.knn(Eigen::Vector3d(NAN, 0.0, 0.0), 5, nn);
  EXPECT_TRUE(nn.empty());
}

TEST(VoxelHashMap, RejectsUnusableConfigs) {
  auto with = [](auto change) {
    VoxelHashMapConfig c;
    change(c);
    return c;
  };
  EXPECT_THROW(VoxelHashMap(with([](auto& c) { c.nearby_type = 7; })), std::invalid_argument);
  EXPECT_THROW(VoxelHashMap(with([](auto& c) { c.voxel_size = 0.0; })), std::invalid_argument);
  EXPECT_THROW(VoxelHashMap(with([](auto& c) { c.max_voxels = 0; })), std::invalid_argument);
  EXPECT_NO_THROW(VoxelHashMap(with([](auto& c) { c.nearby_type = 26; })));
}

}  // namespace
}  // namespace stepaside::lio
