#include "lio/frame_lio.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "lio/make_odometry.hpp"
#include "lio/pointwise_lio.hpp"
#include "sim_sequence.hpp"

namespace stepaside::lio {
namespace {

constexpr double kG = kStandardGravity;

TEST(MakeOdometry, SelectsByConfig) {
  LioConfig c;
  EXPECT_EQ(make_odometry(c)->name(), "pointwise");
  c.odometry = "frame";
  EXPECT_EQ(make_odometry(c)->name(), "frame");
  c.odometry = "fast-lio";
  EXPECT_THROW(make_odometry(c), std::invalid_argument);
}

TEST(FrameLio, IntegratesTheImuAsInputToTheScanEnd) {
  LioConfig c;
  c.extrinsics.lidar_in_imu.setZero();
  c.extrinsics.lidar_mount.setZero();
  FrameLio odom(c);
  odom.initialize(Pose3(), 0.0);
  for (int k = 0; k <= 200; ++k) odom.push_imu({0.005 * k, Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0, 0, kG)});
  const OdometryFrame f = odom.push_frame({1.0, {}});
  EXPECT_EQ(f.health, OdometryHealth::kTracking);
  EXPECT_NEAR(f.T_map_base.yaw(), 1.0, 1e-9);
  EXPECT_LT(f.T_map_base.t.norm(), 1e-9);
  EXPECT_GE(f.trajectory.size(), 100u);
}

TEST(FrameLio, BadInputIsCountedAndNeverYieldsANanPose) {
  FrameLio odom;
  odom.initialize(Pose3(), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  odom.push_imu({0.005, Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0, 0, kG)});
  odom.push_imu({0.010, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)});
  odom.push_imu({0.009, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)});
  PointFrame frame{0.0, {}};
  LidarPoint p;
  p.x = std::numeric_limits<float>::infinity();
  frame.points.push_back(p);
  const OdometryFrame f = odom.push_frame(frame);
  EXPECT_TRUE(f.points.empty());
  EXPECT_EQ(f.counters.imu_nonfinite, 1u);
  EXPECT_EQ(f.counters.imu_out_of_order, 1u);
  EXPECT_EQ(f.counters.points_nonfinite, 1u);
  EXPECT_TRUE(f.T_map_base.t.allFinite());
}

// The baseline tracks the trot too (the hall constrains every direction), only less closely.
TEST(FrameLioSequence, ShortTrotTracks) {
  sim::Scenario sc = testing::load("static_trot.yaml");
  sc.duration = 4.0;
  auto controller = std::make_unique<sim::WaypointsController>(sc.robot.path, sc.robot.loop_path, sc.waypoints);
  LioConfig c;
  c.odometry = "frame";
  auto odom = make_odometry(c);
  const auto r = testing::run_sequence(sc, *odom, [&](const sim::SensorData& d) { return controller->step(d); });
  EXPECT_EQ(r.diverged, 0);
  EXPECT_LT(r.rmse(), 0.10);
}

}  // namespace
}  // namespace stepaside::lio
