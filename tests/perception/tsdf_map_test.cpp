#include "perception/tsdf_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "core/random.hpp"

namespace stepaside::perception {
namespace {

PosedCloud one_ray(const Eigen::Vector3f& origin, const Eigen::Vector3f& point) {
  PosedCloud c;
  c.points = {point};
  c.origins = {origin};
  return c;
}

// A ray along +x from the centre of voxel (0, 0, 0): voxel k has its centre at 0.1 + 0.2 k, so
// its projective signed distance to a surface at x_s is x_s - 0.1 - 0.2 k.
TEST(TsdfMap, SingleRayFollowsEquationsOneAndTwo) {
  TsdfMap map;  // voxel 0.2 m, truncation 0.4 m
  const Eigen::Vector3f o(0.1f, 0.1f, 0.1f);
  const float xs1 = 3.05f, xs2 = 2.85f;
  map.integrate(one_ray(o, {xs1, 0.1f, 0.1f}), 0);
  map.integrate(one_ray(o, {xs2, 0.1f, 0.1f}), 1);

  auto sdf = [](float xs, int k) { return xs - 0.1f - 0.2f * static_cast<float>(k); };
  auto tsdf = [](float s) { return std::clamp(s, -0.4f, 0.4f); };  // equation 1
  for (int k = 0; k <= 20; ++k) {
    const Voxel* v = map.voxel({k, 0, 0});
    ASSERT_NE(v, nullptr) << k;
    const float s1 = sdf(xs1, k), s2 = sdf(xs2, k);
    // Equation 2 with unit weights: observed twice -> mean, once -> the value, never -> empty.
    // A voxel more than tau behind a surface is not observed by that ray.
    const bool seen1 = s1 >= -0.4f, seen2 = s2 >= -0.4f;
    const float expected_weight = static_cast<float>(seen1) + static_cast<float>(seen2);
    EXPECT_FLOAT_EQ(v->weight, expected_weight) << k;
    if (seen1 && seen2) {
      EXPECT_NEAR(v->tsdf, 0.5f * (tsdf(s1) + tsdf(s2)), 1e-5f) << k;
    } else if (seen1) {
      EXPECT_NEAR(v->tsdf, tsdf(s1), 1e-5f) << k;
    }
  }
  // Voxel 16 (centre 3.3) is within tau behind the first surface, not the second.
  EXPECT_FLOAT_EQ(map.voxel({16, 0, 0})->weight, 1.f);
  EXPECT_NEAR(map.voxel({16, 0, 0})->tsdf, -0.25f, 1e-5f);
  EXPECT_FLOAT_EQ(map.voxel({17, 0, 0})->weight, 0.f);
  // Free space far from the surface holds +tau.
  EXPECT_NEAR(map.voxel({3, 0, 0})->tsdf, 0.4f, 1e-6f);
}

TEST(TsdfMap, WeightIsCappedAndTheValueStillMoves) {
  TsdfConfig cfg;
  cfg.max_weight = 2.0;
  TsdfMap map(cfg);
  const Eigen::Vector3f o(0.1f, 0.1f, 0.1f);
  // Voxel 10 (centre 2.1): surface at 2.1 -> sdf 0, then surface at 2.3 -> sdf 0.2.
  float expected = 0.f, w = 0.f;
  for (int f = 0; f < 6; ++f) {
    const float xs = f < 3 ? 2.1f : 2.3f;
    map.integrate(one_ray(o, {xs, 0.1f, 0.1f}), f);
    expected = (expected * w + (xs - 2.1f)) / (w + 1.f);
    w = std::min(w + 1.f, 2.f);
  }
  EXPECT_FLOAT_EQ(map.voxel({10, 0, 0})->weight, 2.f);
  EXPECT_NEAR(map.voxel({10, 0, 0})->tsdf, expected, 1e-5f);
}

// Whether the segment [a, b] meets the axis-aligned cube [lo, lo + edge]^3 grown by `eps`
// (slab test).
bool segment_meets_cube(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& lo,
                        float edge, float eps) {
  float s0 = 0.f, s1 = 1.f;
  for (int k = 0; k < 3; ++k) {
    const float d = b[k] - a[k], l = lo[k] - eps, h = lo[k] + edge + eps;
    if (std::abs(d) < 1e-12f) {
      if (a[k] < l || a[k] > h) return false;
      continue;
    }
    float e0 = (l - a[k]) / d, e1 = (h - a[k]) / d;
    if (e0 > e1) std::swap(e0, e1);
    s0 = std::max(s0, e0);
    s1 = std::min(s1, e1);
  }
  return s0 <= s1;
}

// The integer traversal visits exactly the voxels the ray passes through: every voxel a dense
// sampling of the segment meets is observed, and nothing off the segment is.
TEST(TsdfMap, ObliqueRaysVisitExactlyTheVoxelsTheyCross) {
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    TsdfMap map;
    const Eigen::Vector3f o(static_cast<float>(rng.uniform(-1.0, 1.0)),
                            static_cast<float>(rng.uniform(-1.0, 1.0)),
                            static_cast<float>(rng.uniform(0.0, 1.0)));
    Eigen::Vector3f dir(static_cast<float>(rng.normal()), static_cast<float>(rng.normal()),
                        static_cast<float>(rng.normal()));
    dir.normalize();
    const float range = static_cast<float>(rng.uniform(1.0, 15.0));
    map.integrate(one_ray(o, o + range * dir), trial);

    const Eigen::Vector3f end = o + (range + 0.4f) * dir;
    std::set<std::tuple<int, int, int>> sampled;
    for (float s = 0.f; s <= 1.f; s += 2e-5f) {
      const VoxelIndex v = map.index_of(o + s * (end - o));
      // Voxels whose centre projects more than tau behind the surface are not part of the band.
      const float along = (voxel_center(v, 0.2f) - o).dot(dir);
      if (range - along >= -0.4f) sampled.insert({v.x(), v.y(), v.z()});
    }
    int observed = 0;
    map.blocks().for_each_block([&](const Block& b) {
      for (int i = 0; i < static_cast<int>(b.voxels.size()); ++i) {
        if (b.voxels[i].weight == 0.f) continue;
        ++observed;
        const VoxelIndex v = map.blocks().voxel_of(b.index, i);
        EXPECT_TRUE(segment_meets_cube(o, end, v.cast<float>() * 0.2f, 0.2f, 1e-4f));
        EXPECT_GE(range - (voxel_center(v, 0.2f) - o).dot(dir), -0.4f - 1e-5f);
      }
    });
    for (const auto& [x, y, z] : sampled) {
      const Voxel* v = map.voxel({x, y, z});
      ASSERT_NE(v, nullptr);
      EXPECT_GT(v->weight, 0.f) << "trial " << trial << " voxel " << x << " " << y << " " << z;
    }
    // Corner-clipped voxels may escape the sampling, never more than a few.
    EXPECT_GE(observed, static_cast<int>(sampled.size()));
    EXPECT_LE(observed, static_cast<int>(sampled.size()) + 2) << "trial " << trial;
  }
}

// A surface that disappears is carved away by later rays through where it was.
TEST(TsdfMap, FreeSpaceIsCarvedWhereASurfaceWas) {
  TsdfMap map;
  const Eigen::Vector3f o(0.1f, 0.1f, 0.5f);
  const VoxelIndex wall = map.index_of({5.1f, 0.1f, 0.5f});
  for (int f = 0; f < 5; ++f) map.integrate(one_ray(o, {5.1f, 0.1f, 0.5f}), f);
  EXPECT_LT(std::abs(map.voxel(wall)->tsdf), 0.05f);
  // The wall is gone: the ray now ends 5 m farther.
  for (int f = 5; f < 40; ++f) map.integrate(one_ray(o, {10.1f, 0.1f, 0.5f}), f);
  EXPECT_GT(map.voxel(wall)->tsdf, 0.3f);  // free again (above the occupancy threshold)
}

TEST(TsdfMap, ReturnsBeyondMaxRangeCarveFreeSpaceUpToIt) {
  TsdfMap map;  // max range 20 m
  const Eigen::Vector3f o(0.1f, 0.1f, 0.1f);
  map.integrate(one_ray(o, {30.1f, 0.1f, 0.1f}), 0);
  for (int k = 0; k < 100; ++k) {  // voxels with centres up to 19.9 m away
    const Voxel* v = map.voxel({k, 0, 0});
    ASSERT_NE(v, nullptr);
    EXPECT_FLOAT_EQ(v->weight, 1.f) << k;
    EXPECT_FLOAT_EQ(v->tsdf, 0.4f) << k;
  }
  const Voxel* beyond = map.voxel({101, 0, 0});
  EXPECT_TRUE(beyond == nullptr || beyond->weight == 0.f);
  // No surface anywhere: the return at 30 m is not trusted.
  const Voxel* far = map.voxel(map.index_of({30.1f, 0.1f, 0.1f}));
  EXPECT_TRUE(far == nullptr || far->weight == 0.f);
}

TEST(TsdfMap, PointsInsideMinRangeAreIgnored) {
  TsdfMap map;  // min range 0.5 m
  map.integrate(one_ray({0.1f, 0.1f, 0.1f}, {0.5f, 0.1f, 0.1f}), 0);
  EXPECT_EQ(map.blocks().block_count(), 0u);
}

// Many rays of one frame through the same voxels near the sensor: each voxel is carved once per
// frame (the rays that run into already carved space stop), the surfaces all get their band.
TEST(TsdfMap, ConvergingRaysCarveEachVoxelOncePerFrame) {
  TsdfMap map;
  PosedCloud c;
  const Eigen::Vector3f o(0.1f, 0.1f, 0.5f);
  for (int i = 0; i < 200; ++i) {
    const float a = 0.002f * static_cast<float>(i);  // a fan of rays 0.1 deg apart
    c.origins.push_back(o);
    c.points.push_back(o + 8.f * Eigen::Vector3f(std::cos(a), std::sin(a), 0.f));
  }
  map.integrate(c, 0);
  EXPECT_FLOAT_EQ(map.voxel(map.index_of(o + Eigen::Vector3f(1.f, 0.f, 0.f)))->weight, 1.f);
  for (const auto& p : c.points) {
    const Voxel* v = map.voxel(map.index_of(p));
    ASSERT_NE(v, nullptr);
    EXPECT_GE(v->weight, 1.f);
    EXPECT_LT(std::abs(v->tsdf), 0.2f);
  }
}

// Rays of one frame that end in one voxel would walk back through the same voxels: with
// end_subsampling 1 only the first is cast; with 0 every one is.
TEST(TsdfMap, RaysEndingInOneVoxelAreCastOnce) {
  PosedCloud c;
  const Eigen::Vector3f o(0.1f, 0.1f, 0.5f);
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(5.02f, 0.05f, 0.45f), Eigen::Vector3f(5.15f, 0.12f, 0.55f),
                                   Eigen::Vector3f(5.1f, 1.1f, 0.5f)}) {
    c.origins.push_back(o);
    c.points.push_back(p);
  }
  TsdfConfig cfg;
  cfg.end_subsampling = 1;
  TsdfMap once(cfg);
  once.integrate(c, 0);
  EXPECT_EQ(once.rays_cast(), 2u);
  EXPECT_EQ(once.rays_subsampled(), 1u);
  for (const auto& p : c.points) EXPECT_GE(once.voxel(once.index_of(p))->weight, 1.f);
  // The next frame starts afresh.
  once.integrate(c, 1);
  EXPECT_EQ(once.rays_cast(), 2u);

  cfg.end_subsampling = 0;
  TsdfMap every(cfg);
  every.integrate(c, 0);
  EXPECT_EQ(every.rays_cast(), 3u);
  EXPECT_EQ(every.rays_subsampled(), 0u);
  EXPECT_FLOAT_EQ(every.voxel(every.index_of(c.points[0]))->weight, 2.f);
}

