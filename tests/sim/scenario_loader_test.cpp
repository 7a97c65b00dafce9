#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/temp_dir.hpp"
#include "formats/format_error.hpp"
#include "sim/scenario.hpp"

namespace stepaside::sim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(STEPASIDE_SOURCE_DIR) / "scenarios";

// One line of a Social-GAN trajectory file: frame, person id, x, y.
std::string fmt_line(int frame, int id, double x, double y) {
  return std::to_string(frame) + " " + std::to_string(id) + " " + std::to_string(x) + " " + std::to_string(y) + "\n";
}

TEST(ScenarioLoader, EveryShippedScenarioLoads) {
  int count = 0;
  const bool have_shared = fs::exists(fs::path(STEPASIDE_SHARED_DIR) / "data" / "pedestrians");
  for (const auto& entry : fs::directory_iterator(kScenarios)) {
    // suite.yaml lists scenarios (eval::Suite); crowd_replay replays ../shared's recordings.
    if (entry.path().extension() != ".yaml" || entry.path().filename() == "suite.yaml") continue;
    const bool replays_shared = entry.path().filename() == "crowd_replay.yaml";
    if (replays_shared && !have_shared) continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario sc = load_scenario(entry.path());
    EXPECT_FALSE(sc.name.empty());
    EXPECT_GT(sc.duration, 0.0);
    // The replayed sidewalk is open ground; every other scenario is indoors on a map.
    if (!replays_shared) {
      EXPECT_FALSE(sc.world.map.empty()) << "every indoor scenario has a map";
    }
    ++count;
  }
  EXPECT_GE(count, 7);
}

TEST(ScenarioLoader, ReadsWhatTheFileSays) {
  const Scenario sc = load_scenario(kScenarios / "corridor_single.yaml");
  EXPECT_EQ(sc.name, "corridor_single");
  EXPECT_EQ(sc.controller, "waypoints");
  EXPECT_EQ(sc.robot.task.kind, Task::Kind::kGoTo);
  EXPECT_DOUBLE_EQ(sc.robot.task.goal.x(), 20.0);
  ASSERT_EQ(sc.humans.size(), 1u);
  EXPECT_EQ(sc.humans[0].id, 1);
  EXPECT_EQ(sc.humans[0].model, HumanSpec::Model::kSocialForce);
  EXPECT_DOUBLE_EQ(sc.humans[0].waypoints.back().x(), -1.5);
  EXPECT_EQ(sc.world.map.resolution, 0.05);
}

TEST(ScenarioLoader, DocsQuoteEveryDefault) {
  std::ifstream in(fs::path(STEPASIDE_SOURCE_DIR) / "docs/scenarios.md");
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(docs.find("```yaml\n" + scenario_defaults_yaml() + "```"), std::string::npos)
      << "docs/scenarios.md is out of date: paste the output of `stepaside defaults` into it";
}

TEST(ScenarioLoader, ReplaysRecordedPedestrians) {
  const fs::path eth = fs::path(STEPASIDE_SHARED_DIR) / "data/pedestrians/eth/obsmat.txt";
  if (!fs::exists(eth)) GTEST_SKIP() << "reference recordings not found at " << eth << " (../shared is absent)";
  const fs::path dir = fs::temp_directory_path() / "stepaside_replay_scenario";
  fs::create_directories(dir);
  std::ofstream(dir / "r.yaml") << "duration: 20\nrobot: {start: [0, 0]}\nhumans:\n"
                                << "  - {replay: " << eth.string()
                                << ", frame_period: 0.0666666667, window: [100, 120], offset: [1, 2], time_offset: 3}\n";
  const Scenario sc = load_scenario(dir / "r.yaml");
  fs::remove_all(dir);
  ASSERT_GT(sc.humans.size(), 3u);
  for (std::size_t i = 0; i < sc.humans.size(); ++i) {
    const HumanSpec& h = sc.humans[i];
    EXPECT_EQ(h.id, static_cast<int>(i + 1));
    EXPECT_EQ(h.model, HumanSpec::Model::kReplay);
    ASSERT_GE(h.samples.size(), 2u);
    // Window [100, 120] s of the recording maps to [3, 23] s of the scenario.
    EXPECT_GE(h.samples.front().first, 3.0 - 1e-9);
    EXPECT_LE(h.samples.back().first, 23.0 + 1e-9);
  }
}

class ReplayWalk : public testing::TempDirTest {};

