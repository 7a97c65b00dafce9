#include "pipeline/mcap_topics.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include "common/temp_dir.hpp"
#include "formats/mcap_reader.hpp"
#include "formats/ros2_msgs.hpp"

namespace stepaside::pipeline {
namespace {

using McapTopicsTest = testing::TempDirTest;

struct Logged {
  double t;
  std::string data;
};

// A person walks at 1.3 m/s through the pose a robot holds at the origin; every cycle is
// written. Returns each topic's messages in time order, and the cycles' diagnostics.
std::map<std::string, std::vector<Logged>> run_head_on(const std::filesystem::path& path,
                                                       std::vector<CycleDiagnostics>& cycles) {
  {
    formats::McapWriter writer(path);
    McapTopics topics(writer, "world");
    Pipeline p;
    p.set_task(Task::stay(Pose2()), 0.0);
    for (int k = 1; k <= 120; ++k) {
      const Time t = 0.1 * k;
      p.push_odometry({t, Pose3::from_pose2(p.diagnostics().robot), {}});
      PointFrame f;
      f.stamp = t;
      p.push_points(f);
      const ObservedPerson person{1, Eigen::Vector2d(6.0 - 1.3 * t, 0.0)};
      p.push_people(t, std::span(&person, 1));
      p.step(t);
      topics.write(p, 100.0 + t);
      cycles.push_back(p.diagnostics());
    }
    writer.close();
  }
  std::map<std::string, std::vector<Logged>> by_topic;
  formats::McapReader::open(path).read_indexed([&](const formats::McapMessageView& m) {
    by_topic[m.channel.topic].push_back({static_cast<double>(m.log_time) * 1e-9, std::string(m.data)});
  });
  return by_topic;
}

TEST_F(McapTopicsTest, ACycleShowsItsTracksAvoidancePointFieldAndState) {
  std::vector<CycleDiagnostics> cycles;
  const auto topics = run_head_on(dir_ / "run.mcap", cycles);
  for (const char* topic : {"/stepaside/tracks", "/stepaside/avoidance", "/stepaside/plan", "/stepaside/dynamic_points",
                            "/stepaside/state"})
    ASSERT_EQ(topics.at(topic).size(), cycles.size()) << topic;
  EXPECT_NEAR(topics.at("/stepaside/state").front().t, 100.1, 1e-9);

  // The first avoiding cycle: the track is drawn at risk, x* where the selector put it.
  std::size_t k = 0;
  while (k < cycles.size() && !(cycles[k].avoidance && cycles[k].state == behavior::State::kAvoiding)) ++k;
  ASSERT_LT(k, cycles.size()) << "the robot never avoided";
  const auto tracks = nlohmann::json::parse(topics.at("/stepaside/tracks")[k].data);
  EXPECT_EQ(tracks["deletions"][0]["type"], 1);  // everything earlier goes first
  ASSERT_EQ(tracks["entities"].size(), cycles[k].tracks.size());
  const auto& track = tracks["entities"][0];
  EXPECT_EQ(track["frame_id"], "world");
  bool at_risk = false;
  for (const auto& kv : track["metadata"]) at_risk |= kv["key"] == "at_risk" && kv["value"] == "true";
  EXPECT_TRUE(at_risk);
  EXPECT_NEAR(track["cylinders"][0]["pose"]["position"]["x"].get<double>(), cycles[k].tracks[0].position.x(), 1e-9);
  EXPECT_GT(track["lines"][0]["points"].size(), 5u);  // the predicted path

  const auto avoidance = nlohmann::json::parse(topics.at("/stepaside/avoidance")[k].data);
  ASSERT_EQ(avoidance["entities"].size(), 1u);
  const auto& spheres = avoidance["entities"][0]["spheres"];
  ASSERT_GE(spheres.size(), 2u);
  const auto& chosen = spheres.back();  // x* is drawn last, larger than the candidates
  EXPECT_NEAR(chosen["pose"]["position"]["x"].get<double>(), cycles[k].avoidance->point.x(), 1e-9);
  EXPECT_NEAR(chosen["pose"]["position"]["y"].get<double>(), cycles[k].avoidance->point.y(), 1e-9);
  EXPECT_GT(chosen["size"]["x"].get<double>(), spheres.front()["size"]["x"].get<double>());

  EXPECT_EQ(formats::ros2::decode_string(topics.at("/stepaside/state")[k].data).data, "AVOIDING");
  // The first cycles stand for the warm-up, and the state says why.
  EXPECT_EQ(formats::ros2::decode_string(topics.at("/stepaside/state").front().data).data,
            "IDLE: stopped: perception warming up: 0.0 of 2.0 s");

  // The field: 0.1 m cells of float32 U while avoiding; after the encounter one empty grid.
  const auto& fields = topics.at("/stepaside/potential_field");
  ASSERT_GE(fields.size(), 2u);
  const auto first = nlohmann::json::parse(fields.front().data);
  EXPECT_NEAR(first["cell_size"]["x"].get<double>(), 0.1, 1e-9);
  const auto columns = first["column_count"].get<std::size_t>();
  const auto rows = first["data"].get<std::string>().size() / 4 * 3 / 4 / columns;  // base64 -> bytes -> cells
  EXPECT_GT(columns, 10u);
  EXPECT_GT(rows, 10u);
  EXPECT_EQ(first["fields"][0]["type"], 7);  // FLOAT32
  const auto last = nlohmann::json::parse(fields.back().data);
  ASSERT_FALSE(cycles.back().avoidance) << "still avoiding at the end: the test needs a longer run";
  EXPECT_EQ(last["column_count"], 0);
  EXPECT_EQ(last["data"], "");
  std::size_t empty = 0;
  for (const auto& f : fields) empty += nlohmann::json::parse(f.data)["column_count"] == 0;
  EXPECT_GE(empty, 1u);
  EXPECT_LE(empty, 3u);  // one per encounter that ended, not one per idle cycle
}

TEST_F(McapTopicsTest, RejectsStampsThatAreNotRos2TimesAndBadSettings) {
  formats::McapWriter writer(dir_ / "bad.mcap");
  McapTopics topics(writer, "world");
  Pipeline p;
  EXPECT_THROW(topics.write(p, std::nan("")), std::invalid_argument);
  EXPECT_THROW(topics.write(p, -1.0), std::invalid_argument);
  McapTopicsConfig c;
  c.field_cell = 0.0;
  EXPECT_THROW(McapTopics(writer, "world", c), std::invalid_argument);
  c = {};
  c.ellipse_stride = 0;
  EXPECT_THROW(McapTopics(writer, "world", c), std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::pipeline
