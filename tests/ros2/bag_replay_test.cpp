// stepaside replay on small bags written here: topics detected by schema, both LiDAR formats,
// broken messages dropped and counted, unreadable files and ambiguous topics refused clearly.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"
#include "formats/mcap_reader.hpp"
#include "formats/mcap_writer.hpp"
#include "formats/ros2_msg_schemas.hpp"
#include "formats/ros2_msgs.hpp"
#include "formats/ros2_point_cloud.hpp"
#include "ros2/bag_replay.hpp"
#include "ros2/livox_cdr.hpp"

namespace stepaside::ros2 {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt::format("stepaside_replay_{}_{}", name, ::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

PointFrame wall_frame(double t) {
  PointFrame f;
  f.stamp = t;
  for (int i = 0; i < 200; ++i) {
    LidarPoint p;
    p.x = 3.f, p.y = -2.f + 0.02f * i, p.z = 0.2f;
    p.dt = 0.0005f * i;
    p.label = kLabelStatic;
    f.points.push_back(p);
  }
  return f;
}

struct BagOptions {
  bool livox = false;
  bool corrupt_frame = false;
  bool second_cloud_topic = false;
  bool moving = false;  ///< the odometry's x = seconds since t0 (1 m/s), and one last sample at t0 + 2 s
};

// 2 s from t0 = 1000 s: LiDAR at 10 Hz, IMU at 200 Hz, odometry at 50 Hz (standing still).
fs::path write_bag(const fs::path& dir, const BagOptions& o) {
  const fs::path path = dir / "in.mcap";
  formats::McapWriter w(path);
  const auto pc2 = formats::ros2::point_cloud2_schema(), imu = formats::ros2::imu_schema(),
             odom = formats::ros2::odometry_schema();
  const auto lidar_ch = o.livox ? w.add_channel(w.add_schema(std::string(kCustomMsgSchemaName), "ros2msg", "uint64 timebase"),
                                                "/livox/lidar", "cdr")
                                : w.add_channel(w.add_schema(pc2.name, "ros2msg", pc2.text), "/livox/lidar", "cdr");
  const auto imu_ch = w.add_channel(w.add_schema(imu.name, "ros2msg", imu.text), "/livox/imu", "cdr");
  const auto odom_ch = w.add_channel(w.add_schema(odom.name, "ros2msg", odom.text), "/odom", "cdr");
  if (o.second_cloud_topic) w.add_channel(w.add_schema(pc2.name, "ros2msg", pc2.text), "/other/points", "cdr");
  const double t0 = 1000.0;
  for (int k = 0; k < 400; ++k) {
    const double t = t0 + 0.005 * k;
    const auto ns = static_cast<std::uint64_t>(std::llround(t * 1e9));
    formats::ros2::Imu m;
    m.header.stamp = formats::ros2::Time::from_seconds(t);
    m.linear_acceleration = {0.0, 0.0, 1.0};  // in g
    w.write(imu_ch, ns, ns, formats::ros2::encode(m));
    if (k % 4 == 0) {
      formats::ros2::Odometry od;
      od.header.stamp = m.header.stamp;
      od.header.frame_id = "odom";
      if (o.moving) od.pose.position.x() = t - t0;
      w.write(odom_ch, ns, ns, formats::ros2::encode(od));
    }
    if (k % 20 == 0) {
      if (o.corrupt_frame && k == 100)
        w.write(lidar_ch, ns, ns, std::string("\x00\x01\x00\x00garbage", 11));
      else if (o.livox)
        w.write(lidar_ch, ns, ns, encode_livox_custom_msg(wall_frame(t), "livox_frame"));
      else
        w.write(lidar_ch, ns, ns, formats::ros2::encode(formats::ros2::to_point_cloud2(wall_frame(t), "livox_frame")));
    }
  }
  if (o.moving) {
    formats::ros2::Odometry od;
    od.header.stamp = formats::ros2::Time::from_seconds(t0 + 2.0);
    od.header.frame_id = "odom";
    od.pose.position.x() = 2.0;
    w.write(odom_ch, 1002000000000ull, 1002000000000ull, formats::ros2::encode(od));
  }
  w.close();
  return path;
}

TEST(BagReplay, PointCloud2BagRunsThePipelineEveryControlPeriod) {
  const fs::path dir = temp_dir("pc2");
  ReplayConfig config;
  config.pipeline.perception_warm_up = 0.0;  // stopped cycles here are the safety stops
  const auto s = replay_bag(write_bag(dir, {}), config, dir / "out");
  EXPECT_EQ(s["topics"]["lidar"], "/livox/lidar");
  EXPECT_EQ(s["topics"]["imu"], "/livox/imu");
  EXPECT_EQ(s["topics"]["odometry"], "/odom");
  EXPECT_EQ(s["lidar"]["used"], 20u);
  EXPECT_EQ(s["imu"]["used"], 400u);
  EXPECT_EQ(s["odometry"]["used"], 100u);
  EXPECT_GE(s["cycles"].get<std::size_t>(), 18u);
  // Fresh odometry and LiDAR all along: no safety stop after the first frames.
  EXPECT_LE(s["stopped_cycles"].get<std::size_t>(), 1u);

  auto reader = formats::McapReader::open(dir / "out" / "run.mcap");
  std::size_t cmd = 0, lidar = 0;
  reader.read_indexed([&](const formats::McapMessageView& m) {
    cmd += m.channel.topic == "/cmd_vel";
    lidar += m.channel.topic == "/livox/lidar";
  });
  EXPECT_EQ(cmd, s["cycles"].get<std::size_t>());
  EXPECT_EQ(lidar, 20u);  // the inputs are kept
  EXPECT_TRUE(fs::exists(dir / "out" / "diagnostics.jsonl"));
}

TEST(BagReplay, LivoxCustomMsgIsDetectedAndABrokenFrameIsDroppedAndCounted) {
  const fs::path dir = temp_dir("livox");
  const auto s = replay_bag(write_bag(dir, {.livox = true, .corrupt_frame = true}), {}, dir / "out");
  EXPECT_EQ(s["lidar"]["messages"], 20u);
  EXPECT_EQ(s["lidar"]["used"], 19u);
  EXPECT_EQ(s["lidar"]["dropped"], 1u);
  EXPECT_NE(s["lidar"]["first_error"].get<std::string>().find("CustomMsg"), std::string::npos);
}

TEST(BagReplay, AmbiguousOrMissingTopicsAreRefusedByName) {
  const fs::path dir = temp_dir("ambiguous");
  const fs::path bag = write_bag(dir, {.second_cloud_topic = true});
  try {
    replay_bag(bag, {}, dir / "out");
    FAIL() << "two PointCloud2 topics must not be guessed between";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/other/points"), std::string::npos) << e.what();
  }
  ReplayConfig c;
  c.lidar_topic = "/livox/lidar";
  EXPECT_NO_THROW(replay_bag(bag, c, dir / "out"));
  c.imu_topic = "/nope";
  EXPECT_THROW(replay_bag(bag, c, dir / "out"), std::invalid_argument);
}

std::vector<nlohmann::json> diagnostics(const fs::path& out) {
  std::ifstream in(out / "diagnostics.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

TEST(BagReplay, EachCycleTakesWhatIsStampedUpToItAndTheBagsEndStepsTheLastPeriod) {
  // The bag runs from 1000.0 to 1002.0 s, the odometry at 1 m/s: cycles at 0.1, 0.2, ... 2.0 s
  // after the epoch (1000 s), and the one at t already holds the odometry stamped t (x = t); the
  // last, at 2.0 s, runs when the bag ends, no message coming after it.
  const fs::path dir = temp_dir("grid");
  const auto s = replay_bag(write_bag(dir, {.moving = true}), {}, dir / "out");
  const auto lines = diagnostics(dir / "out");
  ASSERT_EQ(lines.size(), 20u);
  EXPECT_EQ(s["cycles"], 20u);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const double t = 0.1 * double(k + 1);
    EXPECT_NEAR(lines[k]["t"].get<double>(), t, 1e-9);
    EXPECT_NEAR(lines[k]["robot"][0].get<double>(), t, 1e-6) << "cycle at " << t;
  }
  EXPECT_TRUE(lines.back()["tracks"].is_array());
}

TEST(BagReplay, AStampFarAheadIsDroppedInsteadOfSteppingUpToIt) {
  const fs::path dir = temp_dir("jump");
  const fs::path bag = dir / "in.mcap";
  {
    formats::McapWriter w(bag);
    const auto pc2 = formats::ros2::point_cloud2_schema(), imu = formats::ros2::imu_schema();
    const auto lidar_ch = w.add_channel(w.add_schema(pc2.name, "ros2msg", pc2.text), "/livox/lidar", "cdr");
    const auto imu_ch = w.add_channel(w.add_schema(imu.name, "ros2msg", imu.text), "/livox/imu", "cdr");
    for (int k = 0; k < 10; ++k) {
      const double t = 1000.0 + 0.1 * k;
      const auto ns = static_cast<std::uint64_t>(std::llround(t * 1e9));
      w.write(lidar_ch, ns, ns, formats::ros2::encode(formats::ros2::to_point_cloud2(wall_frame(t), "livox_frame")));
      formats::ros2::Imu m;
      // One sample 30 years late (a broken clock): stepping 10 Hz up to it would never end.
      m.header.stamp = formats::ros2::Time::from_seconds(k == 5 ? t + 1e9 : t);
      m.linear_acceleration = {0.0, 0.0, 1.0};
      w.write(imu_ch, ns, ns, formats::ros2::encode(m));
    }
    w.close();
  }
  ReplayConfig c;
  c.odometry_topic = "none";
  const auto s = replay_bag(bag, c, dir / "out");
  EXPECT_EQ(s["imu"]["dropped"], 1u);
  EXPECT_EQ(s["imu"]["used"], 9u);
  EXPECT_LE(s["cycles"].get<std::size_t>(), 10u);
}

TEST(BagReplay, AnInitialPoseThatIsNotXYZYawIsRefused) {
  const fs::path dir = temp_dir("initial_pose");
  const fs::path bag = write_bag(dir, {});
  ReplayConfig c;
  c.initial_pose = {0.0, 0.0, 0.3};
  EXPECT_THROW(replay_bag(bag, c, dir / "out"), std::invalid_argument);
  c.initial_pose = {0.0, 0.0, 0.3, std::nan("")};
  EXPECT_THROW(replay_bag(bag, c, dir / "out"), std::invalid_argument);
}

TEST(BagReplay, FullPerceptionStartsAtTheInitialPoseInsteadOfWaitingForAStaticPeriod) {
  const fs::path dir = temp_dir("initial_pose_full");
  const fs::path bag = write_bag(dir, {});
  ReplayConfig c;
  c.odometry_topic = "none";
  c.pipeline.perception = "full";
  replay_bag(bag, c, dir / "own");
  EXPECT_NE(diagnostics(dir / "own").front()["stop_reason"].get<std::string>().find("odometry initialising"),
            std::string::npos);
  c.initial_pose = {1.0, 2.0, 0.3, 0.5};
  replay_bag(bag, c, dir / "placed");
  const auto lines = diagnostics(dir / "placed");
  ASSERT_FALSE(lines.empty());
  for (const auto& d : lines)
    EXPECT_EQ(d["stop_reason"].get<std::string>().find("waiting for a static period"), std::string::npos) << d.dump();
  const auto& last = lines.back()["robot"];
  EXPECT_NEAR(last[0].get<double>(), 1.0, 0.05);
  EXPECT_NEAR(last[1].get<double>(), 2.0, 0.05);
  EXPECT_NEAR(last[2].get<double>(), 0.5, 0.05);
}

TEST(BagReplay, AFileThatIsNotMcapIsAFormatError) {
  const fs::path dir = temp_dir("garbage");
  std::ofstream(dir / "in.mcap") << "this is not a bag";
  EXPECT_THROW(replay_bag(dir / "in.mcap", {}, dir / "out"), formats::FormatError);
}

TEST(LivoxCdr, RoundTripAndLyingPointCount) {
  const PointFrame f = wall_frame(12.25);
  const std::string cdr = encode_livox_custom_msg(f, "livox_frame");
  const PointFrame back = decode_livox_custom_msg(cdr);
  ASSERT_EQ(back.points.size(), f.points.size());
  EXPECT_DOUBLE_EQ(back.stamp, 12.25);
  EXPECT_NEAR(back.points[100].dt, f.points[100].dt, 1e-9);
  EXPECT_FLOAT_EQ(back.points[100].y, f.points[100].y);
  EXPECT_THROW(decode_livox_custom_msg(cdr.substr(0, cdr.size() - 5)), formats::FormatError);
}

}  // namespace
}  // namespace stepaside::ros2
