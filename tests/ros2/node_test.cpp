// stepaside node's safety stops over real DDS (a domain per test process): staleness is judged
// on the sensors' stamps, so a slow but steady stream (a simulator in lockstep on a loaded
// machine) keeps the robot going, while one stream dropping out, or everything falling silent,
// stops it with a zero twist and says why.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include "formats/yaml_config.hpp"
#include "ros2/dds.hpp"
#include "ros2/messages.hpp"
#include "ros2/node.hpp"
#include "test_domain.hpp"

namespace stepaside::ros2 {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr double kT0 = 1.7e9;      // absolute stamp of period 0, s
constexpr double kPeriod = 0.1;    // the simulator's and the node's control period, s

Ros2NodeConfig truth_config(std::uint32_t domain) {
  Ros2NodeConfig c;
  c.domain_id = static_cast<int>(domain);
  c.odometry_topic = "/ground_truth/odom";
  c.imu_accel_in_g = false;
  c.goal = {6.0, 0.0, 0.0};
  c.pipeline.perception = "truth";
  c.pipeline.perception_warm_up = 0.0;  // these tests are about the streams, not the start
  return c;
}

// The robot's side of the wire, as `stepaside sim --dds` publishes it: per period a LiDAR frame
// (stamped at its first point), IMU samples and the true odometry at the period's end.
class FakeRobot {
 public:
  explicit FakeRobot(std::uint32_t domain)
      : participant_(domain),
        lidar_(participant_, sensor_msgs_msg_dds__PointCloud2__desc, "/livox/lidar", QosProfile::default_profile()),
        imu_(participant_, sensor_msgs_msg_dds__Imu__desc, "/livox/imu", QosProfile::default_profile()),
        odometry_(participant_, nav_msgs_msg_dds__Odometry__desc, "/ground_truth/odom",
                  QosProfile::default_profile()),
        cmd_(participant_, geometry_msgs_msg_dds__Twist__desc, "/cmd_vel", QosProfile::default_profile()),
        state_(participant_, std_msgs_msg_dds__String__desc, "/stepaside/state", QosProfile::default_profile()) {}

  /// Waits until the node's readers have matched our writers.
  bool connected(milliseconds timeout = milliseconds(5000)) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (lidar_.matched() > 0 && imu_.matched() > 0 && odometry_.matched() > 0) return true;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return false;
  }

  void publish_odometry_and_imu(int k) {
    const double t = kT0 + k * kPeriod;
    publish_imu(k, 4);
    odometry_.write(to_dds_odometry(Pose3::from_pose2(Pose2(0.0, 0.0, 0.0)), Command{}, t, "map", "base_link"));
  }

  /// Period k's IMU, `samples` evenly spaced, written at once (as `stepaside sim --dds` does).
  void publish_imu(int k, int samples) {
    const double t = kT0 + k * kPeriod;
    for (int i = 1; i <= samples; ++i) {
      ImuSample s;
      s.stamp = t - kPeriod + i * kPeriod / samples;
      s.accel = {0.0, 0.0, 9.81};
      imu_.write(to_dds(s, s.stamp, "livox_imu", 1.0));
    }
  }

  void publish_lidar(int k) {
    PointFrame f;
    f.stamp = kT0 + (k - 1) * kPeriod;
    for (int i = 0; i < 40; ++i) {
      LidarPoint p;
      p.x = 4.0f;
      p.y = -1.0f + 0.05f * static_cast<float>(i);
      p.z = 0.5f;
      p.dt = static_cast<float>(kPeriod * i / 40);
      f.points.push_back(p);
    }
    to_dds(f, "livox_frame", cloud_);
    lidar_.write(cloud_.message);
  }

  /// The newest twist and state the node published since the last call.
  void take_outputs() {
    cmd_.take([&](const geometry_msgs_msg_dds__Twist_& m) { last_cmd = command_from_dds(m); });
    state_.take([&](const std_msgs_msg_dds__String_& m) { last_state = m.data ? m.data : ""; });
  }

  std::optional<Command> last_cmd;
  std::string last_state;

 private:
  Participant participant_;
  Writer<sensor_msgs_msg_dds__PointCloud2_> lidar_;
  Writer<sensor_msgs_msg_dds__Imu_> imu_;
  Writer<nav_msgs_msg_dds__Odometry_> odometry_;
  Reader<geometry_msgs_msg_dds__Twist_> cmd_;
  Reader<std_msgs_msg_dds__String_> state_;
  PointCloud2Out cloud_;
};

