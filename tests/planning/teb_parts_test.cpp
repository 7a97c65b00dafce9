// The pieces the Timed Elastic Band is built from: the obstacle field's gradient, the
// homotopy classes, the people's predictions along the band.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "planning/homotopy_detours.hpp"
#include "planning/teb_obstacle_term.hpp"
#include "planning/teb_people.hpp"
#include "planning/teb_people_term.hpp"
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

TEST(TebFootprint, CirclesCoverTheTrunkAndStickOutLessTheMoreThereAre) {
  const teb::Footprint two = teb::Footprint::covering(0.65, 0.30, 2);
  ASSERT_EQ(two.offsets.size(), 2u);
  EXPECT_NEAR(two.offsets[0], -0.1625, 1e-12);
  EXPECT_NEAR(two.offsets[1], 0.1625, 1e-12);
  EXPECT_NEAR(two.radius, std::hypot(0.1625, 0.15), 1e-12);  // TEB's two_circles for the Go1: 0.22 m
  const teb::Footprint four = teb::Footprint::covering(0.65, 0.30, 4);
  EXPECT_NEAR(four.radius, std::hypot(0.08125, 0.15), 1e-12);
  EXPECT_NEAR(four.reach(), 0.24375, 1e-12);
  EXPECT_LT(four.radius - 0.15, 0.025) << "four circles stick out about 2 cm beyond the trunk's sides";
  // Every corner and every point of the sides is inside some circle.
  const auto centres = four.centres({1.0, 2.0, 0.3});
  const Eigen::Rotation2Dd rot(0.3);
  for (double x = -0.325; x <= 0.325 + 1e-9; x += 0.01)
    for (const double y : {-0.15, 0.15}) {
      const Vector2d p = Vector2d(1.0, 2.0) + rot * Vector2d(x, y);
      double nearest = 1e9;
      for (const Vector2d& c : centres) nearest = std::min(nearest, (p - c).norm());
      EXPECT_LE(nearest, four.radius + 1e-9) << x << " " << y;
    }
  EXPECT_THROW(teb::Footprint::covering(0.65, 0.30, 0), std::invalid_argument);
  EXPECT_THROW(teb::Footprint::covering(0.0, 0.30, 2), std::invalid_argument);
}

TEST(TebObstacleTerm, ResidualsAreTheTwoHingesOfEachFootprintCircle) {
  OccupancyGrid map = test::open_map(-2, -2, 2, 2);
  test::fill(map, -2.0, -2.0, -1.0, 2.0);  // a wall at x <= -1
  const DistanceField field(map);
  const teb::Footprint footprint{{-0.2, 0.2}, 0.1};
  const teb::ObstacleTerm term(field, footprint, 0.3, 0.5, 2.0, 1.0);
  ASSERT_EQ(term.num_residuals(), 4);
  // Side-on to the wall, 0.5 m from it (0.4 m from the circles): both inside inflation only.
  double pose[3] = {-0.5, 0.0, M_PI / 2};
  const double* params[] = {pose};
  double r[4], j[12];
  double* jacobians[] = {j};
  ASSERT_TRUE(term.Evaluate(params, r, jacobians));
  const double d = field.distance({-0.5, 0.0});
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(r[2 * k], 0.0);
    EXPECT_NEAR(r[2 * k + 1], 1.0 * (0.5 - (field.distance({-0.5, k == 0 ? -0.2 : 0.2}) - 0.1)), 1e-12);
    EXPECT_LT(j[6 * k + 3], 0.0) << "moving away from the wall (+x) lowers the residual";
  }
  EXPECT_NEAR(r[1], 0.6 - d, 0.02);
  // Facing the wall at the same place: the front circle is 0.2 m nearer, inside min_dist.
  pose[2] = M_PI;
  ASSERT_TRUE(term.Evaluate(params, r, jacobians));
  EXPECT_GT(r[2], 0.0);
  EXPECT_EQ(r[0], 0.0) << "the rear circle is 0.6 m from the wall";
  // The heading's slope agrees with a finite difference: turning side-on frees the front.
  const double h = 1e-6;
  double r_plus[4];
  pose[2] = M_PI - 0.3;
  ASSERT_TRUE(term.Evaluate(params, r, jacobians));
  const double slope = j[6 + 2];
  pose[2] += h;
  ASSERT_TRUE(term.Evaluate(params, r_plus, nullptr));
  EXPECT_NEAR((r_plus[2] - r[2]) / h, slope, 0.05 * std::abs(slope) + 1e-6);
  EXPECT_GT(slope, 0.0) << "turning back toward facing the wall (theta -> pi) raises it";
  pose[0] = 1.5;  // far away
  ASSERT_TRUE(term.Evaluate(params, r, jacobians));
  for (const double x : r) EXPECT_EQ(x, 0.0);
}

