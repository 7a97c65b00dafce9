#include "lio/voxel_downsample.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace stepaside::lio {
namespace {

TEST(VoxelDownsample, OneCentroidPerLeafInFirstHitOrder) {
  const std::vector<Eigen::Vector3d> pts = {
      {0.05, 0.05, 0.05}, {1.05, 0.0, 0.0}, {0.15, 0.05, 0.05}, {-0.05, 0.0, 0.0}, {1.15, 0.1, 0.1}};
  const auto out = voxel_downsample(pts, 0.5);
  ASSERT_EQ(out.size(), 3u);  // leaves (0,0,0), (2,0,0), (-1,0,0)
  EXPECT_TRUE(out[0].isApprox(Eigen::Vector3d(0.1, 0.05, 0.05)));
  EXPECT_TRUE(out[1].isApprox(Eigen::Vector3d(1.1, 0.05, 0.05)));
  EXPECT_TRUE(out[2].isApprox(Eigen::Vector3d(-0.05, 0.0, 0.0)));
}

TEST(VoxelDownsample, SkipsNonFinitePointsAndPassesThroughWithoutALeaf) {
  const std::vector<Eigen::Vector3d> pts = {{NAN, 0, 0}, {1, 2, 3}, {0, INFINITY, 0}, {1, 2, 3.01}};
  EXPECT_EQ(voxel_downsample(pts, 1.0).size(), 1u);
  EXPECT_EQ(voxel_downsample(pts, 0.0).size(), 2u);
}

// A rosette scan revisits the same leaves all frame long: 200 leaves, each hit once per
// millisecond for 100 ms. Taking each leaf's first point would put the whole selection in the
// first millisecond; the point-wise filter needs it spread over the frame.
TEST(VoxelSelect, OnePointPerLeafSpreadOverTheFrame) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> times;
  for (int ms = 0; ms < 100; ++ms)
    for (int leaf = 0; leaf < 200; ++leaf) {
      pts.emplace_back(0.5 * leaf + 0.001 * ms, 0.1, 0.1);
      times.push_back(0.001 * ms);
    }
  const auto sel = voxel_select(pts, times, 0.5);
  ASSERT_EQ(sel.size(), 200u);
  EXPECT_TRUE(std::is_sorted(sel.begin(), sel.end()));
  std::vector<int> leaves_seen(200, 0), per_decile(10, 0);
  for (const std::size_t i : sel) {
    ++leaves_seen[i % 200];
    ++per_decile[std::min(9, static_cast<int>(times[i] * 100.0))];
  }
  for (const int n : leaves_seen) EXPECT_EQ(n, 1);
  // Uniform would be 20 a decile.
  for (const int n : per_decile) EXPECT_GE(n, 8);
  // The same input selects the same points (the targets are a hash of the leaf, not random).
  EXPECT_EQ(voxel_select(pts, times, 0.5), sel);
}

TEST(VoxelSelect, SkipsNonFiniteAndRejectsMismatchedTimes) {
  const std::vector<Eigen::Vector3d> pts = {{0.1, 0.1, 0.1}, {NAN, 0.0, 0.0}, {0.2, 0.1, 0.1}, {3.0, 0.0, 0.0}};
  const std::vector<double> times = {0.0, 0.01, NAN, 0.02};
  EXPECT_EQ(voxel_select(pts, times, 0.5), (std::vector<std::size_t>{0, 3}));
  EXPECT_EQ(voxel_select(pts, times, 0.0), (std::vector<std::size_t>{0, 2, 3}));
  EXPECT_THROW(voxel_select(pts, {0.0}, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::lio
