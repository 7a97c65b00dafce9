#include "eval/suite.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "formats/format_error.hpp"

namespace stepaside::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kScenarios = fs::path(STEPASIDE_SOURCE_DIR) / "scenarios";

// A suite text as if it were scenarios/test_suite.yaml (so `file:` names resolve there).
Suite parse(const std::string& text) { return parse_suite(text, kScenarios / "test_suite.yaml"); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const formats::FormatError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Suite, TheShippedSuiteHasIssueSevensScenarios) {
  const Suite suite = load_suite(kScenarios / "suite.yaml");
  std::vector<std::string> names;
  for (const SuiteScenario& s : suite.scenarios) names.push_back(s.name);
  EXPECT_THAT(names, ::testing::ElementsAre("stationary_single", "stationary_multi", "corridor_single", "corridor_multi",
                                            "hall_crossing", "corridor_overtaking", "doorway", "non_yielding",
                                            "crowd_replay"));
  for (const SuiteScenario& s : suite.scenarios) {
    if (s.name == "crowd_replay") continue;
    ASSERT_TRUE(s.nominal) << s.name;
    // short enough for a 20-seed bench: the new scenarios are <= 42 s; the paper's corridors
    // need longer (2 s of warm-up, 20 m at 0.8 m/s, and the time spent letting people pass)
    EXPECT_LE(s.nominal->duration, 47.0) << s.name;
  }
  const SuiteScenario& crowd = suite.scenarios.back();
  if (fs::exists(fs::path(STEPASIDE_SHARED_DIR) / "data/pedestrians/zara01/obsmat.txt")) {
    ASSERT_TRUE(crowd.nominal);
    EXPECT_GT(crowd.nominal->humans.size(), 5u) << "a crowd, not a person";
  } else {
    EXPECT_FALSE(crowd.nominal);
    EXPECT_THAT(crowd.skip_reason, HasSubstr("absent"));
  }
  EXPECT_TRUE(suite.scenarios[0].head_on && suite.scenarios[0].disturbance);
  EXPECT_TRUE(suite.scenarios[7].non_yielding);
  EXPECT_DOUBLE_EQ(suite.acceptance.min_clearance, 0.5);
}

TEST(Suite, ErrorsNameTheFileLineAndKey) {
  EXPECT_THAT(error_of("scenarios:\n  - file: corridor_single.yaml\n    encouters: 2\n"),
              HasSubstr("test_suite.yaml:3:5: scenarios[0].encouters: unknown key (did you mean 'encounters'?)"));
  EXPECT_THAT(error_of("scenarios:\n  - file: nowhere.yaml\n"), HasSubstr("does not exist"));
  EXPECT_THAT(error_of("scenarios:\n  - file: corridor_single.yaml\n    randomise: {speed: [0.2, -0.2]}\n"),
              HasSubstr("randomise.speed: expected [lo, hi] with lo <= hi"));
  EXPECT_THAT(error_of("scenarios:\n  - file: corridor_single.yaml\n    randomise: {speed: [-1.5, 0.0]}\n"),
              HasSubstr("would stop them"));
  EXPECT_THAT(error_of("scenarios:\n  - file: corridor_single.yaml\n    randomise: {person_offset: [-1, 0]}\n"),
              HasSubstr("half-widths must be >= 0"));
  EXPECT_THAT(error_of("scenarios:\n  - file: corridor_single.yaml\n  - file: corridor_single.yaml\n"),
              HasSubstr("already in the suite"));
  EXPECT_THAT(error_of("scenarios: []\n"), HasSubstr("no scenarios"));
  EXPECT_THAT(error_of("scenarios:\n  - file: corridor_single.yaml\nacceptance: {min_clearence: 1}\n"),
              HasSubstr("did you mean 'min_clearance'"));
  EXPECT_THAT(error_of("scenario: []\n"), HasSubstr("unknown key"));
}

TEST(Suite, AScenarioWhoseRecordingIsAbsentIsSkippedNotAnError) {
  const fs::path dir = fs::temp_directory_path() / "stepaside_suite_missing_recording";
  fs::create_directories(dir);
  std::ofstream(dir / "crowd.yaml") << "duration: 5\nrobot: {start: [0, 0]}\n"
                                       "humans:\n  - {replay: ../no_such_folder/obsmat.txt, frame_period: 0.04}\n";
  const Suite suite = parse_suite("scenarios:\n  - file: crowd.yaml\n", dir / "suite.yaml");
  ASSERT_EQ(suite.scenarios.size(), 1u);
  EXPECT_FALSE(suite.scenarios[0].nominal);
  EXPECT_THAT(suite.scenarios[0].skip_reason, HasSubstr("no_such_folder/obsmat.txt"));
  EXPECT_THROW(suite_scenario(suite.scenarios[0], 1), std::invalid_argument);
}

