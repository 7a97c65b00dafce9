#include "sim/imu_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sim/quadruped.hpp"

namespace stepaside::sim {
namespace {

constexpr double kDt = 0.001;  // the simulator's physics step

ImuConfig exact() {
  ImuConfig c;
  c.noise = false;
  return c;
}

// The MID360 on the base: mount (0.2, 0, 0.15), slightly pitched, then the IMU inside it.
Pose3 mid360_imu() {
  const ImuConfig c;
  const Pose3 T_base_lidar(quaternion_from_rpy(0.0, 0.1, 0.0), Eigen::Vector3d(0.2, 0.0, 0.15));
  return T_base_lidar * Pose3(Eigen::Quaterniond::Identity(), c.lidar_to_imu);
}

KinematicState resting() {
  KinematicState s;
  s.t = 3.5;
  return s;
}

TEST(ImuModel, AtRestReadsGravityUpAndNoRotation) {
  const ImuModel imu(exact(), Pose3());
  const ImuSample s = imu.ideal(resting());
  EXPECT_EQ(s.stamp, 3.5);
  EXPECT_LT((s.accel - Eigen::Vector3d(0, 0, kGravity)).norm(), 1e-12);
  EXPECT_LT(s.gyro.norm(), 1e-15);

  // Mounted rolled by +90 deg the IMU's +y axis points up; the lever arm adds nothing at rest.
  const ImuModel rolled(exact(),
                        Pose3(quaternion_from_rpy(M_PI / 2, 0, 0), Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_LT((rolled.ideal(resting()).accel - Eigen::Vector3d(0, kGravity, 0)).norm(), 1e-12);

  // Base pitched nose-down (positive pitch about +y): the specific force, which points up,
  // leans toward the body's -x.
  KinematicState pitched = resting();
  pitched.T_world_base = Pose3(quaternion_from_rpy(0, 0.2, 0.7), Eigen::Vector3d::Zero());
  const Eigen::Vector3d f = imu.ideal(pitched).accel;
  EXPECT_NEAR(f.x(), -kGravity * std::sin(0.2), 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
  EXPECT_NEAR(f.z(), kGravity * std::cos(0.2), 1e-12);
}

// Gyro in the IMU axes; lever arm r: centripetal -w^2 r and tangential alpha x r.
TEST(ImuModel, RotatesIntoImuFrameAndAddsLeverArm) {
  const Eigen::Vector3d r(0.5, 0.0, 0.0);
  const ImuModel imu(exact(), Pose3(quaternion_from_rpy(0, 0, M_PI / 2), r));  // IMU x = base y
  KinematicState s = resting();
  s.omega = Eigen::Vector3d(0, 0, 2.0);
  s.alpha = Eigen::Vector3d(0, 0, 3.0);
  s.acceleration = Eigen::Vector3d(1.0, 0, 0);
  const ImuSample m = imu.ideal(s);
  EXPECT_LT((m.gyro - Eigen::Vector3d(0, 0, 2.0)).norm(), 1e-12);
  // Base frame: a = (1 - 4 * 0.5, 3 * 0.5, 0) + gravity; IMU x = base y, IMU y = -base x.
  EXPECT_LT((m.accel - Eigen::Vector3d(1.5, 1.0, kGravity)).norm(), 1e-12);

  s.omega = Eigen::Vector3d(1.0, 0, 0);
  EXPECT_LT((imu.ideal(s).gyro - Eigen::Vector3d(0, -1.0, 0)).norm(), 1e-12);
}

TEST(ImuModel, NoiseOffIsExactAndAccelInGDividesByG) {
  ImuConfig c = exact();
  ImuModel imu(c, mid360_imu());
  KinematicState s = resting();
  s.omega = Eigen::Vector3d(0.3, -0.2, 0.1);
  s.acceleration = Eigen::Vector3d(0.5, 0.4, -1.0);
  const ImuSample ideal = imu.ideal(s);
  const ImuSample m = imu.measure(s);
  EXPECT_EQ(m.gyro, ideal.gyro);
  EXPECT_EQ(m.accel, ideal.accel);
  EXPECT_EQ(imu.gyro_bias(), Eigen::Vector3d::Zero());

  c.accel_in_g = true;
  ImuModel in_g(c, Pose3());
  const ImuSample rest = in_g.measure(resting());
  EXPECT_NEAR(rest.accel.z(), 1.0, 1e-15);
  EXPECT_LT((in_g.measure(s).accel - in_g.ideal(s).accel / kGravity).norm(), 1e-15);
}

TEST(ImuModel, SaturatesAtTheRange) {
  ImuConfig c = exact();
  ImuModel imu(c, Pose3());
  KinematicState s = resting();
  s.acceleration = Eigen::Vector3d(-100.0, 5.0, 60.0);
  s.omega = Eigen::Vector3d(50.0, -50.0, 1.0);
  const ImuSample m = imu.measure(s);
  EXPECT_EQ(m.accel, Eigen::Vector3d(-c.accel_range, 5.0, c.accel_range));
  EXPECT_EQ(m.gyro, Eigen::Vector3d(c.gyro_range, -c.gyro_range, 1.0));

  c.accel_in_g = true;
  ImuModel in_g(c, Pose3());
  EXPECT_DOUBLE_EQ(in_g.measure(s).accel.z(), c.accel_range / kGravity);

  // Noise and bias do not push a reading past the range either.
  c.noise = true;
  ImuModel noisy(c, Pose3(), 3);
  for (int i = 0; i < 100; ++i)
    EXPECT_LE(std::abs(noisy.measure(s).accel.z()), c.accel_range / kGravity);
}

// A hard foot impact (8 g peak) on the real trunk motion: it reads the range exactly while the
// true specific force is above it, and the true value elsewhere.
TEST(ImuModel, HardFootImpactClipsAtTheRange) {
  GaitConfig g;
  g.impact_accel = 80.0;
  QuadrupedBase base({}, g, Pose2());
  base.set_command({1.0, 0.0, 0.0});
  const ImuConfig c = exact();
  ImuModel imu(c, mid360_imu());
  double true_max = 0.0;
  int clipped = 0;
  for (int i = 0; i < 3000; ++i) {
    base.step(kDt);
    if (base.time() < 1.0) continue;
    const KinematicState s = base.state();
    const double truth = imu.ideal(s).accel.z();
    const double read = imu.measure(s).accel.z();
    true_max = std::max(true_max, truth);
    if (std::abs(truth) > c.accel_range) {
      ++clipped;
      ASSERT_EQ(read, std::copysign(c.accel_range, truth));
    } else {
      ASSERT_EQ(read, truth);
    }
  }
  EXPECT_GT(true_max, c.accel_range + 20.0);
  EXPECT_GT(clipped, 10);  // several samples at each of the ~10 footfalls
}

// White noise only: the per-sample standard deviation is density * sqrt(rate).
TEST(ImuModel, WhiteNoiseHasTheConfiguredDensity) {
  ImuConfig c;
  c.gyro_bias_sigma = c.accel_bias_sigma = 0.0;
  c.gyro_bias_random_walk = c.accel_bias_random_walk = 0.0;
  ImuModel imu(c, mid360_imu(), 11);
  const KinematicState s = resting();
  const ImuSample truth = imu.ideal(s);
  const int n = 40000;
  Eigen::Vector3d sum_g = Eigen::Vector3d::Zero(), sq_g = sum_g, sum_a = sum_g, sq_a = sum_g;
  for (int i = 0; i < n; ++i) {
    const ImuSample m = imu.measure(s);
    const Eigen::Vector3d dg = m.gyro - truth.gyro, da = m.accel - truth.accel;
    sum_g += dg;
    sq_g += dg.cwiseAbs2();
    sum_a += da;
    sq_a += da.cwiseAbs2();
  }
  const double sg = c.gyro_noise_density * std::sqrt(c.rate);
  const double sa = c.accel_noise_density * std::sqrt(c.rate);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::sqrt(sq_g[k] / n), sg, 0.03 * sg);
    EXPECT_NEAR(std::sqrt(sq_a[k] / n), sa, 0.03 * sa);
    EXPECT_NEAR(sum_g[k] / n, 0.0, 5 * sg / std::sqrt(n));
    EXPECT_NEAR(sum_a[k] / n, 0.0, 5 * sa / std::sqrt(n));
  }
}

// Over many seeds: the initial bias spreads with bias_sigma, and its change after t seconds
// spreads with random_walk * sqrt(t).
TEST(ImuModel, BiasStartsSpreadAndRandomWalksLikeSqrtT) {
  const ImuConfig c;
  const std::array<int, 3> checkpoints = {200, 800, 3200};  // samples: 1, 4, 16 s at 200 Hz
  const int seeds = 400;
  double init_g = 0.0, init_a = 0.0;
  std::array<double, 3> walk_g{}, walk_a{};
  for (int seed = 1; seed <= seeds; ++seed) {
    ImuModel imu(c, Pose3(), derive_seed(5, "imu", seed));
    const Eigen::Vector3d g0 = imu.gyro_bias(), a0 = imu.accel_bias();
    init_g += g0.squaredNorm();
    init_a += a0.squaredNorm();
    for (int i = 1, next = 0; i <= checkpoints.back(); ++i) {
      imu.measure(resting());
      if (i == checkpoints[next]) {
        walk_g[next] += (imu.gyro_bias() - g0).squaredNorm();
        walk_a[next] += (imu.accel_bias() - a0).squaredNorm();
        ++next;
      }
    }
  }
  const double axes = 3.0 * seeds;
  EXPECT_NEAR(std::sqrt(init_g / axes), c.gyro_bias_sigma, 0.08 * c.gyro_bias_sigma);
  EXPECT_NEAR(std::sqrt(init_a / axes), c.accel_bias_sigma, 0.08 * c.accel_bias_sigma);
  for (int k = 0; k < 3; ++k) {
    const double t = checkpoints[k] / c.rate;
    const double expect_g = c.gyro_bias_random_walk * std::sqrt(t);
    const double expect_a = c.accel_bias_random_walk * std::sqrt(t);
    EXPECT_NEAR(std::sqrt(walk_g[k] / axes), expect_g, 0.08 * expect_g) << "t=" << t;
    EXPECT_NEAR(std::sqrt(walk_a[k] / axes), expect_a, 0.08 * expect_a) << "t=" << t;
  }
}

TEST(ImuModel, DeterministicForASeed) {
  const ImuConfig c;
  ImuModel a(c, mid360_imu(), 42), b(c, mid360_imu(), 42), other(c, mid360_imu(), 43);
  QuadrupedBase base({}, {}, Pose2());
  base.set_command({0.5, 0.0, 0.2});
  bool differs = false;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 5; ++j) base.step(kDt);
    const KinematicState s = base.state();
    const ImuSample ma = a.measure(s), mb = b.measure(s), mo = other.measure(s);
    ASSERT_EQ(ma.gyro, mb.gyro);
    ASSERT_EQ(ma.accel, mb.accel);
    differs = differs || ma.accel != mo.accel;
  }
  EXPECT_TRUE(differs);
}

// ---------------------------------------------------------------------------------------------
// Consistency: strapdown integration of the exact readings reproduces the trajectory.

struct Nav {
  Eigen::Vector4d q;  // world-from-IMU quaternion (w, x, y, z), integrated unnormalised
  Eigen::Vector3d v, p;
};

Eigen::Quaterniond quat(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

// q' = q (0, w) / 2, v' = R f + g, p' = v.
Nav nav_rate(const Nav& s, const Eigen::Vector3d& w, const Eigen::Vector3d& f) {
  const Eigen::Vector4d& q = s.q;
  Nav d;
  d.q = 0.5 * Eigen::Vector4d(-q[1] * w.x() - q[2] * w.y() - q[3] * w.z(),
                              q[0] * w.x() + q[2] * w.z() - q[3] * w.y(),
                              q[0] * w.y() + q[3] * w.x() - q[1] * w.z(),
                              q[0] * w.z() + q[1] * w.y() - q[2] * w.x());
  d.v = quat(q) * f + Eigen::Vector3d(0, 0, -kGravity);
  d.p = s.v;
  return d;
}

Nav plus(const Nav& s, const Nav& d, double h) {
  return {s.q + h * d.q, s.v + h * d.v, s.p + h * d.p};
}

// Cubic Lagrange interpolation of evenly spaced samples y[j] at times j * period.
Eigen::Vector3d cubic(const std::vector<Eigen::Vector3d>& y, double period, double t) {
  const int n = static_cast<int>(y.size());
  const int j0 = std::clamp(static_cast<int>(std::floor(t / period)) - 1, 0, n - 4);
  const double u = t / period - j0;  // nodes at u = 0, 1, 2, 3
  const std::array<double, 4> L = {-(u - 1) * (u - 2) * (u - 3) / 6, u * (u - 2) * (u - 3) / 2,
                                   -u * (u - 1) * (u - 3) / 2, u * (u - 1) * (u - 2) / 6};
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int m = 0; m < 4; ++m) r += L[m] * y[j0 + m];
  return r;
}

struct Recording {
  std::vector<Eigen::Vector3d> gyro, accel;
  Pose3 T_world_imu_first, T_world_imu_last;
  Eigen::Vector3d v_imu_first;
};

// 10 s of trotting while walking and turning, with command changes, recorded noise-free.
Recording record(double rate) {
  const ImuConfig c = exact();
  const ImuModel imu(c, mid360_imu());
  QuadrupedBase base({}, {}, Pose2(1.0, -2.0, 0.3));
  const int every = static_cast<int>(std::lround(1.0 / (rate * kDt)));
  const auto imu_pose = [&](const KinematicState& s) { return s.T_world_base * imu.T_base_imu(); };
  Recording r;
  const KinematicState s0 = base.state();
  r.T_world_imu_first = imu_pose(s0);
  r.v_imu_first = s0.velocity + s0.T_world_base.q * s0.omega.cross(imu.T_base_imu().t);
  for (int i = 0; i <= 10000; ++i) {
    if (i == 0) base.set_command({0.8, 0.0, 0.4});
    if (i == 3500) base.set_command({1.2, 0.3, -0.5});
    if (i == 7000) base.set_command({0.5, -0.2, 0.8});
    if (i % every == 0) {
      const ImuSample m = imu.ideal(base.state());
      r.gyro.push_back(m.gyro);
      r.accel.push_back(m.accel);
    }
    if (i < 10000) base.step(kDt);
  }
  r.T_world_imu_last = imu_pose(base.state());
  return r;
}

// RK4 over each sample interval, with the readings between samples from the cubic.
Nav integrate(const Recording& r, double rate) {
  const double h = 1.0 / rate;
  Nav s{Eigen::Vector4d(r.T_world_imu_first.q.w(), r.T_world_imu_first.q.x(),
                        r.T_world_imu_first.q.y(), r.T_world_imu_first.q.z()),
        r.v_imu_first, r.T_world_imu_first.t};
  for (std::size_t k = 0; k + 1 < r.gyro.size(); ++k) {
    const double t = k * h;
    const Eigen::Vector3d w_mid = cubic(r.gyro, h, t + h / 2), f_mid = cubic(r.accel, h, t + h / 2);
    const Nav k1 = nav_rate(s, r.gyro[k], r.accel[k]);
    const Nav k2 = nav_rate(plus(s, k1, h / 2), w_mid, f_mid);
    const Nav k3 = nav_rate(plus(s, k2, h / 2), w_mid, f_mid);
    const Nav k4 = nav_rate(plus(s, k3, h), r.gyro[k + 1], r.accel[k + 1]);
    s = plus(s, k1, h / 6);
    s = plus(s, k2, h / 3);
    s = plus(s, k3, h / 3);
    s = plus(s, k4, h / 6);
    s.q.normalize();
  }
  return s;
}

TEST(ImuModel, IntegratingExactReadingsReproducesTheTrajectory) {
  const double rate = 200.0;
  const Recording r = record(rate);
  ASSERT_EQ(r.gyro.size(), 2001u);
  const Nav end = integrate(r, rate);
  const double position_error = (end.p - r.T_world_imu_last.t).norm();
  const double angle_error = quat(end.q).angularDistance(r.T_world_imu_last.q);
  const double travelled = (r.T_world_imu_last.t - r.T_world_imu_first.t).norm();
  EXPECT_GT(travelled, 3.0);
  EXPECT_LT(position_error, 0.01);
  EXPECT_LT(angle_error, 1e-4);
  RecordProperty("position_error_m", std::to_string(position_error));
  RecordProperty("angle_error_rad", std::to_string(angle_error));
}

}  // namespace
}  // namespace stepaside::sim