// People walk into a recording from afar and out of it, instead of appearing where its camera
// first sees them: one person walking +x at 1 m/s (frames 10..30 at 0.1 s), one standing.
TEST_F(ReplayWalk, WalkingPeopleAreExtendedStraightAtTheirEndVelocitiesStandingOnesAreNot) {
  std::string rec;
  for (int f = 10; f <= 30; ++f) rec += fmt_line(f, 1, 0.1 * f, 2.0) + fmt_line(f, 2, 5.0, 5.0);
  write("rec.txt", rec);
  const fs::path p = write("r.yaml", "duration: 10\nrobot: {start: [0, 0]}\nhumans:\n"
                                     "  - {replay: rec.txt, frame_period: 0.1, walk_in: 3, walk_out: 2}\n");
  const Scenario sc = load_scenario(p);
  ASSERT_EQ(sc.humans.size(), 2u);
  const auto& walker = sc.humans[0].samples;
  ASSERT_EQ(walker.size(), 21u + 2u);
  EXPECT_NEAR(walker.front().first, 1.0 - 3.0, 1e-9);
  EXPECT_NEAR(walker.front().second.x(), 1.0 - 3.0, 1e-9);
  EXPECT_NEAR(walker.front().second.y(), 2.0, 1e-9);
  EXPECT_NEAR(walker.back().first, 3.0 + 2.0, 1e-9);
  EXPECT_NEAR(walker.back().second.x(), 3.0 + 2.0, 1e-9);
  EXPECT_EQ(sc.humans[0].start, walker.front().second);
  EXPECT_EQ(sc.humans[1].samples.size(), 21u) << "a standing person is not extended";

  write("neg.yaml", "duration: 10\nrobot: {start: [0, 0]}\nhumans:\n"
                    "  - {replay: rec.txt, frame_period: 0.1, walk_in: -1}\n");
  try {
    load_scenario(dir_ / "neg.yaml");
    ADD_FAILURE() << "a negative walk_in was accepted";
  } catch (const formats::FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("walk_in: must not be negative"));
  }
}

class BadScenario : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    fs::copy(kScenarios / "maps", dir_ / "maps", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
  // The error for a scenario made of a valid base with `extra` appended to one section.
  std::string error_of(const std::string& text) {
    const fs::path p = write("s.yaml", text);
    try {
      load_scenario(p);
    } catch (const formats::FormatError& e) {
      return e.what();
    }
    return "";
  }
};

const std::string kRobot = "robot:\n  start: [0, 0, 0]\n";

TEST_F(BadScenario, ValidMinimalScenario) { EXPECT_EQ(error_of("duration: 5\n" + kRobot), ""); }

TEST_F(BadScenario, TypoInNestedKeyNamesFileLineAndKey) {
  const std::string e = error_of("duration: 5\n" + kRobot + "  gait:\n    frequncy: 3\n");
  EXPECT_THAT(e, HasSubstr("s.yaml:5:5: robot.gait.frequncy: unknown key (did you mean 'frequency'?)"));
}

TEST_F(BadScenario, UnknownTopLevelKey) {
  EXPECT_THAT(error_of("duration: 5\nsede: 3\n" + kRobot), HasSubstr("s.yaml:2:1: sede: unknown key (did you mean 'seed'?)"));
}

TEST_F(BadScenario, WrongType) {
  EXPECT_THAT(error_of("duration: five\n" + kRobot), HasSubstr("s.yaml:1:11: duration: expected a number, got 'five'"));
  EXPECT_THAT(error_of("duration: 5\nrobot:\n  start: 3\n"), HasSubstr("robot.start: expected a list"));
}

TEST_F(BadScenario, NanIsAnError) {
  EXPECT_THAT(error_of("duration: 5\n" + kRobot + "sensor: {range_noise: .nan}\n"),
              HasSubstr("sensor.range_noise: expected a finite number"));
}

TEST_F(BadScenario, MissingMapFile) {
  EXPECT_THAT(error_of("duration: 5\nworld: {map: maps/nope.yaml}\n" + kRobot),
              HasSubstr("s.yaml:2:14: world.map: map file"));
}

TEST_F(BadScenario, MissingRequired) {
  EXPECT_THAT(error_of(kRobot), HasSubstr("missing required key 'duration'"));
  EXPECT_THAT(error_of("duration: 5\n"), HasSubstr("missing required key 'robot'"));
}

TEST_F(BadScenario, HumansAreChecked) {
  EXPECT_THAT(error_of("duration: 5\n" + kRobot + "humans:\n  - {model: zombie, start: [0, 0], goal: [1, 1]}\n"),
              HasSubstr("humans[0].model: unknown model 'zombie'"));
  EXPECT_THAT(error_of("duration: 5\n" + kRobot + "humans:\n  - {start: [0, 0]}\n"),
              HasSubstr("humans[0]: a walker needs a 'goal' or 'waypoints'"));
  EXPECT_THAT(error_of("duration: 5\n" + kRobot + "humans:\n  - {start: [0, 0], goal: [1, 1], speed: -1}\n"),
              HasSubstr("humans[0].speed: must be positive"));
  EXPECT_THAT(error_of("duration: 5\n" + kRobot + "humans:\n  - {replay: nothing.txt, frame_period: 0.04}\n"),
              HasSubstr("humans[0].replay: replay file"));
}

TEST_F(BadScenario, TaskNeedsOneOfStayOrGoal) {
  EXPECT_THAT(error_of("duration: 5\nrobot:\n  start: [0, 0]\n  task: {}\n"), HasSubstr("give exactly one of"));
  EXPECT_THAT(error_of("duration: 5\nrobot:\n  start: [0, 0]\n  task: {goal: [1, 2], stay: true}\n"),
              HasSubstr("give exactly one of"));
}

TEST_F(BadScenario, SensorModelAndRanges) {
  EXPECT_THAT(error_of("duration: 5\n" + kRobot + "sensor: {model: velodyne}\n"), HasSubstr("unknown sensor model 'velodyne'"));
  EXPECT_THAT(error_of("duration: 5\n" + kRobot + "sensor: {range_min: 50}\n"), HasSubstr("need 0 <= range_min < range_max"));
}

}  // namespace
}  // namespace stepaside::sim
