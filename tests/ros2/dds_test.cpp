// ROS 2 naming and a real DDS round trip inside one process (two participants on a domain of
// their own, so parallel test runs do not hear each other).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>
#include <vector>
#include <thread>

#include "ros2/dds.hpp"
#include "ros2/livox_cdr.hpp"
#include "ros2/messages.hpp"
#include "test_domain.hpp"

namespace stepaside::ros2 {
namespace {

TEST(TopicName, RosNamesGetTheRtPrefix) {
  EXPECT_EQ(dds_topic_name("/cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(dds_topic_name("/livox/lidar"), "rt/livox/lidar");
}

TEST(TopicName, NamesRosWouldRejectAreRefused) {
  for (const char* bad : {"cmd_vel", "", "/", "/a//b", "/a/", "/a b", "/1abc", "/a/2b", "/a-b"})
    EXPECT_THROW(dds_topic_name(bad), std::invalid_argument) << bad;
  EXPECT_THROW(dds_topic_name("/" + std::string(300, 'a')), std::invalid_argument);
}

TEST(Domain, RosDomainIdIsHonouredAndChecked) {
  ::setenv("ROS_DOMAIN_ID", "42", 1);
  EXPECT_EQ(domain_from_environment(), 42u);
  ::setenv("ROS_DOMAIN_ID", "abc", 1);
  EXPECT_THROW(domain_from_environment(), std::invalid_argument);
  ::setenv("ROS_DOMAIN_ID", "500", 1);
  EXPECT_THROW(domain_from_environment(), std::invalid_argument);
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(domain_from_environment(), 0u);
}

TEST(Qos, ProfilesAreRos2s) {
  EXPECT_FALSE(QosProfile::sensor_data().reliable);
  EXPECT_EQ(QosProfile::sensor_data().depth, 5);
  EXPECT_TRUE(QosProfile::default_profile().reliable);
  EXPECT_EQ(QosProfile::default_profile().depth, 10);
  EXPECT_THROW(QosProfile::from_name("fast"), std::invalid_argument);
}

TEST(Dds, TwistTravelsBetweenParticipants) {
  const std::uint32_t domain = test::test_domain();
  Participant a(domain), b(domain);
  Writer<geometry_msgs_msg_dds__Twist_> w(a, geometry_msgs_msg_dds__Twist__desc, "/cmd_vel",
                                          QosProfile::default_profile());
  Reader<geometry_msgs_msg_dds__Twist_> r(b, geometry_msgs_msg_dds__Twist__desc, "/cmd_vel",
                                          QosProfile::sensor_data());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (w.matched() == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // At least: a DDS program outside the tests may use this domain too (test_domain.hpp keeps
  // only the tests apart), so its endpoints and messages may show up; only ours count.
  ASSERT_GE(w.matched(), 1u) << "the best-effort reader did not match the reliable writer";
  w.write(to_dds(Command{0.5, -0.25, 0.1}));
  std::optional<Command> got;
  WaitSet ws(b);
  ws.attach(r.handle());
  while (!got && std::chrono::steady_clock::now() < deadline) {
    ws.wait(std::chrono::milliseconds(100));
    r.take([&](const geometry_msgs_msg_dds__Twist_& m) {
      if (m.linear.x == 0.5) got = command_from_dds(m);
    });
  }
  ASSERT_TRUE(got);
  EXPECT_DOUBLE_EQ(got->vx, 0.5);
  EXPECT_DOUBLE_EQ(got->vy, -0.25);
  EXPECT_DOUBLE_EQ(got->wz, 0.1);
}

// The node takes Livox frames as the bytes off the wire and decodes them itself.
TEST(Dds, ALivoxCustomMsgTakenAsBytesDecodesToPerPointTime) {
  const std::uint32_t domain = test::test_domain();
  Participant a(domain), b(domain);
  Writer<livox_ros_driver2_msg_dds__CustomMsg_> w(a, livox_ros_driver2_msg_dds__CustomMsg__desc, "/livox/lidar",
                                                  QosProfile::default_profile());
  Reader<livox_ros_driver2_msg_dds__CustomMsg_> r(b, livox_ros_driver2_msg_dds__CustomMsg__desc, "/livox/lidar",
                                                  QosProfile::sensor_data());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (w.matched() == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(w.matched(), 1u);  // see TwistTravelsBetweenParticipants
  PointFrame f;
  f.stamp = 1765800012.5;
  for (int i = 0; i < 1000; ++i) {
    LidarPoint p;
    p.x = 1.f + 0.01f * i, p.y = -0.5f, p.z = 0.25f;
    p.intensity = static_cast<float>(i % 256);
    p.dt = 1e-4f * static_cast<float>(i);
    p.line = static_cast<std::uint8_t>(i % 4);
    f.points.push_back(p);
  }
  f.points[7].z = std::numeric_limits<float>::infinity();
  CustomMsgOut out;
  to_dds(f, "livox_frame", out);
  w.write(out.message);
  std::vector<PointFrame> got;
  std::size_t dropped = 0;
  WaitSet ws(b);
  ws.attach(r.handle());
  while (got.empty() && std::chrono::steady_clock::now() < deadline) {
    ws.wait(std::chrono::milliseconds(100));
    r.take_cdr([&](std::string_view cdr) {
      std::size_t frame_dropped = 0;
      PointFrame frame = decode_livox_custom_msg(cdr, &frame_dropped);
      if (std::abs(frame.stamp - f.stamp) > 1e-6) return;  // another process's
      got.push_back(std::move(frame));
      dropped += frame_dropped;
    });
  }
  ASSERT_EQ(got.size(), 1u);
  const PointFrame& back = got.front();
  EXPECT_EQ(dropped, 1u);  // the infinite point
  ASSERT_EQ(back.points.size(), 999u);
  EXPECT_NEAR(back.stamp, 1765800012.5, 1e-6);
  EXPECT_FLOAT_EQ(back.points[500].x, f.points[501].x);
  EXPECT_NEAR(back.points[500].dt, f.points[501].dt, 1e-9);
  EXPECT_EQ(back.points[500].intensity, f.points[501].intensity);
  EXPECT_EQ(back.points[500].line, f.points[501].line);
  EXPECT_EQ(back.points[500].label, kLabelUnknown);  // a real driver knows no labels
}

TEST(Dds, ABestEffortWriterDoesNotMatchAReliableReader) {
  const std::uint32_t domain = test::test_domain();
  Participant a(domain), b(domain);
  Writer<std_msgs_msg_dds__String_> w(a, std_msgs_msg_dds__String__desc, "/state", QosProfile::sensor_data());
  Reader<std_msgs_msg_dds__String_> r(b, std_msgs_msg_dds__String__desc, "/state", QosProfile::default_profile());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(w.matched(), 0u);
}

}  // namespace
}  // namespace stepaside::ros2
