#include "lio/voxel_downsample.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace stepaside::lio {
namespace {

// What `selector` selects, into a vector holding a stale entry that select must clear.
std::vector<std::size_t> selection(LeafSelector& selector, const std::vector<Eigen::Vector3d>& points,
                                   const std::vector<double>& times, double leaf_size) {
  std::vector<std::size_t> out{42};
  selector.select(points, times, leaf_size, out);
  return out;
}

std::vector<std::size_t> fresh_selection(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                                         double leaf_size) {
  LeafSelector selector;
  return selection(selector, points, times, leaf_size);
}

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
TEST(LeafSelector, OnePointPerLeafSpreadOverTheFrame) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> times;
  for (int ms = 0; ms < 100; ++ms)
    for (int leaf = 0; leaf < 200; ++leaf) {
      pts.emplace_back(0.5 * leaf + 0.001 * ms, 0.1, 0.1);
      times.push_back(0.001 * ms);
    }
  LeafSelector selector;
  const std::vector<std::size_t> sel = selection(selector, pts, times, 0.5);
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
  // The same input selects the same points (the targets are a hash of the leaf, not random),
  // from a fresh selector and from the reused one.
  EXPECT_EQ(fresh_selection(pts, times, 0.5), sel);
  EXPECT_EQ(selection(selector, pts, times, 0.5), sel);
}

TEST(LeafSelector, SkipsNonFiniteAndRejectsMismatchedTimes) {
  const std::vector<Eigen::Vector3d> pts = {{0.1, 0.1, 0.1}, {NAN, 0.0, 0.0}, {0.2, 0.1, 0.1}, {3.0, 0.0, 0.0}};
  const std::vector<double> times = {0.0, 0.01, NAN, 0.02};
  LeafSelector selector;
  EXPECT_EQ(selection(selector, pts, times, 0.5), (std::vector<std::size_t>{0, 3}));
  EXPECT_EQ(selection(selector, pts, times, 0.0), (std::vector<std::size_t>{0, 2, 3}));
  EXPECT_THROW(selection(selector, pts, {0.0}, 0.5), std::invalid_argument);
}

// An odometry keeps one selector for all its frames: a frame's selection must not depend on the
// frames before it (leaves left over from a previous, larger frame, or a table grown for it).
TEST(LeafSelector, ReusedSelectorForgetsThePreviousFrame) {
  std::vector<Eigen::Vector3d> big, small;
  std::vector<double> big_t, small_t;
  for (int i = 0; i < 5000; ++i) {
    big.emplace_back(0.01 * i, 0.37 * (i % 7), 0.1);
    big_t.push_back(1e-5 * i);
  }
  for (int i = 0; i < 300; ++i) {
    small.emplace_back(0.013 * i, 0.21 * (i % 5), 0.3);
    small_t.push_back(2.0 + 3e-4 * i);
  }
  LeafSelector reused;
  selection(reused, big, big_t, 0.25);
  EXPECT_EQ(selection(reused, small, small_t, 0.25), fresh_selection(small, small_t, 0.25));
  EXPECT_EQ(selection(reused, big, big_t, 0.25), fresh_selection(big, big_t, 0.25));
  EXPECT_TRUE(selection(reused, {}, {}, 0.25).empty());
}

}  // namespace
}  // namespace stepaside::lio
