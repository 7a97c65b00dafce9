#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/random.hpp"

namespace stepaside::sim {
namespace {

constexpr double kTol = 1e-9;

void expect_vec_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol) {
  EXPECT_LT((actual - expected).norm(), tol) << actual.transpose() << " vs " << expected.transpose();
}

// 20 x 20 cells of 0.1 m from the origin with one occupied cell: x in [1.0, 1.1], y in [0.5, 0.6].
StaticWorld one_cell_world(double wall_height) {
  OccupancyGrid map(20, 20, 0.1, {0.0, 0.0});
  map.at(10, 5) = OccupancyGrid::kOccupied;
  return StaticWorld(map, wall_height, {}, {});
}

TEST(StaticWorld, TiltedRayHitsFloorAtAnalyticRange) {
  const StaticWorld world;
  const Eigen::Vector3d dir = Eigen::Vector3d(3.0, 1.0, -0.5).normalized();
  const auto hit = world.cast({0.0, 0.0, 0.4}, dir, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 0.4 / 0.5 * std::sqrt(3.0 * 3.0 + 1.0 + 0.25), kTol);
  expect_vec_near(hit->normal, Eigen::Vector3d::UnitZ(), kTol);
  EXPECT_EQ(hit->label, kLabelStatic);
  // Beyond max_range there is no return.
  EXPECT_FALSE(world.cast({0.0, 0.0, 0.4}, dir, hit->range - 0.01));
}

TEST(StaticWorld, RayMissingEverythingReturnsNothing) {
  const StaticWorld world = one_cell_world(2.0);
  EXPECT_FALSE(world.cast({0.5, 0.5, 0.5}, Eigen::Vector3d(0.0, 0.6, 0.8), 100.0));  // climbs away
  EXPECT_FALSE(world.cast({0.5, 0.2, 0.5}, Eigen::Vector3d::UnitX(), 100.0));        // beside the wall
}

TEST(StaticWorld, WallCellFacesHaveRightRangeAndNormal) {
  const StaticWorld world = one_cell_world(2.0);
  struct Case {
    Eigen::Vector3d origin, dir;
    double range;
    Eigen::Vector3d normal;
  };
  const Case cases[] = {
      {{0.2, 0.55, 0.5}, Eigen::Vector3d::UnitX(), 0.8, -Eigen::Vector3d::UnitX()},
      {{1.9, 0.52, 1.5}, -Eigen::Vector3d::UnitX(), 0.8, Eigen::Vector3d::UnitX()},
      {{1.05, 0.0, 0.3}, Eigen::Vector3d::UnitY(), 0.5, -Eigen::Vector3d::UnitY()},
      {{1.02, 1.7, 0.3}, -Eigen::Vector3d::UnitY(), 1.1, Eigen::Vector3d::UnitY()},
      // Diagonal in the plane: crosses x = 1.0 at y = 0.55 (the west face), 0.5 m along x.
      {{0.5, 0.05, 1.0}, Eigen::Vector3d(1.0, 1.0, 0.0).normalized(), 0.5 * std::sqrt(2.0),
       -Eigen::Vector3d::UnitX()},
      // From above, onto the top of the wall.
      {{1.05, 0.55, 3.0}, -Eigen::Vector3d::UnitZ(), 1.0, Eigen::Vector3d::UnitZ()},
  };
  for (const Case& c : cases) {
    const auto hit = world.cast(c.origin, c.dir, 10.0);
    ASSERT_TRUE(hit) << c.origin.transpose();
    EXPECT_NEAR(hit->range, c.range, kTol) << c.origin.transpose();
    expect_vec_near(hit->normal, c.normal, kTol);
  }
}

TEST(StaticWorld, RayPassesOverALowWall) {
  const StaticWorld world = one_cell_world(1.0);
  EXPECT_FALSE(world.cast({0.2, 0.55, 1.2}, Eigen::Vector3d::UnitX(), 10.0));
  // Descending gently: over the wall top (z = 1.11 at x = 1.1) and down onto the floor beyond.
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.0, -0.1).normalized();
  const auto hit = world.cast({0.2, 0.55, 1.2}, dir, 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 12.0 * std::sqrt(1.01), kTol);
  expect_vec_near(hit->normal, Eigen::Vector3d::UnitZ(), kTol);
  // The same ray onto a taller wall hits its face.
  const auto wall = one_cell_world(1.2).cast({0.2, 0.55, 1.2}, dir, 100.0);
  ASSERT_TRUE(wall);
  EXPECT_NEAR(wall->range, 0.8 * std::sqrt(1.01), kTol);
  expect_vec_near(wall->normal, -Eigen::Vector3d::UnitX(), kTol);
}