void spin_for(Ros2Node& node, milliseconds how_long) {
  const auto until = Clock::now() + how_long;
  while (Clock::now() < until) node.spin_once(milliseconds(10));
}

/// Spins until the node has run `cycles` cycles (at most 2 s).
void spin_until_cycles(Ros2Node& node, std::size_t cycles) {
  const auto until = Clock::now() + milliseconds(2000);
  while (node.stats().cycles < cycles && Clock::now() < until) node.spin_once(milliseconds(10));
}

bool moving(const std::optional<Command>& c) { return c && (c->vx != 0.0 || c->vy != 0.0 || c->wz != 0.0); }

/// Runs periods `first`..`last` normally and quickly (one cycle each), then takes the outputs.
void drive(Ros2Node& node, FakeRobot& robot, int first, int last) {
  for (int k = first; k <= last; ++k) {
    const std::size_t cycles = node.stats().cycles;
    robot.publish_lidar(k);
    robot.publish_odometry_and_imu(k);
    spin_until_cycles(node, cycles + 1);
  }
  spin_for(node, milliseconds(50));
  robot.take_outputs();
}

TEST(NodeStaleness, ASlowButSteadyStreamWithTheLidarLastIsNotStale) {
  const std::uint32_t domain = test::test_domain();
  FakeRobot robot(domain);
  Ros2Node node(truth_config(domain), nullptr);
  ASSERT_TRUE(robot.connected());
  // 0.4 s of wall time per 0.1 s period (more than the Pipeline's 0.3 s sensor_timeout), and
  // each period's LiDAR frame after its odometry and IMU, as a loaded machine delivers them.
  for (int k = 1; k <= 6; ++k) {
    robot.publish_odometry_and_imu(k);
    spin_for(node, milliseconds(60));
    robot.publish_lidar(k);
    spin_for(node, milliseconds(340));
    EXPECT_EQ(node.pipeline().diagnostics().stop_reason.find("stale"), std::string::npos)
        << "period " << k << ": " << node.pipeline().diagnostics().stop_reason;
  }
  robot.take_outputs();
  EXPECT_EQ(node.stats().silence_stops, 0u);
  EXPECT_EQ(node.stats().cycles, 6u) << "one cycle per period of sensor time";
  EXPECT_TRUE(moving(robot.last_cmd)) << "state: " << robot.last_state;
}

// A period's LiDAR frame is large and may arrive after its IMU and odometry, or before them:
// each cycle, the first one too, waits for every stream it needs (sync_timeout), so that it never
// steers on the frame before, a period late, nor starts without its odometry.
TEST(NodeStaleness, ACycleWaitsForEveryStreamOfItsPeriod) {
  for (const double sync_timeout : {0.1, 0.0}) {
    SCOPED_TRACE(sync_timeout);
    const std::uint32_t domain = test::test_domain();
    FakeRobot robot(domain);
    Ros2NodeConfig config = truth_config(domain);
    config.sync_timeout = sync_timeout;
    Ros2Node node(config, nullptr);
    ASSERT_TRUE(robot.connected());
    const bool waits = sync_timeout > 0.0;
    // The first frame before the first odometry.
    robot.publish_lidar(1);
    spin_for(node, milliseconds(100));
    EXPECT_EQ(node.stats().cycles, waits ? 0u : 1u);
    robot.publish_odometry_and_imu(1);
    spin_until_cycles(node, 1);
    EXPECT_EQ(node.stats().stop_reasons.count("no odometry data yet"), waits ? 0u : 1u);
    drive(node, robot, 2, 3);
    // A frame after its period's odometry.
    const std::size_t cycles = node.stats().cycles;
    robot.publish_odometry_and_imu(4);
    spin_for(node, milliseconds(100));
    EXPECT_EQ(node.stats().cycles, waits ? cycles : cycles + 1);
    robot.publish_lidar(4);
    spin_until_cycles(node, cycles + 1);
    spin_for(node, milliseconds(50));
    EXPECT_EQ(node.stats().cycles, cycles + 1) << "one cycle per period";
  }
}