TEST(TebObstacleTerm, FootprintDistanceIsFromTheNearerCirclesSurface) {
  OccupancyGrid map = test::open_map(-2, -2, 2, 2);
  test::fill(map, -2.0, -2.0, -1.0, 2.0);
  const DistanceField field(map);
  const teb::Footprint footprint{{-0.2, 0.2}, 0.1};
  const double side_on = teb::footprint_distance(field, {-0.5, 0.0, M_PI / 2}, footprint);
  const double facing = teb::footprint_distance(field, {-0.5, 0.0, M_PI}, footprint);
  EXPECT_NEAR(side_on, field.distance({-0.5, 0.0}) - 0.1, 0.02);
  EXPECT_NEAR(facing, side_on - 0.2, 0.01);
}

TEST(TebPeopleTerm, HingesPerPersonWithTheirExactSlope) {
  // One person right beside the pose, with an elongated spread, one far away.
  teb::PersonAtPose close{{0.5, 0.2}, {0.04, 0.01, 0.02}}, far{{5.0, 0.0}, {0.01, 0.0, 0.01}};
  const teb::PersonHinges hinges{1.0, 0.75, 1.2, 10.0, 1.0};
  const teb::PeopleTerm term({close, far}, hinges);
  ASSERT_EQ(term.num_residuals(), 4);
  double pose[3] = {0.0, 0.0, 0.3};
  const double* params[] = {pose};
  double r[4], j[12];
  double* jacobians[] = {j};
  ASSERT_TRUE(term.Evaluate(params, r, jacobians));
  double g[2];
  const double d = teb::PeopleTerm::distance(close, 1.0, 0.0, 0.0, g);
  EXPECT_LT(d, std::hypot(0.5, 0.2)) << "the spread brings the person closer";
  EXPECT_NEAR(r[0], 10.0 * (0.75 - d), 1e-12);
  EXPECT_NEAR(r[1], 1.0 * (1.2 - d), 1e-12);
  EXPECT_EQ(r[2], 0.0) << "the far person is outside both hinges";
  EXPECT_EQ(r[3], 0.0);
  for (int k : {2, 5, 6, 7, 8, 9, 10, 11}) EXPECT_EQ(j[k], 0.0) << "no slope in theta or from the far person";
  // The analytic slope agrees with central differences of the residual.
  for (int axis = 0; axis < 2; ++axis) {
    double plus[3] = {0.0, 0.0, 0.3}, minus[3] = {0.0, 0.0, 0.3};
    plus[axis] += 1e-6;
    minus[axis] -= 1e-6;
    double rp[4], rm[4];
    const double* pp[] = {plus};
    const double* pm[] = {minus};
    ASSERT_TRUE(term.Evaluate(pp, rp, nullptr));
    ASSERT_TRUE(term.Evaluate(pm, rm, nullptr));
    EXPECT_NEAR(j[axis], (rp[0] - rm[0]) / 2e-6, 1e-5);
    EXPECT_NEAR(j[3 + axis], (rp[1] - rm[1]) / 2e-6, 1e-6);
  }
  EXPECT_GT(j[0], 0.0) << "moving toward the person (+x) lowers d and raises the residual";
  // On the person's centre the term stays finite.
  pose[0] = 0.5;
  pose[1] = 0.2;
  ASSERT_TRUE(term.Evaluate(params, r, jacobians));
  for (double v : r) EXPECT_TRUE(std::isfinite(v));
  for (double v : j) EXPECT_TRUE(std::isfinite(v));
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