TEST(StaticWorld, YawedBoxEntryFace) {
  Box box;
  box.center = {3.0, 0.0, 0.5};
  box.size = {1.0, 2.0, 1.0};
  box.yaw = M_PI / 4;
  const StaticWorld world({}, 2.0, {box}, {});
  // Along +x the ray meets the box's -u face (half-length 0.5) at |x - 3| = 0.5 / cos(45 deg).
  const auto hit = world.cast({0.0, 0.0, 0.5}, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 3.0 - 0.5 * std::sqrt(2.0), kTol);
  expect_vec_near(hit->normal, -Eigen::Vector3d(1.0, 1.0, 0.0).normalized(), kTol);
  // Above the box the ray goes on.
  EXPECT_FALSE(world.cast({0.0, 0.0, 1.01}, Eigen::Vector3d::UnitX(), 10.0));
  // Starting inside counts as a hit at range 0.
  const auto inside = world.cast(box.center, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->range, 0.0);
}

TEST(StaticWorld, CylinderSideAndTop) {
  Cylinder cyl;
  cyl.center = {5.0, 0.0};
  cyl.radius = 0.5;
  cyl.height = 1.0;
  const StaticWorld world({}, 2.0, {}, {cyl});
  const auto side = world.cast({0.0, 0.0, 0.5}, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->range, 4.5, kTol);
  expect_vec_near(side->normal, -Eigen::Vector3d::UnitX(), kTol);
  // Off-axis: meets the circle at y = 0.3, x = 5 - 0.4.
  const auto off = world.cast({0.0, 0.3, 0.5}, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->range, 4.6, kTol);
  expect_vec_near(off->normal, Eigen::Vector3d(-0.8, 0.6, 0.0), kTol);
  // Onto the top cap, at 45 degrees.
  const Eigen::Vector3d down = Eigen::Vector3d(1.0, 0.0, -1.0).normalized();
  const auto top = world.cast({4.0, 0.1, 2.0}, down, 10.0);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->range, std::sqrt(2.0), kTol);
  expect_vec_near(top->normal, Eigen::Vector3d::UnitZ(), kTol);
  // A ray over the top lands on the floor behind it.
  const auto over = world.cast({0.0, 0.0, 1.1}, Eigen::Vector3d(1.0, 0.0, -0.01).normalized(), 200.0);
  ASSERT_TRUE(over);
  EXPECT_NEAR(over->range, 110.0 * std::sqrt(1.0001), 1e-6);
  expect_vec_near(over->normal, Eigen::Vector3d::UnitZ(), kTol);
  EXPECT_NE(over->reflectivity, side->reflectivity);
}

// Brute force: every occupied cell as an axis-aligned box [cell] x [0, wall_height], plus the floor.
double brute_force_range(const OccupancyGrid& map, double wall_height, const Eigen::Vector3d& o,
                         const Eigen::Vector3d& d, double max_range) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double best = kInf;
  if (d.z() < 0.0) best = -o.z() / d.z();
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      if (!map.occupied(c, r)) continue;
      const Eigen::Vector3d lo(map.origin.x() + c * map.resolution, map.origin.y() + r * map.resolution, 0.0);
      const Eigen::Vector3d hi = lo + Eigen::Vector3d(map.resolution, map.resolution, wall_height);
      double enter = -kInf, leave = kInf;
      for (int i = 0; i < 3; ++i) {
        if (d[i] == 0.0) {
          if (o[i] < lo[i] || o[i] > hi[i]) enter = kInf;
          continue;
        }
        const double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
        enter = std::max(enter, std::min(a, b));
        leave = std::min(leave, std::max(a, b));
      }
      if (enter <= leave && enter > 0.0) best = std::min(best, enter);
    }
  }
  return best <= max_range ? best : kInf;
}

