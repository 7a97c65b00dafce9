// Conversions between the generated DDS types and ours, including what bad input does.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "formats/format_error.hpp"
#include "formats/ros2_point_cloud.hpp"
#include "ros2/messages.hpp"

namespace stepaside::ros2 {
namespace {

PointFrame sample_frame() {
  PointFrame f;
  f.stamp = 12.5;
  for (int i = 0; i < 5; ++i) {
    LidarPoint p;
    p.x = 1.f + i, p.y = -0.5f * i, p.z = 0.25f;
    p.intensity = 10.f * i;
    p.dt = 0.01f * i;
    p.line = static_cast<std::uint8_t>(i % 4);
    p.label = i == 2 ? 3 : kLabelStatic;
    f.points.push_back(p);
  }
  return f;
}

TEST(Messages, PointCloud2KeepsPerPointTimeAndLabels) {
  const PointFrame f = sample_frame();
  PointCloud2Out out;
  to_dds(f, "livox_frame", out);
  EXPECT_STREQ(out.message.header.frame_id, "livox_frame");
  const PointFrame back = formats::ros2::from_point_cloud2(from_dds(out.message));
  ASSERT_EQ(back.points.size(), f.points.size());
  EXPECT_NEAR(back.stamp, 12.5, 1e-9);
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    EXPECT_FLOAT_EQ(back.points[i].x, f.points[i].x);
    EXPECT_NEAR(back.points[i].dt, f.points[i].dt, 1e-6);
    EXPECT_EQ(back.points[i].label, f.points[i].label);
  }
}

TEST(Messages, PointCloud2WithALyingPointStepIsAFormatError) {
  PointCloud2Out out;
  to_dds(sample_frame(), "livox_frame", out);
  out.message.point_step = 8;  // smaller than its fields
  EXPECT_THROW(formats::ros2::from_point_cloud2(from_dds(out.message)), formats::FormatError);
  out.message.point_step = 30;
  out.message.width = 1000;  // more points than bytes
  EXPECT_THROW(formats::ros2::from_point_cloud2(from_dds(out.message)), formats::FormatError);
}

TEST(Messages, LivoxCustomMsgCarriesTheStampInNsAndOffsetTimes) {
  CustomMsgOut out;
  to_dds(sample_frame(), "livox_frame", out);
  EXPECT_EQ(out.message.timebase, 12500000000ull);
  EXPECT_EQ(out.message.point_num, 5u);
  // dt is a float: 0.04f is 39999999.1 ns.
  EXPECT_NEAR(out.message.points._buffer[4].offset_time, 40000000u, 1u);
  EXPECT_EQ(out.message.points._buffer[4].reflectivity, 40);
  EXPECT_EQ(out.message.points._buffer[3].line, 3);
}

TEST(Messages, ImuAccelerationInGIsScaledToMetresPerSecondSquared) {
  ImuSample s;
  s.gyro = {0.1, 0.2, 0.3};
  s.accel = {0.0, 0.0, 9.80665};
  const auto m = to_dds(s, 3.0, "livox_imu", 9.80665);
  EXPECT_NEAR(m.linear_acceleration.z, 1.0, 1e-12);  // published in g, as the Livox driver does
  EXPECT_EQ(m.orientation_covariance[0], -1.0);
  const auto back = imu_from_dds(m, 9.80665);
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->accel.z(), 9.80665, 1e-9);
  EXPECT_DOUBLE_EQ(back->stamp, 3.0);
  auto bad = m;
  bad.angular_velocity.x = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(imu_from_dds(bad, 1.0));
}

TEST(Messages, OdometryAndGoalsAreCheckedAndConverted) {
  const Pose3 pose = Pose3::from_pose2(Pose2(1.0, 2.0, 0.5));
  auto m = to_dds_odometry(pose, Command{0.3, 0.1, -0.2}, 4.0, "map", "base_link");
  const auto o = odometry_from_dds(m);
  ASSERT_TRUE(o);
  EXPECT_NEAR(o->T_map_base.yaw(), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(o->velocity.vy, 0.1);
  EXPECT_DOUBLE_EQ(o->t, 4.0);
  m.pose.pose.orientation = {0.0, 0.0, 0.0, 0.0};  // not a rotation
  EXPECT_FALSE(odometry_from_dds(m));

  auto g = to_dds_pose(Pose3::from_pose2(Pose2(5.0, -1.0, 1.0)), 1.0, "map");
  const auto goal = goal_from_dds(g);
  ASSERT_TRUE(goal);
  EXPECT_NEAR(goal->yaw, 1.0, 1e-12);
  g.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(goal_from_dds(g));
}

TEST(Messages, MarkerArrayClearsThenDrawsEachTrack) {
  pipeline::TrackDiagnostics tr;
  tr.id = 7;
  tr.position = {2.0, 1.0};
  tr.velocity = {-1.0, 0.0};
  tr.horizon = {{0.1, {1.9, 1.0}, Eigen::Matrix2d::Identity()}, {0.2, {1.8, 1.0}, Eigen::Matrix2d::Identity()}};
  MarkerArrayOut out;
  to_dds({tr, tr}, 1.0, "map", out);
  ASSERT_EQ(out.message.markers._length, 7u);  // DELETEALL + 3 per track
  EXPECT_EQ(out.message.markers._buffer[0].action, 3);
  EXPECT_EQ(out.message.markers._buffer[1].id, 7);
  EXPECT_EQ(out.message.markers._buffer[3].points._length, 2u);
  EXPECT_DOUBLE_EQ(out.message.markers._buffer[3].points._buffer[1].y, 1.0);
}

}  // namespace
}  // namespace stepaside::ros2
