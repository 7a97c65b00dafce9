#include "lio/pointwise_lio.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim_sequence.hpp"

namespace stepaside::lio {
namespace {

constexpr double kG = kStandardGravity;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ImuSample imu(Time t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) { return {t, gyro, accel}; }

PointFrame empty_frame(Time t) { return {t, {}}; }

// A config whose IMU sits at the base origin, so the base pose is the IMU pose.
LioConfig colocated() {
  LioConfig c;
  c.extrinsics.lidar_in_imu.setZero();
  c.extrinsics.lidar_mount.setZero();
  return c;
}

TEST(PointwiseLio, ConstantRateRotationIsIntegratedExactly) {
  PointwiseLio odom(colocated());
  odom.initialize(Pose3(), 0.0);
  const Eigen::Vector3d w(0.0, 0.0, 1.0);
  OdometryFrame f;
  for (int k = 0; k <= 200; ++k) {
    odom.push_imu(imu(0.005 * k, w, {0.0, 0.0, kG}));
    if (k % 20 == 0) {
      f = odom.push_frame(empty_frame(0.005 * k));
      ASSERT_EQ(f.health, OdometryHealth::kTracking);
      // The high-rate trajectory has a pose at every IMU sample, on the exact rotation.
      EXPECT_EQ(f.trajectory.size(), k == 0 ? 1u : 21u);
      for (const auto& s : f.trajectory) EXPECT_NEAR(s.pose.yaw(), wrap_angle(s.t), 1e-9);
    }
  }
  EXPECT_NEAR(f.stamp, 1.0, 1e-12);
  EXPECT_NEAR(f.T_map_base.yaw(), 1.0, 1e-9);
  EXPECT_NEAR(f.T_map_base.t.norm(), 0.0, 1e-9);
  EXPECT_NEAR(f.velocity.norm(), 0.0, 1e-9);
}

TEST(PointwiseLio, ConstantAccelerationIsIntegratedExactly) {
  PointwiseLio odom(colocated());
  odom.initialize(Pose3(), 0.0, Eigen::Vector3d(0.5, 0.0, 0.0));
  const Eigen::Vector3d a(1.0, -0.5, 0.2);
  for (int k = 0; k <= 200; ++k) odom.push_imu(imu(0.005 * k, Eigen::Vector3d::Zero(), a + Eigen::Vector3d(0, 0, kG)));
  const OdometryFrame f = odom.push_frame(empty_frame(1.0));
  const Eigen::Vector3d p_true = Eigen::Vector3d(0.5, 0.0, 0.0) + 0.5 * a;
  EXPECT_LT((f.T_map_base.t - p_true).norm(), 1e-9);
  EXPECT_LT((f.velocity - (Eigen::Vector3d(0.5, 0.0, 0.0) + a)).norm(), 1e-9);
}

TEST(PointwiseLio, StaticPeriodInitialisesGravityAndGyroBias) {
  LioConfig c = colocated();
  PointwiseLio odom(c);
  const Eigen::Quaterniond q_true = quaternion_from_rpy(0.1, -0.05, 0.0);
  const Eigen::Vector3d bias(0.01, -0.02, 0.005);
  const Eigen::Vector3d f_imu = q_true.conjugate() * Eigen::Vector3d(0, 0, kG);
  EXPECT_FALSE(odom.initialized());
  EXPECT_EQ(odom.push_frame(empty_frame(0.0)).health, OdometryHealth::kInitializing);
  for (int k = 0; k <= 100 && !odom.initialized(); ++k) odom.push_imu(imu(0.005 * k, bias, f_imu));
  ASSERT_TRUE(odom.initialized());
  for (int k = 101; k <= 300; ++k) odom.push_imu(imu(0.005 * k, bias, f_imu));
  const OdometryFrame f = odom.push_frame(empty_frame(1.5));
  EXPECT_LT((f.gyro_bias - bias).norm(), 1e-6);
  const Eigen::Quaterniond q = f.T_map_base.q;
  EXPECT_LT(so3_log(q.conjugate() * q_true).norm(), 1e-6);  // roll and pitch, yaw zero
  EXPECT_LT(f.T_map_base.t.norm(), 1e-6);                  // it stays where it stood
  EXPECT_EQ(f.counters.frames_before_init, 1u);
}

TEST(PointwiseLio, ShakenStartDoesNotInitialise) {
  PointwiseLio odom(colocated());
  for (int k = 0; k <= 200; ++k)
    odom.push_imu(imu(0.005 * k, Eigen::Vector3d(0.0, 0.0, std::sin(0.3 * k)), Eigen::Vector3d(0, 0, kG)));
  EXPECT_FALSE(odom.initialized());
}

TEST(PointwiseLio, BadInputIsCountedAndNeverYieldsANanPose) {
  PointwiseLio odom(colocated());
  odom.initialize(Pose3(), 0.0);
  const Eigen::Vector3d rest(0, 0, kG);
  odom.push_imu(imu(0.0, Eigen::Vector3d::Zero(), rest));
  odom.push_imu(imu(0.005, Eigen::Vector3d(kNaN, 0, 0), rest));                // non-finite
  odom.push_imu(imu(kNaN, Eigen::Vector3d::Zero(), rest));                     // non-finite stamp
  odom.push_imu(imu(0.010, Eigen::Vector3d::Zero(), rest));
  odom.push_imu(imu(0.008, Eigen::Vector3d::Zero(), rest));                    // backwards
  odom.push_imu(imu(0.010, Eigen::Vector3d::Zero(), rest));                    // repeated
  odom.push_imu(imu(0.300, Eigen::Vector3d::Zero(), rest));                    // gap
  PointFrame frame{0.2, {}};
  LidarPoint p;
  p.x = 3.0f;
  p.dt = 0.05f;
  frame.points.push_back(p);
  p.x = std::numeric_limits<float>::quiet_NaN();
  frame.points.push_back(p);  // non-finite
  p.x = 0.05f;
  frame.points.push_back(p);  // blind
  OdometryFrame f = odom.push_frame(frame);
  ASSERT_EQ(f.points.size(), 1u);
  EXPECT_EQ(f.source_index[0], 0u);
  EXPECT_EQ(f.points.size(), f.origins.size());
  // A frame from the past: its points are older than the filter.
  frame.stamp = 0.1;
  frame.points.resize(1);
  f = odom.push_frame(frame);
  EXPECT_TRUE(f.points.empty());
  const OdometryCounters& c = odom.counters();
  EXPECT_EQ(c.imu_nonfinite, 2u);
  EXPECT_EQ(c.imu_out_of_order, 2u);
  EXPECT_EQ(c.imu_gaps, 1u);
  EXPECT_EQ(c.points_nonfinite, 1u);
  EXPECT_EQ(c.points_blind, 1u);
  EXPECT_EQ(c.points_late, 1u);
  EXPECT_TRUE(f.T_map_base.t.allFinite());
  EXPECT_TRUE(f.T_map_base.q.coeffs().allFinite());
}

TEST(PointwiseLio, DivergenceIsReportedAndReinitialisedAtTheLastHealthyPose) {
  LioConfig c = colocated();
  c.imu.accel_saturation = 1e6;  // let the absurd reading through
  PointwiseLio odom(c);
  odom.initialize(Pose3(), 0.0);
  for (int k = 0; k <= 20; ++k) odom.push_imu(imu(0.005 * k, Eigen::Vector3d::Zero(), {0, 0, kG}));
  const OdometryFrame good = odom.push_frame(empty_frame(0.1));
  ASSERT_EQ(good.health, OdometryHealth::kTracking);
  for (int k = 21; k <= 40; ++k) odom.push_imu(imu(0.005 * k, Eigen::Vector3d::Zero(), {500.0, 0, kG}));
  const OdometryFrame bad = odom.push_frame(empty_frame(0.2));
  EXPECT_EQ(bad.health, OdometryHealth::kDiverged);
  EXPECT_NE(bad.health_message.find("speed"), std::string::npos);
  EXPECT_EQ(bad.counters.divergences, 1u);
  EXPECT_LT((bad.T_map_base.t - good.T_map_base.t).norm(), 1e-9);
  EXPECT_LT(bad.velocity.norm(), 1e-9);
  for (int k = 41; k <= 60; ++k) odom.push_imu(imu(0.005 * k, Eigen::Vector3d::Zero(), {0, 0, kG}));
  EXPECT_EQ(odom.push_frame(empty_frame(0.3)).health, OdometryHealth::kTracking);
}

TEST(PointwiseLio, RejectsUnusableConfig) {
  LioConfig c;
  c.pointwise.group_duration = 0.0;
  EXPECT_THROW(PointwiseLio{c}, std::invalid_argument);
  c = {};
  c.lidar_meas_cov = -1.0;
  EXPECT_THROW(PointwiseLio{c}, std::invalid_argument);
}

// Spins in place at 2.5 rad/s in the hall while the gyro's range is 1.5 rad/s: every z reading
// is the clipping limit. Dropped from the update, the LiDAR carries the yaw rate; believed, the
// clipped readings drag the estimated rate toward 1.5 rad/s (the LiDAR keeps the yaw itself
// close either way, but the rate is what deskews the points and predicts the next pose).
TEST(PointwiseLioSequence, ClippedGyroAxisNoLongerBiasesTheEstimate) {
  sim::Scenario sc = testing::load("static_trot.yaml");
  sc.duration = 3.0;
  sc.imu.gyro_range = 1.5;
  const auto spin = [](const sim::SensorData&) { return Command{0.0, 0.0, 2.5}; };
  // Mean estimated yaw rate once the spin is steady (the trot's roll and pitch average out).
  const auto steady_rate = [](const testing::SequenceResult& r) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < r.times.size(); ++i)
      if (r.times[i] > 1.5) sum += r.angular_velocity[i].z(), ++n;
    return sum / n;
  };
  LioConfig c;
  c.imu.gyro_saturation = 1.5;
  PointwiseLio checked(c);
  const auto with_check = testing::run_sequence(sc, checked, spin);
  EXPECT_GT(checked.counters().imu_saturated_axes, 300u);
  EXPECT_EQ(with_check.diverged, 0);
  EXPECT_NEAR(steady_rate(with_check), 2.5, 0.05);
  EXPECT_LT(*std::max_element(with_check.yaw_errors.begin(), with_check.yaw_errors.end()), 0.02);
  EXPECT_LT(with_check.rmse(), 0.05);