TEST(StaticWorld, GridTraversalMatchesBruteForceOnRandomMaps) {
  Rng rng(42);
  int hits = 0;
  for (int trial = 0; trial < 30; ++trial) {
    // Dense maps exercise single-cell steps, sparse ones the jumps across free squares.
    const int w = 10 + static_cast<int>(rng.uniform() * 70), h = 10 + static_cast<int>(rng.uniform() * 70);
    OccupancyGrid map(w, h, rng.uniform(0.05, 0.3), {rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)});
    const double density = trial % 3 == 0 ? 0.1 : trial % 3 == 1 ? 0.01 : 0.002;
    for (auto& cell : map.cells)
      cell = rng.uniform() < density ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
    const double wall_height = rng.uniform(0.5, 2.5);
    const StaticWorld world(map, wall_height, {}, {});
    const Eigen::Vector2d lo = map.origin - Eigen::Vector2d(1.0, 1.0);
    const Eigen::Vector2d hi = map.extent_max() + Eigen::Vector2d(1.0, 1.0);
    for (int ray = 0; ray < 200; ++ray) {
      // Origins outside solids (in a free cell or off the grid), from below to above the walls.
      Eigen::Vector3d o(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), rng.uniform(0.05, 3.0));
      const auto cell = map.cell_of(o.head<2>());
      if (cell && map.occupied(cell->x(), cell->y()) && o.z() <= wall_height) continue;
      Eigen::Vector3d d(rng.normal(), rng.normal(), 0.5 * rng.normal());
      d.normalize();
      const double max_range = rng.uniform(0.5, 15.0);
      const double expected = brute_force_range(map, wall_height, o, d, max_range);
      const auto hit = world.cast(o, d, max_range);
      ASSERT_EQ(hit.has_value(), std::isfinite(expected)) << "trial " << trial << " ray " << ray;
      if (!hit) continue;
      ++hits;
      ASSERT_NEAR(hit->range, expected, 1e-9) << "trial " << trial << " ray " << ray;
      // The normal belongs to the face the hit lies on and faces the ray.
      EXPECT_LT(hit->normal.dot(d), 0.0);
    }
  }
  EXPECT_GT(hits, 1500);
}

TEST(StaticWorld, CullingBySegmentKeepsEveryHitOfRaysFromIt) {
  // Many small shapes all around, long rotated boxes that reach past the segment, and rays from
  // anywhere on a sensor path (a fast robot's 0.1 s): culling may only drop shapes a ray misses.
  Rng rng(7);
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  for (int i = 0; i < 30; ++i) {
    Box b;
    b.center = {rng.uniform(-12.0, 12.0), rng.uniform(-12.0, 12.0), rng.uniform(0.2, 1.5)};
    b.size = {rng.uniform(0.1, i % 5 == 0 ? 15.0 : 1.5), rng.uniform(0.1, 1.5), rng.uniform(0.3, 3.0)};
    b.yaw = rng.uniform(-M_PI, M_PI);
    boxes.push_back(b);
    cylinders.push_back({{rng.uniform(-12.0, 12.0), rng.uniform(-12.0, 12.0)}, rng.uniform(0.05, 0.8),
                         rng.uniform(0.3, 4.0)});
  }
  const StaticWorld world(OccupancyGrid{}, 2.0, boxes, cylinders);
  int hits = 0, shapes_tested = 0;
  for (int sweep = 0; sweep < 40; ++sweep) {
    const Eigen::Vector3d from(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), 0.4);
    const Eigen::Vector3d to = from + Eigen::Vector3d(rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), 0.0);
    const ShapeCulling culling = world.cull(from, to);
    for (int o = 0; o < 8; ++o) shapes_tested += static_cast<int>(culling.boxes[o].size() + culling.cylinders[o].size());
    for (int ray = 0; ray < 500; ++ray) {
      const Eigen::Vector3d origin = from + rng.uniform() * (to - from);
      const Eigen::Vector3d dir = Eigen::Vector3d(rng.normal(), rng.normal(), 0.3 * rng.normal()).normalized();
      const auto all = world.cast(origin, dir, 40.0);
      const auto culled = world.cast(origin, dir, 40.0, culling);
      ASSERT_EQ(all.has_value(), culled.has_value()) << "sweep " << sweep << " ray " << ray;
      if (!all) continue;
      ASSERT_EQ(all->range, culled->range) << "sweep " << sweep << " ray " << ray;
      ASSERT_EQ(all->reflectivity, culled->reflectivity);
      if (std::abs(all->normal.z()) < 0.5) ++hits;  // on a side face: a shape, not the floor
    }
  }
  EXPECT_GT(hits, 2000);  // many rays end on a shape
  // And it does cull: an octant lists well under all 60 shapes on average.
  EXPECT_LT(shapes_tested, 40 * 8 * 30);
}

