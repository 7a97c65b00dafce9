#include "lio/plane.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/random.hpp"

namespace stepaside::lio {
namespace {

std::vector<Neighbor> as_neighbors(const std::vector<Eigen::Vector3d>& pts) {
  std::vector<Neighbor> out;
  for (const auto& p : pts) out.push_back({p, 0.0});
  return out;
}

// Points near `center` on the plane with unit normal n, at most `extent` from it, plus noise.
std::vector<Neighbor> on_plane(Rng& rng, const Eigen::Vector3d& center, const Eigen::Vector3d& n,
                               double extent, double noise, int count = 5) {
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < count; ++i)
    pts.push_back(center + rng.uniform(-extent, extent) * u + rng.uniform(-extent, extent) * v +
                  noise * rng.normal() * n);
  return as_neighbors(pts);
}

double angle_between_normals(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));  // a plane's normal has no sign
}

TEST(FitPlane, ExactPlaneIsRecovered) {
  Rng rng(1);
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.1, 1.0).normalized();
  const Eigen::Vector3d c(3.0, -1.0, 1.5);
  const auto plane = fit_plane(on_plane(rng, c, n, 0.3, 0.0), 0.1);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(plane->normal.norm(), 1.0, 1e-12);
  EXPECT_LT(angle_between_normals(plane->normal, n), 1e-9);
  EXPECT_NEAR(plane->distance(c), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(plane->distance(c + 0.25 * n)), 0.25, 1e-9);
}

TEST(FitPlane, PlaneThroughTheOriginIsFine) {
  // A plane fitted as n . x = -1 (Point-LIO's form) cannot pass through the origin; this one can.
  const auto plane = fit_plane(as_neighbors({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}}), 0.01);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(std::abs(plane->normal.z()), 1.0, 1e-12);
  EXPECT_NEAR(plane->offset, 0.0, 1e-12);
}

TEST(FitPlane, NoisyPlanesAreAcceptedWithAnAccurateNormal) {
  Rng rng(2);
  std::vector<double> errors;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d n = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    const auto plane = fit_plane(on_plane(rng, Eigen::Vector3d(1, 2, 3), n, 0.3, 0.005), 0.1);
    ASSERT_TRUE(plane) << "trial " << trial;
    errors.push_back(angle_between_normals(plane->normal, n));
  }
  // 5 mm noise over a 0.6 m patch: about a degree; five random points are sometimes nearly
  // collinear, which tilts the normal more, hence a median and a 95th percentile.
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[100], 1.5 * M_PI / 180.0);
  EXPECT_LT(errors[190], 5.0 * M_PI / 180.0);
}

TEST(FitPlane, NonPlanarNeighbourhoodsAreRejected) {
  // A corner: three points on a floor, two on a wall at right angles, 0.3 m apart.
  const auto corner = as_neighbors({{0, 0, 0}, {0.3, 0, 0}, {0, 0.3, 0}, {0.3, 0.3, 0.3}, {0.3, 0.0, 0.3}});
  EXPECT_FALSE(fit_plane(corner, 0.05));
  // Clutter: points scattered in a 0.6 m cube.
  Rng rng(3);
  int accepted = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 5; ++i) pts.emplace_back(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
    accepted += fit_plane(as_neighbors(pts), 0.05).has_value();
  }
  EXPECT_LT(accepted, 50);  // most of them: five points in a box do sometimes lie near a plane
  // The threshold is what decides: the same noisy patch passes a loose one and fails a tight one.
  const auto noisy = on_plane(rng, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.3, 0.05);
  EXPECT_TRUE(fit_plane(noisy, 1.0));
  EXPECT_FALSE(fit_plane(noisy, 0.001));
}

TEST(FitPlane, DegenerateNeighbourhoodsGiveNoPlane) {
  EXPECT_FALSE(fit_plane(as_neighbors({{0, 0, 0}, {1, 1, 1}}), 0.1));
  EXPECT_FALSE(fit_plane(as_neighbors({{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0}, {0.4, 0, 0}}), 0.1));
  EXPECT_FALSE(fit_plane(as_neighbors({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}), 0.1));
}

}  // namespace
}  // namespace stepaside::lio