TEST(NodeStaleness, ALidarDropoutStopsTheRobotWithZeroTwistAndSaysWhy) {
  const std::uint32_t domain = test::test_domain();
  FakeRobot robot(domain);
  Ros2Node node(truth_config(domain), nullptr);
  ASSERT_TRUE(robot.connected());
  drive(node, robot, 1, 5);
  ASSERT_TRUE(moving(robot.last_cmd)) << "state: " << robot.last_state;
  // The LiDAR stops; odometry and IMU go on, so its stamps fall behind theirs. Each cycle waits
  // sync_timeout (a period) of sensor time for the frame, then runs without it.
  const std::size_t before = node.stats().cycles;
  for (int k = 6; k <= 10; ++k) {
    robot.publish_odometry_and_imu(k);
    spin_for(node, milliseconds(60));
  }
  EXPECT_GE(node.stats().cycles, before + 2) << "the cycles stopped with the LiDAR";
  spin_for(node, milliseconds(50));
  robot.take_outputs();
  EXPECT_NE(node.pipeline().diagnostics().stop_reason.find("lidar stale"), std::string::npos)
      << node.pipeline().diagnostics().stop_reason;
  ASSERT_TRUE(robot.last_cmd);
  EXPECT_FALSE(moving(robot.last_cmd));
  EXPECT_NE(robot.last_state.find("stopped: lidar stale"), std::string::npos) << robot.last_state;
  EXPECT_GT(node.stats().stop_reasons.count("lidar stale"), 0u);
  EXPECT_GE(node.stats().stopped_cycles, node.stats().stop_reasons.at("lidar stale"));
  EXPECT_EQ(node.stats().silence_stops, 0u) << "the sensor clock went on: not a silence";
}

TEST(NodeStaleness, EverythingFallingSilentStopsOnTheWallClock) {
  const std::uint32_t domain = test::test_domain();
  FakeRobot robot(domain);
  Ros2Node node(truth_config(domain), nullptr);
  ASSERT_TRUE(robot.connected());
  drive(node, robot, 1, 5);
  ASSERT_TRUE(moving(robot.last_cmd)) << "state: " << robot.last_state;
  const std::size_t cycles = node.stats().cycles;
  // Nothing arrives any more: the sensor clock stops, so stamps alone would never call it stale.
  spin_for(node, milliseconds(900));
  robot.take_outputs();
  EXPECT_EQ(node.stats().cycles, cycles) << "no new sensor time, no Pipeline cycle";
  EXPECT_GT(node.stats().silence_stops, 0u);
  EXPECT_EQ(node.stats().stop_reasons.count("lidar stale"), 0u) << "no cycle ran, so no stale stream";
  ASSERT_TRUE(robot.last_cmd);
  EXPECT_FALSE(moving(robot.last_cmd));
  EXPECT_NE(robot.last_state.find("stopped: sensors silent (no message for"), std::string::npos) << robot.last_state;
  EXPECT_NE(robot.last_state.find("lidar"), std::string::npos) << robot.last_state;
  // The data come back: the robot drives again.
  drive(node, robot, 6, 9);
  EXPECT_TRUE(moving(robot.last_cmd)) << "state: " << robot.last_state;
}

// The point-wise odometry needs every IMU sample; sensor_data's depth of 5 kept only the newest
// 5 of each period's burst (about 70 % lost in the DDS closed loop).
TEST(NodeInputs, EveryImuSampleOfABurstIsTaken) {
  const std::uint32_t domain = test::test_domain();
  Ros2Node node(truth_config(domain), nullptr);
  FakeRobot robot(domain);
  ASSERT_TRUE(robot.connected());
  for (int k = 1; k <= 5; ++k) {
    robot.publish_imu(k, 20);  // the MID360's 200 Hz
    spin_for(node, milliseconds(30));
  }
  spin_for(node, milliseconds(100));
  EXPECT_EQ(node.stats().imu_samples, 100u);
}