  c.imu.gyro_saturation = 1e3;  // the clipped readings are believed
  PointwiseLio unchecked(c);
  const auto without_check = testing::run_sequence(sc, unchecked, spin);
  EXPECT_LT(steady_rate(without_check), 2.3);
}

// The IMU-saturation scene: a 2 g accelerometer on a hard trot reads its limit for most of each
// bounce. Holding the clipped axis's state near the limit (the random walk tuned to follow a
// measured signal) let the vertical error reach 0.2 m within a second; with the clipped axis
// left to the LiDAR the run stays within the saturation bound.
TEST(PointwiseLioSequence, ClippedAccelerometerIsCarriedByTheLidar) {
  sim::Scenario sc = testing::load("imu_saturation.yaml");
  sc.duration = 3.0;
  ASSERT_EQ(sc.robot.task.kind, Task::Kind::kGoTo);
  auto controller = std::make_unique<sim::WaypointsController>(std::vector<Eigen::Vector2d>{sc.robot.task.goal.t},
                                                               false, sc.waypoints);
  LioConfig c;
  c.imu.accel_saturation = sc.imu.accel_range;
  PointwiseLio odom(c);
  const auto r = testing::run_sequence(sc, odom, [&](const sim::SensorData& d) { return controller->step(d); });
  EXPECT_GT(odom.counters().imu_saturated_axes, 200u);
  EXPECT_EQ(r.diverged, 0);
  // The bound with saturation (0.05 m measured over these 3 s, 0.2 m before).
  EXPECT_LT(r.rmse(), 0.10);
  EXPECT_LT(*std::max_element(r.errors.begin(), r.errors.end()), 0.15);
}

TEST(PointwiseLioSequence, ShortTrotStaysWithinAteBound) {
  sim::Scenario sc = testing::load("static_trot.yaml");
  sc.duration = 6.0;
  auto controller = std::make_unique<sim::WaypointsController>(sc.robot.path, sc.robot.loop_path, sc.waypoints);
  PointwiseLio odom;
  const auto r = testing::run_sequence(sc, odom, [&](const sim::SensorData& d) { return controller->step(d); });
  EXPECT_EQ(r.diverged, 0);
  EXPECT_LT(r.rmse(), 0.05);
  EXPECT_LT(*std::max_element(r.errors.begin(), r.errors.end()), 0.10);
}

}  // namespace
}  // namespace stepaside::lio
