#include "lio/voxel_downsample.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace
}  // namespace stepaside::lio
