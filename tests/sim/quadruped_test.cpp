#include "sim/quadruped.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/random.hpp"

namespace stepaside::sim {
namespace {

constexpr double kDt = 0.001;  // the simulator's physics step

double radians(double deg) {
  return deg * M_PI / 180.0;
}

// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d rpy(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return {std::atan2(R(2, 1), R(2, 2)), -std::asin(R(2, 0)), std::atan2(R(1, 0), R(0, 0))};
}

void run(QuadrupedBase& base, double seconds) {
  const long n = std::lround(seconds / kDt);
  for (long i = 0; i < n; ++i) base.step(kDt);
}

// Every quantity state() reports is the derivative of another one it reports; compare each
// with a central difference over +-h while walking, strafing, turning and fading the gait in.
TEST(QuadrupedBase, StateDerivativesMatchFiniteDifferences) {
  QuadrupedBase base({}, {}, Pose2(1.0, -2.0, 0.7));
  base.set_command({0.8, 0.3, 0.6});
  const double h = 1e-4;
  for (int i = 0; i < 40; ++i) {
    run(base, 0.0493);  // lands at varied gait phases, during and after the fade-in
    const KinematicState s0 = base.state();
    base.step(h);
    const KinematicState s1 = base.state();
    base.step(h);
    const KinematicState s2 = base.state();

    const Eigen::Vector3d v_fd = (s2.T_world_base.t - s0.T_world_base.t) / (2 * h);
    const Eigen::Vector3d a_fd = (s2.velocity - s0.velocity) / (2 * h);
    const Eigen::Vector3d w_fd =
        so3_log(s0.T_world_base.q.conjugate() * s2.T_world_base.q) / (2 * h);
    const Eigen::Vector3d alpha_fd = (s2.omega - s0.omega) / (2 * h);
    EXPECT_LT((s1.velocity - v_fd).norm(), 1e-5) << "t=" << s1.t;
    EXPECT_LT((s1.acceleration - a_fd).norm(), 1e-3) << "t=" << s1.t;
    EXPECT_LT((s1.omega - w_fd).norm(), 1e-5) << "t=" << s1.t;
    EXPECT_LT((s1.alpha - alpha_fd).norm(), 1e-3) << "t=" << s1.t;
  }
  // The gait did move the trunk (the checks above are not on a flat trajectory).
  EXPECT_GT(base.gait_envelope(), 0.99);
}

// Below the acceleration limits the error e = c - v obeys e'' + e' / tau_a + e / (tau tau_a) = 0
// (an overdamped second-order system when tau > 4 tau_a): compare with its closed form from rest.
TEST(QuadrupedBase, SmallStepFollowsTheTwoLagResponse) {
  const BaseLimits l;
  QuadrupedBase base(l, {}, Pose2());
  const Command c{0.2, -0.15, 0.5};  // asks for 1.0, 0.75 m/s^2 and 2.5 rad/s^2: under the limits
  base.set_command(c);
  const double disc = std::sqrt(1.0 / (l.tau_accel * l.tau_accel) - 4.0 / (l.tau * l.tau_accel));
  const double s1 = 0.5 * (-1.0 / l.tau_accel + disc), s2 = 0.5 * (-1.0 / l.tau_accel - disc);
  const auto response = [&](double t) {  // fraction of the step reached at t
    return 1.0 - (s2 * std::exp(s1 * t) - s1 * std::exp(s2 * t)) / (s2 - s1);
  };
  for (int i = 1; i <= 200; ++i) {
    run(base, 0.01);
    const double r = response(base.time());
    EXPECT_NEAR(base.velocity().vx, r * c.vx, 1e-7);
    EXPECT_NEAR(base.velocity().vy, r * c.vy, 1e-7);
    EXPECT_NEAR(base.velocity().wz, r * c.wz, 1e-7);
  }
  EXPECT_NEAR(base.velocity().vx, c.vx, 1e-4);
}

// With a negligible acceleration lag the response is the first-order one: 63% after tau.
TEST(QuadrupedBase, StepReachesTheCommandWithTheTimeConstant) {
  BaseLimits l;
  l.tau = 0.3;
  l.tau_accel = 1e-3;
  QuadrupedBase base(l, {}, Pose2());
  base.set_command({0.3, 0.0, 0.0});
  run(base, l.tau);
  EXPECT_NEAR(base.velocity().vx / 0.3, 1.0 - std::exp(-1.0), 0.01);
  run(base, 5 * l.tau);
  EXPECT_NEAR(base.velocity().vx, 0.3, 0.3 * 0.01);
}

// Random commands far beyond the limits, changed often and reversed: velocity and acceleration
// (reported and finite-differenced) stay within the limits, and the limits are reached.
TEST(QuadrupedBase, AggressiveCommandsRespectLimits) {
  const BaseLimits l;
  QuadrupedBase base(l, {}, Pose2());
  Rng rng(7);
  const double eps = 1e-9;
  Command peak_v, peak_a;
  for (int period = 0; period < 80; ++period) {
    base.set_command({rng.uniform(-3.0, 3.0), rng.uniform(-2.0, 2.0), rng.uniform(-8.0, 8.0)});
    for (int i = 0; i < 300; ++i) {
      const Command v0 = base.velocity();
      base.step(kDt);
      const Command v = base.velocity(), a = base.acceleration();
      ASSERT_GE(v.vx, l.vx_min - eps);
      ASSERT_LE(v.vx, l.vx_max + eps);
      ASSERT_LE(std::abs(v.vy), l.vy_max + eps);
      ASSERT_LE(std::abs(v.wz), l.wz_max + eps);
      ASSERT_LE(std::abs(a.vx), l.ax_max + eps);
      ASSERT_LE(std::abs(a.vy), l.ay_max + eps);
      ASSERT_LE(std::abs(a.wz), l.alpha_max + eps);
      ASSERT_LE(std::abs(v.vx - v0.vx) / kDt, l.ax_max + 1e-6);
      ASSERT_LE(std::abs(v.vy - v0.vy) / kDt, l.ay_max + 1e-6);
      ASSERT_LE(std::abs(v.wz - v0.wz) / kDt, l.alpha_max + 1e-6);
      peak_v = {std::max(peak_v.vx, std::abs(v.vx)), std::max(peak_v.vy, std::abs(v.vy)),
                std::max(peak_v.wz, std::abs(v.wz))};
      peak_a = {std::max(peak_a.vx, std::abs(a.vx)), std::max(peak_a.vy, std::abs(a.vy)),
                std::max(peak_a.wz, std::abs(a.wz))};
    }
  }
  EXPECT_GT(peak_v.vx, 0.99 * l.vx_max);
  EXPECT_GT(peak_v.vy, 0.99 * l.vy_max);
  EXPECT_GT(peak_v.wz, 0.99 * l.wz_max);
  EXPECT_GT(peak_a.vx, 0.99 * l.ax_max);
  EXPECT_GT(peak_a.vy, 0.99 * l.ay_max);
  EXPECT_GT(peak_a.wz, 0.99 * l.alpha_max);
}

TEST(QuadrupedBase, WalksBackwardAlongItsHeading) {
  const BaseLimits l;
  QuadrupedBase base(l, {}, Pose2(0.0, 0.0, M_PI / 2));  // facing +y
  base.set_command({-5.0, 0.0, 0.0});                    // clipped to vx_min
  run(base, 4.0);
  EXPECT_NEAR(base.velocity().vx, l.vx_min, 1e-6);
  const Eigen::Vector3d v = base.state().velocity;
  EXPECT_NEAR(v.y(), l.vx_min, 1e-6);
  EXPECT_NEAR(v.x(), 0.0, 1e-9);
  EXPECT_LT(base.planar_pose().y(), -3.0);
  EXPECT_NEAR(base.planar_pose().x(), 0.0, 1e-9);
  EXPECT_NEAR(base.planar_pose().yaw, M_PI / 2, 1e-12);
}

// Walking steadily the trunk rolls and pitches with the configured amplitudes at the gait
// frequency and bounces at twice that frequency.
TEST(QuadrupedBase, GaitHasConfiguredAmplitudesAndFrequency) {
  const GaitConfig g;
  QuadrupedBase base({}, g, Pose2());
  base.set_command({0.6, 0.0, 0.3});
  run(base, 3.0);
  ASSERT_GT(base.gait_envelope(), 1.0 - 1e-9);

  const double window = 4.0;
  double roll_max = 0.0, pitch_max = 0.0, z_min = 1e9, z_max = -1e9;
  int roll_crossings = 0, pitch_crossings = 0, z_crossings = 0;
  Eigen::Vector3d prev = rpy(base.state().T_world_base.q);
  double prev_z = base.state().T_world_base.t.z() - g.body_height;
  for (int i = 0; i < std::lround(window / kDt); ++i) {
    base.step(kDt);
    const KinematicState s = base.state();
    const Eigen::Vector3d a = rpy(s.T_world_base.q);
    const double z = s.T_world_base.t.z() - g.body_height;
    roll_max = std::max(roll_max, std::abs(a.x()));
    pitch_max = std::max(pitch_max, std::abs(a.y()));
    z_min = std::min(z_min, z);
    z_max = std::max(z_max, z);
    roll_crossings += (a.x() > 0) != (prev.x() > 0);
    pitch_crossings += (a.y() > 0) != (prev.y() > 0);
    z_crossings += (z > 0) != (prev_z > 0);
    prev = a;
    prev_z = z;
  }
  EXPECT_NEAR(roll_max, radians(g.roll_amp_deg), 1e-4);
  EXPECT_NEAR(pitch_max, radians(g.pitch_amp_deg), 1e-4);
  const double cycles = g.frequency * window;
  EXPECT_NEAR(roll_crossings, 2 * cycles, 1);
  EXPECT_NEAR(pitch_crossings, 2 * cycles, 1);
  EXPECT_NEAR(z_crossings, 4 * cycles, 1);
  // Bounce +-bounce, plus the small dip of the foot-impact jolts.
  const double dip = g.impact_accel * g.impact_width * g.impact_width;
  EXPECT_NEAR(z_max, g.bounce, 1e-4);
  EXPECT_GT(z_min, -g.bounce - dip - 1e-4);
  EXPECT_LT(z_min, -g.bounce + 1e-4);
}

// At a footfall the bounce's acceleration is zero, so the vertical acceleration is the jolt
// peak; and the jolts cause no drift: the trunk stays within its bounce band for a long walk.
TEST(QuadrupedBase, FootImpactsPeakAtFootfallsWithoutDrift) {
  const GaitConfig g;
  QuadrupedBase base({}, g, Pose2());
  base.set_command({1.0, 0.0, 0.0});
  run(base, 3.0);  // footfall 15 at k / (2 f) = 3.0 s
  EXPECT_NEAR(base.state().acceleration.z(), g.impact_accel, 1e-6);
  const double dip = g.impact_accel * g.impact_width * g.impact_width;
  double vz_sum = 0.0;
  const long n = std::lround(20.0 / kDt);  // whole gait cycles
  for (long i = 0; i < n; ++i) {
    base.step(kDt);
    const KinematicState s = base.state();
    ASSERT_LT(s.T_world_base.t.z(), g.body_height + g.bounce + 1e-9);
    ASSERT_GT(s.T_world_base.t.z(), g.body_height - g.bounce - dip - 1e-9);
    vz_sum += s.velocity.z();
  }
  EXPECT_NEAR(vz_sum / n, 0.0, 1e-4);
}

// Standing (no command, no trot_in_place) the trunk does not move at all; after a walk it
// keeps trotting while it decelerates, then fades out completely.
TEST(QuadrupedBase, NoGaitMotionWhenStopped) {
  const GaitConfig g;
  QuadrupedBase base({}, g, Pose2(2.0, 3.0, 1.0));
  for (int i = 0; i < 2000; ++i) {
    base.step(kDt);
    const KinematicState s = base.state();
    ASSERT_EQ(s.T_world_base.t, Eigen::Vector3d(2.0, 3.0, g.body_height));
    ASSERT_NEAR(s.T_world_base.q.angularDistance(quaternion_from_rpy(0, 0, 1.0)), 0.0, 1e-15);
    ASSERT_EQ(s.velocity, Eigen::Vector3d::Zero());
    ASSERT_EQ(s.acceleration, Eigen::Vector3d::Zero());
    ASSERT_EQ(s.omega, Eigen::Vector3d::Zero());
    ASSERT_EQ(s.alpha, Eigen::Vector3d::Zero());
  }

  base.set_command({0.8, 0.0, 0.0});
  run(base, 2.0);
  base.set_command({});
  run(base, 0.2);
  EXPECT_GT(base.gait_envelope(), 0.999);  // still decelerating, still trotting
  double previous = base.gait_envelope();
  for (int i = 0; i < 4000; ++i) {
    base.step(kDt);
    ASSERT_LE(base.gait_envelope(), previous + 1e-15);
    ASSERT_GE(base.gait_envelope(), 0.0);
    previous = base.gait_envelope();
  }
  const KinematicState s = base.state();
  EXPECT_LT(rpy(s.T_world_base.q).head<2>().norm(), 1e-8);
  EXPECT_NEAR(s.T_world_base.t.z(), g.body_height, 1e-9);
  EXPECT_LT(s.velocity.norm(), 1e-6);
  EXPECT_LT(s.acceleration.norm(), 1e-6);
  EXPECT_LT(s.omega.norm(), 1e-6);
}

TEST(QuadrupedBase, TrotsInPlaceWhenAsked) {
  GaitConfig g;
  g.trot_in_place = true;
  QuadrupedBase base({}, g, Pose2(1.0, 1.0, 0.0));
  run(base, g.fade_time);
  EXPECT_NEAR(base.gait_envelope(), 0.95, 1e-3);  // fade_time is the 95% blend time
  run(base, 2.0);
  double roll_max = 0.0;
  for (int i = 0; i < 1000; ++i) {
    base.step(kDt);
    roll_max = std::max(roll_max, std::abs(rpy(base.state().T_world_base.q).x()));
  }
  EXPECT_NEAR(roll_max, radians(g.roll_amp_deg), 1e-4);
  EXPECT_EQ(base.planar_pose().t, Eigen::Vector2d(1.0, 1.0));
}

}  // namespace
}  // namespace stepaside::sim