TEST(Suite, SeedOneIsTheFileAndOtherSeedsDrawWithinTheRanges) {
  const Suite suite = parse(
      "scenarios:\n  - file: corridor_multi.yaml\n"
      "    randomise: {person_offset: [0.5, 0.2], speed: [-0.1, 0.2], start_time: [0.0, 1.5],"
      " robot_offset: [0.3, 0.2, 0.05]}\n");
  const SuiteScenario& entry = suite.scenarios[0];
  const sim::Scenario& nominal = *entry.nominal;

  const sim::Scenario one = suite_scenario(entry, 1);
  EXPECT_EQ(one.seed, 1u);
  for (std::size_t i = 0; i < one.humans.size(); ++i) {
    EXPECT_EQ(one.humans[i].start, nominal.humans[i].start);
    EXPECT_EQ(one.humans[i].speed, nominal.humans[i].speed);
  }

  bool moved = false;
  for (std::uint64_t seed = 2; seed < 40; ++seed) {
    const sim::Scenario sc = suite_scenario(entry, seed);
    EXPECT_EQ(sc.seed, seed);
    EXPECT_LE(std::abs(sc.robot.start.t.x() - nominal.robot.start.t.x()), 0.3);
    EXPECT_LE(std::abs(sc.robot.start.t.y() - nominal.robot.start.t.y()), 0.2);
    EXPECT_EQ(sc.robot.task.goal.t, nominal.robot.task.goal.t) << "the goal stays where the file puts it";
    for (std::size_t i = 0; i < sc.humans.size(); ++i) {
      const sim::HumanSpec &h = sc.humans[i], &n = nominal.humans[i];
      const Eigen::Vector2d shift = h.start - n.start;
      EXPECT_LE(std::abs(shift.x()), 0.5);
      EXPECT_LE(std::abs(shift.y()), 0.2);
      // the whole path moves with the start
      EXPECT_NEAR((h.waypoints.back() - n.waypoints.back() - shift).norm(), 0.0, 1e-12);
      EXPECT_GE(h.speed - n.speed, -0.1);
      EXPECT_LE(h.speed - n.speed, 0.2);
      EXPECT_GE(h.start_time - n.start_time, 0.0);
      EXPECT_LE(h.start_time - n.start_time, 1.5);
      moved = moved || shift.norm() > 0.05;
    }
  }
  EXPECT_TRUE(moved);

  // Deterministic, and each seed its own draw.
  const sim::Scenario a = suite_scenario(entry, 7), b = suite_scenario(entry, 7), c = suite_scenario(entry, 8);
  EXPECT_EQ(a.humans[0].start, b.humans[0].start);
  EXPECT_EQ(a.robot.start.t, b.robot.start.t);
  EXPECT_NE(a.humans[0].start, c.humans[0].start);
  EXPECT_THROW(suite_scenario(entry, 0), std::invalid_argument);
}

TEST(Suite, AStandingRobotHoldsItsShiftedStart) {
  const Suite suite = parse("scenarios:\n  - file: stationary_single.yaml\n    randomise: {robot_offset: [0.4, 0.4, 0.2]}\n");
  const sim::Scenario sc = suite_scenario(suite.scenarios[0], 3);
  ASSERT_EQ(sc.robot.task.kind, Task::Kind::kStay);
  EXPECT_EQ(sc.robot.task.goal.t, sc.robot.start.t);
  EXPECT_DOUBLE_EQ(sc.robot.task.goal.yaw, sc.robot.start.yaw);
  EXPECT_GT((sc.robot.start.t - suite.scenarios[0].nominal->robot.start.t).norm(), 0.0);
}

TEST(Suite, ReplayedPeopleMoveTogether) {
  const fs::path dir = fs::temp_directory_path() / "stepaside_suite_replay";
  fs::create_directories(dir);
  // two recorded people (Social-GAN columns: frame id x y), 10 frames of 0.4 s
  {
    std::ofstream rec(dir / "two.txt");
    for (int f = 0; f < 10; ++f) rec << f << "\t1\t" << 0.5 * f << "\t0\n" << f << "\t2\t" << 0.5 * f << "\t1\n";
  }
  std::ofstream(dir / "replay.yaml") << "duration: 5\nrobot: {start: [-3, 0]}\nhumans:\n  - {replay: two.txt, frame_period: 0.4}\n";
  const Suite suite = parse_suite(
      "scenarios:\n  - file: replay.yaml\n    randomise: {replay_offset: [1.0, 1.0], replay_time: [0.5, 1.0]}\n",
      dir / "suite.yaml");
  const sim::Scenario nominal = *suite.scenarios[0].nominal, sc = suite_scenario(suite.scenarios[0], 5);
  ASSERT_EQ(sc.humans.size(), 2u);
  const Eigen::Vector2d shift0 = sc.humans[0].samples[3].second - nominal.humans[0].samples[3].second;
  const Eigen::Vector2d shift1 = sc.humans[1].samples[3].second - nominal.humans[1].samples[3].second;
  EXPECT_NEAR((shift0 - shift1).norm(), 0.0, 1e-12) << "one common shift";
  EXPECT_LE(shift0.cwiseAbs().maxCoeff(), 1.0);
  const double dt = sc.humans[0].samples[0].first - nominal.humans[0].samples[0].first;
  EXPECT_GE(dt, 0.5);
  EXPECT_LE(dt, 1.0);
  EXPECT_DOUBLE_EQ(sc.humans[1].samples[0].first - nominal.humans[1].samples[0].first, dt);
  EXPECT_EQ(sc.humans[0].start, sc.humans[0].samples.front().second);
}

}  // namespace
}  // namespace stepaside::eval