TEST(StaticWorld, FootprintAndDistanceIncludeBoxesAndCylinders) {
  Box box;
  box.center = {2.0, 1.0, 0.4};
  box.size = {0.6, 0.3, 0.8};
  box.yaw = 0.3;
  Cylinder cyl;
  cyl.center = {-1.0, 0.0};
  cyl.radius = 0.2;
  const StaticWorld world({}, 2.0, {box}, {cyl});  // no map: a grid is made around the shapes
  const OccupancyGrid& fp = world.footprint();
  ASSERT_FALSE(fp.empty());
  EXPECT_DOUBLE_EQ(fp.resolution, 0.05);
  EXPECT_TRUE(fp.cell_of({-1.0 - 1.9, 0.0}));  // margin around the shapes
  EXPECT_TRUE(fp.cell_of({2.0 + 1.9, 1.0}));
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(2.0, 1.0), Eigen::Vector2d(-1.0, 0.19)}) {
    const auto c = fp.cell_of(p);
    ASSERT_TRUE(c);
    EXPECT_TRUE(fp.occupied(c->x(), c->y())) << p.transpose();
  }
  EXPECT_NEAR(world.distance_field().distance({-1.0, 1.0}), 0.8, 0.06);
  EXPECT_NEAR(world.distance_field().distance({2.0, 1.0}), 0.0, 1e-6);

  // With a map, the footprint has the map's geometry and keeps its walls.
  OccupancyGrid map(40, 40, 0.1, {0.0, 0.0});
  map.at(0, 0) = OccupancyGrid::kOccupied;
  const StaticWorld mapped(map, 2.0, {box}, {});
  EXPECT_EQ(mapped.footprint().width, 40);
  EXPECT_TRUE(mapped.footprint().occupied(0, 0));
  EXPECT_TRUE(mapped.footprint().occupied(20, 10));
}

TEST(StaticWorld, DiscCollision) {
  OccupancyGrid map(20, 20, 0.1, {0.0, 0.0});
  map.at(10, 5) = OccupancyGrid::kOccupied;  // x in [1.0, 1.1], y in [0.5, 0.6]
  Box box;
  box.center = {0.5, 1.5, 0.5};
  box.size = {0.2, 0.2, 1.0};
  Cylinder cyl;
  cyl.center = {1.5, 1.5};
  cyl.radius = 0.1;
  const StaticWorld world(map, 2.0, {box}, {cyl});
  EXPECT_TRUE(world.disc_collides({0.8, 0.55}, 0.21));
  EXPECT_FALSE(world.disc_collides({0.8, 0.55}, 0.19));
  EXPECT_TRUE(world.disc_collides({0.5, 1.2}, 0.21));
  EXPECT_FALSE(world.disc_collides({0.5, 1.2}, 0.19));
  EXPECT_TRUE(world.disc_collides({1.5, 1.2}, 0.21));
  EXPECT_FALSE(world.disc_collides({1.5, 1.2}, 0.19));
}

TEST(StaticWorld, CeilingClosesTheSkyIndoors) {
  const StaticWorld open(OccupancyGrid(), 2.0, {}, {});
  const StaticWorld indoors(OccupancyGrid(), 2.0, {}, {}, 2.5);
  const Eigen::Vector3d origin(0.0, 0.0, 0.5);
  const Eigen::Vector3d up45 = Eigen::Vector3d(1.0, 0.0, 1.0).normalized();
  EXPECT_FALSE(open.cast(origin, up45, 40.0).has_value());
  const auto hit = indoors.cast(origin, up45, 40.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range, 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(hit->normal.z(), -1.0, 1e-12);
  EXPECT_EQ(hit->label, kLabelStatic);
  // Downward rays still meet the floor first; a ray beyond range meets nothing.
  EXPECT_NEAR(indoors.cast(origin, -up45, 40.0)->range, 0.5 * std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(indoors.cast(origin, up45, 2.0).has_value());
}

}  // namespace
}  // namespace stepaside::sim
