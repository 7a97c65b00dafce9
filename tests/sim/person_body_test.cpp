#include "sim/person_body.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/random.hpp"

namespace stepaside::sim {
namespace {

PersonBody person_at_origin() {
  PersonBody body;
  body.id = 7;
  body.height = 1.75;
  return body;
}

TEST(PersonBody, HorizontalRayAtTorsoHeightHitsAtAnalyticRange) {
  PersonBody body = person_at_origin();
  for (const double heading : {0.0, 1.0, -2.5}) {  // the torso is round: heading does not matter
    body.heading = heading;
    const auto hit = intersect(body, {-5.0, 0.0, 0.67 * body.height}, Eigen::Vector3d::UnitX(), 10.0);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->range, 5.0 - 0.17, 1e-9);
    EXPECT_LT((hit->normal + Eigen::Vector3d::UnitX()).norm(), 1e-9);
    EXPECT_EQ(hit->label, 7);
  }
  EXPECT_FALSE(intersect(body, {-5.0, 0.0, 0.67 * body.height}, Eigen::Vector3d::UnitX(), 4.8));
}

TEST(PersonBody, HeadIsHitAndARayAboveItMisses) {
  const PersonBody body = person_at_origin();
  const double z = body.height - 0.05;  // 0.06 m above the head centre (radius 0.11)
  const auto head = intersect(body, {-5.0, 0.0, z}, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(head);
  EXPECT_NEAR(head->range, 5.0 - std::sqrt(0.11 * 0.11 - 0.06 * 0.06), 1e-9);
  EXPECT_FALSE(intersect(body, {-5.0, 0.0, body.height + 0.02}, Eigen::Vector3d::UnitX(), 10.0));
  // Nor does a ray aimed down past the head and shoulders (at x = 0.3, well outside the torso).
  EXPECT_FALSE(intersect(body, {0.3, 0.0, 3.0}, -Eigen::Vector3d::UnitZ(), 10.0));
}

TEST(PersonBody, LegsSwingWithThePhaseInOppositeDirections) {
  PersonBody body = person_at_origin();
  body.stride = 0.3;  // heading +x: the left leg is at y = +0.1, the right one at y = -0.1
  // A ray along -y just above the floor, 0.28 m ahead of the pelvis.
  const Eigen::Vector3d origin(0.28, 5.0, 0.1), dir = -Eigen::Vector3d::UnitY();
  body.gait_phase = 0.0;  // feet under the hips: nothing there
  EXPECT_FALSE(intersect(body, origin, dir, 10.0));
  body.gait_phase = M_PI / 2;  // left foot 0.3 m ahead: the near leg is hit
  const auto left = intersect(body, origin, dir, 10.0);
  ASSERT_TRUE(left);
  EXPECT_NEAR(left->range, 5.0 - 0.1 - 0.07, 0.005);
  body.gait_phase = -M_PI / 2;  // right foot ahead: the far leg is hit
  const auto right = intersect(body, origin, dir, 10.0);
  ASSERT_TRUE(right);
  EXPECT_NEAR(right->range, 5.0 + 0.1 - 0.07, 0.005);
}

TEST(PersonBody, BoundingRadiusReachesTheSwungFoot) {
  PersonBody body = person_at_origin();
  body.stride = 0.4;
  body.gait_phase = M_PI / 2;  // left foot sphere centred at (0.4, 0.1, 0.07)
  // A lateral ray grazing the front of that foot, 0.46 m from the pelvis axis.
  const auto hit = intersect(body, {0.46, 5.0, 0.07}, -Eigen::Vector3d::UnitY(), 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 5.0 - 0.1 - std::sqrt(0.07 * 0.07 - 0.06 * 0.06), 1e-9);
  EXPECT_GE(body.bounding_radius(), 0.47);
}

TEST(PersonBody, EveryHitLiesInsideTheBoundingCylinder) {
  Rng rng(3);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    PersonBody body;
    body.position = {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
    body.heading = rng.uniform(-M_PI, M_PI);
    body.height = rng.uniform(1.6, 1.9);
    body.gait_phase = rng.uniform(0.0, 2 * M_PI);
    body.stride = rng.uniform(0.0, 0.4);
    const Eigen::Vector3d origin(rng.uniform(-4.0, 4.0), rng.uniform(-4.0, 4.0), rng.uniform(0.0, 2.5));
    const Eigen::Vector3d target(body.position.x() + rng.uniform(-0.5, 0.5),
                                 body.position.y() + rng.uniform(-0.5, 0.5), rng.uniform(0.0, 2.0));
    const Eigen::Vector3d dir = (target - origin).normalized();
    const auto hit = intersect(body, origin, dir, 10.0);
    if (!hit) continue;
    ++hits;
    const Eigen::Vector3d p = origin + hit->range * dir;
    ASSERT_LE((p.head<2>() - body.position).norm(), body.bounding_radius() + 1e-9);
    ASSERT_GE(p.z(), -1e-9);
    ASSERT_LE(p.z(), body.height + 1e-9);
    ASSERT_NEAR(hit->normal.norm(), 1.0, 1e-9);
    ASSERT_LT(hit->normal.dot(dir), 0.0);
  }
  EXPECT_GT(hits, 2000);
}

// The body as documented (docs/simulator.md), as a signed distance: torso capsule spanning
// 0.52 h .. 0.82 h (radius 0.17), head sphere (0.11) touching the top, legs (0.07) from the hips
// (0.1 m aside, 0.52 h) to the feet (0.07 m up, stride * sin(phase) ahead, opposite phases).
double body_sdf(const PersonBody& b, const Eigen::Vector3d& p) {
  auto capsule = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& c, double r) {
    const Eigen::Vector3d ac = c - a;
    const double t = ac.squaredNorm() > 0 ? std::clamp((p - a).dot(ac) / ac.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - a - t * ac).norm() - r;
  };
  const Eigen::Vector3d base(b.position.x(), b.position.y(), 0.0), up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d fwd(std::cos(b.heading), std::sin(b.heading), 0.0), left(-fwd.y(), fwd.x(), 0.0);
  const double h = b.height, swing = b.stride * std::sin(b.gait_phase);
  double d = capsule(base + (0.52 * h + 0.17) * up, base + (0.82 * h - 0.17) * up, 0.17);
  d = std::min(d, capsule(base + (h - 0.11) * up, base + (h - 0.11) * up, 0.11));
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d hip = base + 0.1 * side * left + 0.52 * h * up;
    const Eigen::Vector3d foot = base + 0.1 * side * left + side * swing * fwd + 0.07 * up;
    d = std::min(d, capsule(hip, foot, 0.07));
  }
  return d;
}