// With lidar_format livox_custom the node takes the CustomMsg bytes and decodes them itself.
TEST(NodeInputs, LivoxCustomMsgFramesAreTakenWithTheirNonFinitePointsCounted) {
  const std::uint32_t domain = test::test_domain();
  Ros2NodeConfig c = truth_config(domain);
  c.lidar_format = "livox_custom";
  Ros2Node node(c, nullptr);
  Participant robot(domain);
  Writer<livox_ros_driver2_msg_dds__CustomMsg_> lidar(robot, livox_ros_driver2_msg_dds__CustomMsg__desc, "/livox/lidar",
                                                      QosProfile::default_profile());
  const auto deadline = Clock::now() + milliseconds(5000);
  while (lidar.matched() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(milliseconds(10));
  ASSERT_GE(lidar.matched(), 1u);  // another DDS program may share the domain (see dds_test.cpp)
  CustomMsgOut out;
  for (int k = 0; k < 3; ++k) {
    PointFrame f;
    f.stamp = kT0 + k * kPeriod;
    for (int i = 0; i < 100; ++i) {
      LidarPoint p;
      p.x = 4.0f, p.y = 0.01f * static_cast<float>(i), p.z = i == 50 ? std::nanf("") : 0.5f;
      p.dt = static_cast<float>(kPeriod * i / 100);
      f.points.push_back(p);
    }
    to_dds(f, "livox_frame", out);
    lidar.write(out.message);
  }
  const auto until = Clock::now() + milliseconds(2000);
  while (node.stats().lidar_frames < 3 && Clock::now() < until) node.spin_once(milliseconds(10));
  EXPECT_EQ(node.stats().lidar_frames, 3u);
  EXPECT_EQ(node.stats().dropped_points, 3u);
  EXPECT_EQ(node.stats().rejected, 0u);
}

// A robot with a known map may start anywhere in it: full perception's odometry starts at
// initial_pose with the first LiDAR frame instead of waiting for a static period.
TEST(NodeInputs, FullPerceptionStartsAtTheInitialPose) {
  const std::uint32_t domain = test::test_domain();
  Ros2NodeConfig c = truth_config(domain);
  c.pipeline.perception = "full";
  c.initial_pose = {1.0, 2.0, 0.3, 0.5};
  FakeRobot robot(domain);
  Ros2Node node(c, nullptr);
  ASSERT_TRUE(robot.connected());
  drive(node, robot, 1, 4);
  const pipeline::CycleDiagnostics& d = node.pipeline().diagnostics();
  EXPECT_EQ(d.stop_reason.find("waiting for a static period"), std::string::npos) << d.stop_reason;
  EXPECT_NEAR(d.robot.x(), 1.0, 0.05);
  EXPECT_NEAR(d.robot.y(), 2.0, 0.05);
  EXPECT_NEAR(d.robot.yaw, 0.5, 0.05);
}

TEST(NodeConfig, ANonPositiveSilenceTimeoutABadSyncTimeoutAndABadInitialPoseAreRefused) {
  Ros2NodeConfig c;
  c.sensor_silence_timeout = 0.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  for (const double bad : {-0.1, std::nan("")}) {
    Ros2NodeConfig sync;
    sync.sync_timeout = bad;
    EXPECT_THROW(validate(sync), std::invalid_argument);
  }
  Ros2NodeConfig no_queue;
  no_queue.imu_queue_depth = 0;
  EXPECT_THROW(validate(no_queue), std::invalid_argument);
  Ros2NodeConfig no_yaw;
  no_yaw.initial_pose = {1.0, 2.0, 0.3};
  EXPECT_THROW(validate(no_yaw), std::invalid_argument);
  no_yaw.initial_pose.push_back(std::nan(""));
  EXPECT_THROW(validate(no_yaw), std::invalid_argument);
}

TEST(NodeConfig, PrintedDefaultsReadBackAsTheDefaults) {
  // `stepaside defaults --node` prints this (and `--pipeline` its pipeline part): a file
  // started from it must mean the defaults, every value printed exactly enough to read back.
  const std::string printed = formats::config_to_yaml(Ros2NodeConfig{});
  Ros2NodeConfig c;
  c.lidar_topic = "/elsewhere";
  c.sync_timeout = 0.7;
  c.initial_pose = {1.0, 2.0, 0.0, 0.5};
  c.pipeline.perception = "full";
  c.pipeline.final_approach_distance = 9.0;
  formats::read_config(formats::YamlNode::load_string(printed, "defaults --node"), c);
  EXPECT_EQ(formats::config_to_yaml(c), printed);
  EXPECT_EQ(c.pipeline.perception, pipeline::PipelineConfig{}.perception);
}

}  // namespace
}  // namespace stepaside::ros2
