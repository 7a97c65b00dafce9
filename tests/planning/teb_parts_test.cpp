// The pieces the Timed Elastic Band is built from: the obstacle field's gradient, the
// homotopy classes, the people's predictions along the band.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "planning/homotopy_detours.hpp"
#include "planning/teb_obstacle_term.hpp"
#include "planning/teb_people.hpp"
#include "test_maps.hpp"

namespace stepaside::planning {
namespace {

using Eigen::Vector2d;

TEST(TebObstacleField, AgreesWithTheDistanceFieldAndItsSlope) {
  OccupancyGrid map = test::open_map(-2, -2, 2, 2);
  test::fill(map, -0.3, -0.3, 0.3, 0.3);
  const DistanceField field(map);
  const double h = 1e-6;
  for (const Vector2d& p : {Vector2d(0.81, 0.13), Vector2d(-0.62, 0.77), Vector2d(0.013, -1.234), Vector2d(3.0, 0.4)}) {
    const teb::FieldSample s = teb::sample_field(field, p);
    EXPECT_NEAR(s.distance, field.distance(p), 1e-9) << p.transpose();
    // The gradient is the interpolant's own: a tiny finite difference reproduces it.
    const double gx = (field.distance(p + Vector2d(h, 0)) - field.distance(p - Vector2d(h, 0))) / (2 * h);
    const double gy = (field.distance(p + Vector2d(0, h)) - field.distance(p - Vector2d(0, h))) / (2 * h);
    EXPECT_NEAR(s.gradient.x(), gx, 1e-5) << p.transpose();
    EXPECT_NEAR(s.gradient.y(), gy, 1e-5) << p.transpose();
    // ... pointing away from the box.
    EXPECT_GT(s.gradient.dot(p), 0.0) << p.transpose();
  }
}

TEST(TebObstacleField, FreeMapsAndNaNGiveInfinityWithoutSlope) {
  const DistanceField free_field(test::open_map(0, 0, 1, 1));
  const teb::FieldSample s = teb::sample_field(free_field, {0.5, 0.5});
  EXPECT_TRUE(std::isinf(s.distance));
  EXPECT_EQ(s.gradient, Vector2d::Zero());
  OccupancyGrid map = test::open_map(0, 0, 1, 1);
  test::fill(map, 0.4, 0.4, 0.6, 0.6);
  const DistanceField field(map);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isinf(teb::sample_field(field, {nan, 0.5}).distance));
}

TEST(TebObstacleTerm, ResidualsAreTheTwoHinges) {
  OccupancyGrid map = test::open_map(-2, -2, 2, 2);
  test::fill(map, -2.0, -2.0, -1.0, 2.0);  // a wall at x <= -1
  const DistanceField field(map);
  const teb::ObstacleTerm term(field, 0.4, 0.6, 2.0, 1.0);
  double pose[3] = {-0.5, 0.0, 0.0};  // about 0.5 m from the wall: inside inflation only
  const double* params[] = {pose};
  double r[2], j[6];
  double* jacobians[] = {j};
  ASSERT_TRUE(term.Evaluate(params, r, jacobians));
  const double d = field.distance({-0.5, 0.0});
  EXPECT_EQ(r[0], 0.0);
  EXPECT_NEAR(r[1], 1.0 * (0.6 - d), 1e-12);
  EXPECT_LT(j[3], 0.0) << "moving away from the wall (+x) lowers the residual";
  pose[0] = 1.5;  // far away
  ASSERT_TRUE(term.Evaluate(params, r, jacobians));
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[1], 0.0);
}

TEST(HomotopyDetours, WindingTellsTheSides) {
  const Vector2d q(3.0, 0.0);
  const std::vector<Vector2d> left{{0, 0}, {3, 1}, {6, 0}}, left2{{0, 0}, {2, 2}, {5, 1}, {6, 0}};
  const std::vector<Vector2d> right{{0, 0}, {3, -1}, {6, 0}};
  const double wl = winding_angle(left, q), wl2 = winding_angle(left2, q), wr = winding_angle(right, q);
  EXPECT_NEAR(wl, -M_PI, 1e-9);
  EXPECT_NEAR(wr, M_PI, 1e-9);
  EXPECT_FALSE(distinct_class(wl, wl2));
  EXPECT_TRUE(distinct_class(wl, wr));
}

TEST(HomotopyDetours, DetourPointsCrossTheObstacleOrFail) {
  // A disc of radius 1 at the origin; march from just above its centre.
  const auto clearance = [](const Vector2d& p) { return p.norm() - 1.0; };
  const auto up = detour_point(clearance, {0.0, 0.1}, {0.0, 1.0}, 0.2, 3.0, 0.05);
  ASSERT_TRUE(up);
  EXPECT_NEAR(up->y(), 1.2, 0.051);
  const auto down = detour_point(clearance, {0.0, 0.1}, {0.0, -1.0}, 0.2, 3.0, 0.05);
  ASSERT_TRUE(down);
  EXPECT_NEAR(down->y(), -1.2, 0.051);
  EXPECT_FALSE(detour_point(clearance, {0.0, 0.1}, {0.0, -1.0}, 0.2, 1.0, 0.05)) << "beyond max_offset";
  EXPECT_FALSE(detour_point(clearance, {0.0, 0.1}, {0.0, 1.0}, 0.2, 3.0, 0.0)) << "no step";
}

TEST(TebPeople, InterpolatesAndExtrapolatesThePrediction) {
  PredictedPerson person;
  person.samples = {{1.0, {0.0, 0.0}, Eigen::Matrix2d::Identity() * 0.1},
                    {2.0, {1.0, 0.0}, Eigen::Matrix2d::Identity() * 0.3}};
  ASSERT_TRUE(usable(person));
  const auto mid = predicted_at(person, 1.5);
  EXPECT_NEAR(mid.mean.x(), 0.5, 1e-12);
  EXPECT_NEAR(mid.covariance(0, 0), 0.2, 1e-12);
  EXPECT_NEAR(predicted_at(person, 0.0).mean.x(), 0.0, 1e-12) << "before the first: the first";
  const auto later = predicted_at(person, 3.0);
  EXPECT_NEAR(later.mean.x(), 2.0, 1e-12) << "after the last: its velocity continued";
  EXPECT_NEAR(later.covariance(0, 0), 0.3, 1e-12);
  PredictedPerson standing;
  standing.samples = {{1.0, {4.0, 2.0}, Eigen::Matrix2d::Identity()}};
  EXPECT_EQ(predicted_at(standing, 7.0).mean, Vector2d(4.0, 2.0));
  EXPECT_TRUE(predicted_until(standing, 100.0, 0.0)) << "a standing person stays";
  EXPECT_TRUE(predicted_until(person, 2.0, 0.0));
  EXPECT_FALSE(predicted_until(person, 2.1, 0.0)) << "nothing is known past the horizon";
  EXPECT_TRUE(predicted_until(person, 2.4, 0.5));
  EXPECT_FALSE(usable(PredictedPerson{}));
}

}  // namespace
}  // namespace stepaside::planning