TEST(PersonBody, MatchesSphereTracingTheDocumentedShape) {
  Rng rng(17);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    PersonBody body;
    body.heading = rng.uniform(-M_PI, M_PI);
    body.height = rng.uniform(1.6, 1.9);
    body.gait_phase = rng.uniform(0.0, 2 * M_PI);
    body.stride = rng.uniform(0.0, 0.4);
    const double azimuth = rng.uniform(-M_PI, M_PI);
    const Eigen::Vector3d origin(3.0 * std::cos(azimuth), 3.0 * std::sin(azimuth), rng.uniform(0.1, 2.0));
    const Eigen::Vector3d target(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(0.0, 2.0));
    const Eigen::Vector3d dir = (target - origin).normalized();
    double s = 0.0, reference = -1.0;
    for (int step = 0; step < 20000 && s < 10.0; ++step) {
      const double d = body_sdf(body, origin + s * dir);
      if (d < 1e-10) {
        reference = s;
        break;
      }
      s += d;
    }
    const auto hit = intersect(body, origin, dir, 10.0);
    if (reference < 0.0) {
      EXPECT_FALSE(hit) << i;
      continue;
    }
    ASSERT_TRUE(hit) << i;
    EXPECT_NEAR(hit->range, reference, 1e-7) << i;
    ++hits;
  }
  EXPECT_GT(hits, 500);
}

TEST(PersonBody, CylinderPreTestNeverMissesAPointInside) {
  Rng rng(23);
  int inside = 0, outside_rejected = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d center(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    const double radius = rng.uniform(0.1, 0.5), bottom = rng.uniform(0.0, 1.0);
    const double top = bottom + rng.uniform(0.1, 1.0);
    const Eigen::Vector3d origin(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), rng.uniform(-0.5, 2.5));
    // Aimed near the cylinder (so that many rays graze or enter it), some vertical.
    const Eigen::Vector3d target(center.x() + rng.uniform(-1.3, 1.3) * radius,
                                 center.y() + rng.uniform(-1.3, 1.3) * radius,
                                 rng.uniform(bottom - 0.2, top + 0.2));
    Eigen::Vector3d dir = (target - origin).normalized();
    if (i % 10 == 0) dir = Eigen::Vector3d(0.0, 0.0, rng.uniform() < 0.5 ? 1.0 : -1.0);
    const double max_range = rng.uniform(0.5, 6.0);
    bool sampled_inside = false;
    for (int k = 0; k <= 4000 && !sampled_inside; ++k) {
      const Eigen::Vector3d p = origin + (max_range * k / 4000) * dir;
      sampled_inside = (p.head<2>() - center).norm() <= radius && p.z() >= bottom && p.z() <= top;
    }
    const bool meets = ray_meets_cylinder(center, radius, bottom, top, origin, dir, max_range);
    if (sampled_inside) {
      ++inside;
      ASSERT_TRUE(meets) << i;
    } else {
      outside_rejected += !meets;
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside_rejected, 1000);  // and it does reject
}

TEST(PersonBody, AbsentBodiesAreNeverHit) {
  PersonBody body = person_at_origin();
  body.present = false;
  EXPECT_FALSE(intersect(body, {-5.0, 0.0, 1.2}, Eigen::Vector3d::UnitX(), 10.0));
}

TEST(PersonBody, InterpolationUnwrapsAnglesAndRequiresPresence) {
  PersonBody a = person_at_origin(), b = person_at_origin();
  a.position = {0.0, 0.0};
  b.position = {1.0, -2.0};
  a.heading = 3.0;
  b.heading = -3.0;  // 0.28 rad further counter-clockwise, across +-pi
  a.gait_phase = 6.0;
  b.gait_phase = 0.5;  // 2 pi + 0.5: the phase went on by 0.78 rad
  a.stride = 0.2;
  b.stride = 0.4;
  const PersonBody mid = interpolate(a, b, 0.5);
  EXPECT_NEAR((mid.position - Eigen::Vector2d(0.5, -1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(mid.heading), M_PI, 1e-3);
  EXPECT_NEAR(std::sin(mid.gait_phase), std::sin(6.0 + 0.5 * (0.5 + 2 * M_PI - 6.0)), 1e-12);
  EXPECT_NEAR(mid.stride, 0.3, 1e-12);
  EXPECT_TRUE(mid.present);
  EXPECT_EQ(mid.id, 7);
  b.present = false;
  EXPECT_FALSE(interpolate(a, b, 0.5).present);
}

}  // namespace
}  // namespace stepaside::sim
