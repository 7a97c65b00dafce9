#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "formats/cdr_reader.hpp"
#include "formats/cdr_writer.hpp"
#include "formats/format_error.hpp"
#include "formats/ros2_msg_schemas.hpp"
#include "formats/ros2_msgs.hpp"
#include "formats/ros2_point_cloud.hpp"

namespace stepaside::formats::ros2 {
namespace {

std::string hex(std::string_view s) {
  std::string out;
  for (unsigned char c : s) out += fmt::format("{:02x}", c);
  return out;
}

Imu sample_imu() {
  Imu m;
  m.header = {{10, 20}, "odom"};
  m.orientation = Eigen::Quaterniond(0.5, 1.0, 2.0, 3.0);  // w, x, y, z (not normalised on purpose)
  m.orientation_covariance[0] = -1.0;
  m.angular_velocity = {0.1, -0.2, 0.3};
  m.linear_acceleration = {0.0, 0.0, 9.81};
  m.linear_acceleration_covariance[8] = 0.04;
  return m;
}

PointFrame sample_frame() {
  PointFrame f;
  f.stamp = 12.5;
  for (int i = 0; i < 5; ++i)
    f.points.push_back({1.0f + i, -2.0f, 0.5f * i, 10.0f * i, 0.001f * i, i == 2 ? 3 : 0, static_cast<std::uint8_t>(i % 4)});
  return f;
}

TEST(CdrTest, HeaderAndAlignmentMatchWhatCycloneWrites) {
  // The reference's verified bytes: stamp {10, 20}, frame "odom", then the first float64 at
  // offset 24 after the encapsulation header.
  const std::string b = encode(sample_imu());
  EXPECT_EQ(hex(b.substr(0, 21)), "00010000" "0a000000" "14000000" "05000000" "6f646f6d00");
  EXPECT_EQ(hex(b.substr(21, 7)), "00000000000000");  // padding to the 8-byte boundary
  EXPECT_EQ(hex(b.substr(4 + 24, 8)), "000000000000f03f");  // orientation.x = 1.0
  // header 24, quaternion 4 doubles, covariance 9, then twice (vector 3 + covariance 9)
  EXPECT_EQ(b.size(), 4u + 24 + (4 + 9 + 2 * (3 + 9)) * 8);
}

TEST(CdrTest, EveryMessageRoundTrips) {
  const Imu imu = decode_imu(encode(sample_imu()));
  EXPECT_EQ(imu.header.stamp.sec, 10);
  EXPECT_EQ(imu.header.stamp.nanosec, 20u);
  EXPECT_EQ(imu.header.frame_id, "odom");
  EXPECT_EQ(imu.orientation.coeffs(), sample_imu().orientation.coeffs());
  EXPECT_EQ(imu.linear_acceleration.z(), 9.81);
  EXPECT_EQ(imu.linear_acceleration_covariance[8], 0.04);
  EXPECT_EQ(imu.orientation_covariance[0], -1.0);

  EXPECT_EQ(decode_string(encode(String{"avoiding: stopped: stale LiDAR"})).data, "avoiding: stopped: stale LiDAR");
  EXPECT_EQ(encode(String{"ab"}), std::string("\x00\x01\x00\x00\x03\x00\x00\x00" "ab\x00", 11));
  EXPECT_THROW(decode_string(std::string("\x00\x01\x00\x00\xff\x00\x00\x00" "ab", 10)), FormatError);

  const Twist tw = decode_twist(encode(Twist{{0.5, 0.1, 0.0}, {0.0, 0.0, -0.3}}));
  EXPECT_EQ(tw.linear.x(), 0.5);
  EXPECT_EQ(tw.angular.z(), -0.3);

  Odometry odom;
  odom.header = {{3, 999999999}, "odom"};
  odom.child_frame_id = "base_link";
  odom.pose.position = {1, 2, 3};
  odom.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  odom.pose_covariance[35] = 0.7;
  odom.twist.linear.x() = 0.4;
  odom.twist_covariance[0] = 0.2;
  const Odometry o = decode_odometry(encode(odom));
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_EQ(o.header.stamp.nanosec, 999999999u);
  EXPECT_EQ(o.pose.position, odom.pose.position);
  EXPECT_TRUE(o.pose.orientation.isApprox(odom.pose.orientation));
  EXPECT_EQ(o.pose_covariance[35], 0.7);
  EXPECT_EQ(o.twist.linear.x(), 0.4);
  EXPECT_EQ(o.twist_covariance[0], 0.2);

  TFMessage tf;
  tf.transforms.resize(2);
  tf.transforms[0].header.frame_id = "world";
  tf.transforms[0].child_frame_id = "base_link";
  tf.transforms[1].header.frame_id = "base_link";
  tf.transforms[1].child_frame_id = "livox_frame";
  tf.transforms[1].translation = {0.1, 0, 0.2};
  tf.transforms[1].rotation = Eigen::Quaterniond(0, 1, 0, 0);
  const TFMessage t = decode_tf_message(encode(tf));
  ASSERT_EQ(t.transforms.size(), 2u);
  EXPECT_EQ(t.transforms[1].child_frame_id, "livox_frame");
  EXPECT_EQ(t.transforms[1].translation.z(), 0.2);
  EXPECT_EQ(t.transforms[1].rotation.x(), 1.0);

  const PointCloud2 pc = decode_point_cloud2(encode(to_point_cloud2(sample_frame(), "livox_frame")));
  EXPECT_EQ(pc.header.frame_id, "livox_frame");
  EXPECT_EQ(pc.width, 5u);
  EXPECT_EQ(pc.point_step, kLivoxLabelledPointStep);
  ASSERT_EQ(pc.fields.size(), 8u);
  EXPECT_EQ(pc.fields[6].name, "timestamp");
  EXPECT_EQ(pc.fields[6].offset, 18u);
  EXPECT_EQ(pc.fields[6].datatype, PointField::kFloat64);
  EXPECT_EQ(pc.data.size(), 5u * 30);
}

TEST(CdrTest, PointCloud2WrittenInPlaceIsTheEncodedMessage) {
  // Frame ids of every length mod 4 shift the alignment of what follows the header.
  PointFrame empty = sample_frame();
  empty.points.clear();
  for (const PointFrame& f : {sample_frame(), empty})
    for (const std::string id : {"l", "li", "lid", "lida", "livox_frame"}) {
      const PointCloud2Cdr cdr(f, id);
      std::string bytes(cdr.size(), '\x7f');
      cdr.write_to(bytes.data());
      EXPECT_EQ(bytes, encode(to_point_cloud2(f, id))) << id << ", " << f.points.size() << " points";
    }
}

TEST(CdrTest, TimeFromSecondsRoundsAndCarries) {
  const Time t = Time::from_seconds(1.9999999999);
  EXPECT_EQ(t.sec, 2);
  EXPECT_EQ(t.nanosec, 0u);
  EXPECT_EQ(Time::from_seconds(-0.25).sec, -1);
  EXPECT_EQ(Time::from_seconds(-0.25).nanosec, 750000000u);
  EXPECT_THROW(Time::from_seconds(std::nan("")), std::invalid_argument);
  EXPECT_THROW(Time::from_seconds(1e12), std::invalid_argument);
}

TEST(CdrTest, TruncatedBuffersThrowAtEveryLength) {
  Odometry odom;
  odom.header.frame_id = "odom";
  TFMessage tf(std::vector<TransformStamped>(1));
  tf.transforms[0].header.frame_id = "a";
  tf.transforms[0].child_frame_id = "b";
  const std::vector<std::pair<std::string, std::function<void(std::string_view)>>> messages = {
      {encode(sample_imu()), [](std::string_view b) { decode_imu(b); }},
      {encode(odom), [](std::string_view b) { decode_odometry(b); }},
      {encode(Twist{}), [](std::string_view b) { decode_twist(b); }},
      {encode(tf), [](std::string_view b) { decode_tf_message(b); }},
      {encode(to_point_cloud2(sample_frame(), "l")), [](std::string_view b) { decode_point_cloud2(b); }},
  };
  for (const auto& [bytes, decode] : messages) {
    EXPECT_NO_THROW(decode(bytes));
    for (std::size_t n = 0; n < bytes.size(); ++n) EXPECT_THROW(decode(bytes.substr(0, n)), FormatError) << n;
  }
}

TEST(CdrTest, AbsurdLengthsAreRejectedBeforeAllocating) {
  std::string b = encode(to_point_cloud2(sample_frame(), "l"));
  // Encapsulation 4, stamp 8, frame_id "l" 4 + 2 (ends at 18), height at 20, width at 24, then
  // the fields sequence count at 28.
  const std::uint32_t huge = 0xFFFFFFF0u;
  std::string fields = b;
  std::memcpy(fields.data() + 28, &huge, 4);
  try {
    decode_point_cloud2(fields);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot fit"), std::string::npos) << e.what();
  }
  std::string frame_id = b;
  std::memcpy(frame_id.data() + 12, &huge, 4);  // the frame_id string length
  EXPECT_THROW(decode_point_cloud2(frame_id), FormatError);
  std::string no_nul = encode(Odometry{});
  no_nul[16] = 'x';  // frame_id "" is just the NUL at 16
  EXPECT_THROW(decode_odometry(no_nul), FormatError);
  EXPECT_THROW(decode_twist(std::string("\x00\x02\x00\x00", 4) + std::string(48, '\0')), FormatError);  // XCDR2
}

TEST(CdrTest, ReadsBigEndianToo) {
  std::string be("\x00\x00\x00\x00", 4);
  for (double v : {1.5, 0.0, 0.0, 0.0, 0.0, -2.0}) {
    char raw[8];
    std::memcpy(raw, &v, 8);
    std::reverse(raw, raw + 8);
    be.append(raw, 8);
  }
  const Twist t = decode_twist(be);
  EXPECT_EQ(t.linear.x(), 1.5);
  EXPECT_EQ(t.angular.z(), -2.0);
}

TEST(CdrTest, PointCloudKeepsPerPointTimeAndLabels) {
  const PointFrame in = sample_frame();
  std::size_t dropped = 99;
  const PointFrame out = from_point_cloud2(decode_point_cloud2(encode(to_point_cloud2(in, "l"))), &dropped);
  EXPECT_EQ(dropped, 0u);
  EXPECT_DOUBLE_EQ(out.stamp, in.stamp);
  ASSERT_EQ(out.points.size(), in.points.size());
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    EXPECT_EQ(out.points[i].x, in.points[i].x);
    EXPECT_EQ(out.points[i].z, in.points[i].z);
    EXPECT_EQ(out.points[i].intensity, in.points[i].intensity);
    EXPECT_EQ(out.points[i].line, in.points[i].line);
    EXPECT_EQ(out.points[i].label, in.points[i].label);
    EXPECT_NEAR(out.points[i].dt, in.points[i].dt, 1e-6);
  }
}

TEST(CdrTest, PointCloudLayoutLiesAreCaught) {
  PointFrame f = sample_frame();
  f.points[1].x = std::nanf("");
  PointCloud2 c = to_point_cloud2(f, "l");
  std::size_t dropped = 0;
  EXPECT_EQ(from_point_cloud2(c, &dropped).points.size(), 4u);
  EXPECT_EQ(dropped, 1u);

  PointCloud2 wrong_step = c;
  wrong_step.point_step = 26;
  EXPECT_THROW(from_point_cloud2(wrong_step), FormatError);
  PointCloud2 overflow = c;
  overflow.width = 0x80000000u;
  overflow.height = 0x80000000u;
  EXPECT_THROW(from_point_cloud2(overflow), FormatError);
  PointCloud2 no_time = c;
  no_time.fields.erase(no_time.fields.begin() + 6);
  EXPECT_THROW(from_point_cloud2(no_time), FormatError);
  PointCloud2 outside = c;
  outside.fields[7].offset = 28;  // INT32 label would end at 32 > 30
  EXPECT_THROW(from_point_cloud2(outside), FormatError);
  // Ouster-style relative time in ns.
  PointCloud2 ouster = c;
  ouster.fields[6] = {"t", 18, PointField::kUint32, 1};
  const std::uint32_t t_ns = 2000000;
  for (std::size_t i = 0; i < 5; ++i) std::memcpy(ouster.data.data() + i * 30 + 18, &t_ns, 4);
  EXPECT_NEAR(from_point_cloud2(ouster).points[0].dt, 0.002, 1e-9);
}

TEST(CdrTest, SchemaTextListsEachDependencyOnce) {
  const Ros2Schema s = point_cloud2_schema();
  EXPECT_EQ(s.name, "sensor_msgs/msg/PointCloud2");
  const std::string sep(80, '=');
  EXPECT_EQ(s.text,
            "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\nbool is_bigendian\n"
            "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n" +
                sep + "\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + sep +
                "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n" + sep +
                "\nMSG: sensor_msgs/PointField\nstring name\nuint32 offset\nuint8 datatype\nuint32 count\n");
  const std::string odom = odometry_schema().text;
  EXPECT_EQ(odometry_schema().name, "nav_msgs/msg/Odometry");
  for (const char* dep : {"MSG: geometry_msgs/PoseWithCovariance\n", "MSG: geometry_msgs/Pose\n",
                          "MSG: geometry_msgs/Point\n", "MSG: geometry_msgs/Quaternion\n", "MSG: geometry_msgs/Vector3\n",
                          "MSG: geometry_msgs/TwistWithCovariance\n", "MSG: geometry_msgs/Twist\n"}) {
    const auto first = odom.find(dep);
    EXPECT_NE(first, std::string::npos) << dep;
    EXPECT_EQ(odom.find(dep, first + 1), std::string::npos) << dep;
  }
  EXPECT_EQ(imu_schema().name, "sensor_msgs/msg/Imu");
  EXPECT_EQ(twist_schema().name, "geometry_msgs/msg/Twist");
  EXPECT_EQ(tf_message_schema().name, "tf2_msgs/msg/TFMessage");
}

}  // namespace
}  // namespace stepaside::formats::ros2
