#include "perception/voxel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/random.hpp"

namespace stepaside::perception {
namespace {

// floor_to_int stands in for static_cast<int>(std::floor(x)) wherever points become voxels:
// it must agree everywhere, at integers, just beside them, at signed zeros, beyond 2^24 (where
// every float is an integer) and on random values of a map's range.
TEST(Voxel, FloorToIntIsStdFloor) {
  std::vector<float> xs = {0.f, -0.f, 0.5f, -0.5f, 1.f, -1.f, 0.99999994f, -0.99999994f,
                           1e-30f, -1e-30f, 16777216.f, -16777216.f, 16777218.f, -16777218.f,
                           2.1e9f, -2.1e9f};
  for (int k = -300; k <= 300; ++k) {
    const float f = static_cast<float>(k);
    xs.insert(xs.end(), {f, std::nextafter(f, -1e9f), std::nextafter(f, 1e9f)});
  }
  Rng rng(7);
  for (int i = 0; i < 100000; ++i) xs.push_back(static_cast<float>(rng.uniform(-500.0, 500.0)));
  for (const float x : xs) EXPECT_EQ(floor_to_int(x), static_cast<int>(std::floor(x))) << x;
}

}  // namespace
}  // namespace stepaside::perception
