#include "core/pose.hpp"

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace stepaside {
namespace {

TEST(Pose2, ComposeInverseAndActOnPoints) {
  const Pose2 a(1.0, 2.0, 0.5), b(-0.3, 0.7, -2.0);
  const Pose2 ab = a * b;
  const Eigen::Vector2d p(0.4, -1.1);
  EXPECT_TRUE((ab * p).isApprox(a * (b * p)));
  const Pose2 id = a * a.inverse();
  EXPECT_NEAR(id.t.norm(), 0.0, 1e-12);
  EXPECT_NEAR(id.yaw, 0.0, 1e-12);
  EXPECT_NEAR(wrap_angle(3.5 * M_PI), -0.5 * M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(M_PI), M_PI, 1e-12);  // (-pi, pi]
}

TEST(Pose3, ComposeInverseInterpolateAndPlanarParts) {
  Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    const Pose3 a(quaternion_from_rpy(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3)),
                  Eigen::Vector3d(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 1)));
    const Pose3 b(so3_exp(Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))),
                  Eigen::Vector3d(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 1)));
    const Eigen::Vector3d p(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    ASSERT_TRUE(((a * b) * p).isApprox(a * (b * p), 1e-12));
    ASSERT_TRUE(((a.inverse() * a) * p).isApprox(p, 1e-12));
    const Pose3 mid = Pose3::interpolate(a, b, 0.5);
    ASSERT_TRUE(mid.t.isApprox(0.5 * (a.t + b.t), 1e-12));
    ASSERT_NEAR(so3_log(a.q.conjugate() * mid.q).norm(), 0.5 * so3_log(a.q.conjugate() * b.q).norm(), 1e-9);
  }
  const Pose3 tilted(quaternion_from_rpy(0.2, -0.1, 1.3), Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(tilted.to_pose2().yaw, std::atan2(std::sin(1.3) * std::cos(0.1), std::cos(1.3) * std::cos(0.1)), 1e-12);
}

TEST(So3, ExpLogRoundTripIncludingSmallAndLargeAngles) {
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(1e-9, -2e-9, 0), Eigen::Vector3d(0.3, -0.2, 0.1),
                                  Eigen::Vector3d(0, 0, 3.1), Eigen::Vector3d(-2.0, 1.0, 1.5)}) {
    EXPECT_TRUE(so3_log(so3_exp(w)).isApprox(w, 1e-9)) << w.transpose();
  }
}

TEST(Rng, DeterministicStreamsWithTheRightMoments) {
  Rng a(derive_seed(7, "lidar")), b(derive_seed(7, "lidar")), c(derive_seed(7, "imu"));
  double sum = 0, sum2 = 0, other = 0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.normal();
    ASSERT_EQ(x, b.normal());
    other += c.normal() * x;
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(other / n, 0.0, 0.01) << "named streams must be uncorrelated";
  EXPECT_NE(derive_seed(1, "crowd", 0), derive_seed(1, "crowd", 1));
}

}  // namespace
}  // namespace stepaside