// Memory stays bounded around the sensor: driving 200 m leaves only the blocks near the end.
TEST(TsdfMap, BlocksBeyondTheKeepRadiusAreDropped) {
  TsdfMap map;  // keep radius 25 m
  std::size_t most = 0;
  for (int f = 0; f < 200; ++f) {
    const Eigen::Vector3f o(static_cast<float>(f), 0.f, 0.5f);
    PosedCloud c;
    for (int i = 0; i < 36; ++i) {
      const float a = static_cast<float>(i) * 0.1745f;
      c.origins.push_back(o);
      c.points.push_back(o + 15.f * Eigen::Vector3f(std::cos(a), std::sin(a), -0.03f));
    }
    map.integrate(c, f);
    most = std::max(most, map.blocks().block_count());
  }
  const float block = 1.6f;
  EXPECT_LE(most, static_cast<std::size_t>(3.1416f * 26.f * 26.f / (block * block) * 2.f));
  EXPECT_EQ(map.voxel(map.index_of({10.f, 0.f, 0.5f})), nullptr);  // 189 m behind
  EXPECT_NE(map.voxel(map.index_of({195.f, 0.f, 0.5f})), nullptr);
  map.blocks().for_each_block([&](const Block& b) {
    const Eigen::Vector3f centre = (b.index.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * block;
    EXPECT_LE((centre - Eigen::Vector3f(199.f, 0.f, 0.5f)).norm(), 25.f + 1e-3f);
  });
}

TEST(TsdfMap, SmallVoxelsWork) {
  TsdfConfig cfg;
  cfg.voxel_size = 0.1;
  cfg.truncation = 0.2;
  TsdfMap map(cfg);
  map.integrate(one_ray({0.05f, 0.05f, 0.05f}, {2.05f, 0.05f, 0.05f}), 0);
  EXPECT_NEAR(map.voxel({20, 0, 0})->tsdf, 0.f, 1e-5f);
  EXPECT_NEAR(map.voxel({19, 0, 0})->tsdf, 0.1f, 1e-5f);
  EXPECT_NEAR(map.voxel({5, 0, 0})->tsdf, 0.2f, 1e-6f);
}

TEST(TsdfMap, RejectsInconsistentConfig) {
  TsdfConfig cfg;
  cfg.voxels_per_side = 6;
  EXPECT_THROW(TsdfMap{cfg}, std::invalid_argument);
  cfg = {};
  cfg.keep_radius = 15.0;
  EXPECT_THROW(TsdfMap{cfg}, std::invalid_argument);
  cfg = {};
  cfg.truncation = 0.1;
  EXPECT_THROW(TsdfMap{cfg}, std::invalid_argument);
  cfg = {};
  cfg.end_subsampling = -1;
  EXPECT_THROW(TsdfMap{cfg}, std::invalid_argument);
  cfg = {};
  cfg.max_weight = 70000.0;  // more than a voxel's 16-bit count
  EXPECT_THROW(TsdfMap{cfg}, std::invalid_argument);
}

// Voxels keep frames in 16 bits relative to their block (Block::prepare_stamps). Frames a
// multiple of 65536 apart must not look alike: a ray of a later frame would take the voxels
// its predecessor carved for carved in this frame and stop after max_ray_collisions of them.
TEST(TsdfMap, FramesFarApartNeverLookLikeTheSameFrame) {
  TsdfMap map;
  const Eigen::Vector3f o(0.1f, 0.1f, 0.1f);
  const std::vector<std::int32_t> frames = {0, 65536, 131072, 131073, 2 * 65536 + 40000, 1000000};
  for (std::int32_t f : frames) map.integrate(one_ray(o, {5.1f, 0.1f, 0.1f}), f);
  for (int k = 0; k <= 26; ++k) EXPECT_FLOAT_EQ(map.voxel({k, 0, 0})->weight, 6.f) << k;
}

}  // namespace
}  // namespace stepaside::perception
