#include "sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sim/scenario.hpp"

namespace stepaside::sim {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios";

// An open floor with one person walking along +x past the origin.
Scenario open_floor(double duration) {
  Scenario sc;
  sc.name = "open";
  sc.duration = duration;
  sc.robot.start = Pose2(0.0, 0.0, 0.0);
  sc.robot.task = Task::stay(sc.robot.start);
  HumanSpec h;
  h.id = 1;
  h.model = HumanSpec::Model::kScripted;
  h.start = {-4.0, 1.5};
  h.waypoints = {{4.0, 1.5}};
  h.speed = 1.0;
  sc.humans = {h};
  return sc;
}

TEST(Simulator, ControlPeriodIsOneLidarFrameWithItsImuSamples) {
  Simulator sim(open_floor(1.0));
  const SensorData& d = sim.advance({});
  EXPECT_NEAR(d.time, 0.1, 1e-12);
  ASSERT_EQ(d.lidar_frames.size(), 1u);
  const PointFrame& f = d.lidar_frames[0];
  EXPECT_NEAR(f.stamp, 0.0, 1e-12);
  // 20,000 beams per frame; those that go up into the open sky return nothing.
  EXPECT_GT(f.points.size(), 1500u);  // on an open floor only the downward beams (-7..0 deg) hit
  EXPECT_LE(f.points.size(), 20001u);
  for (const auto& p : f.points) {
    ASSERT_GE(p.dt, 0.0f);
    ASSERT_LT(p.dt, 0.1f);
  }
  ASSERT_EQ(d.imu.size(), 20u);  // 200 Hz
  EXPECT_NEAR(d.imu.front().stamp, 0.005, 1e-12);
  EXPECT_NEAR(d.imu.back().stamp, 0.1, 1e-12);
  EXPECT_EQ(d.truth_poses.size(), d.imu.size());
  // Standing still: gravity on the accelerometer z axis.
  EXPECT_NEAR(d.imu.back().accel.z(), 9.81, 0.2);
}

TEST(Simulator, PersonPointsAreLabelledWhereThePersonIs) {
  Simulator sim(open_floor(5.0));
  int person_points = 0;
  while (!sim.done()) {
    const SensorData& d = sim.advance({});
    const Pose3 T_world_lidar = d.truth.T_world_base * sim.T_base_lidar();
    for (const auto& f : d.lidar_frames)
      for (const auto& p : f.points) {
        if (p.label != 1) continue;
        ++person_points;
        // The person is at most ~0.35 m from its centre line y = 1.5 (body + swung legs).
        const Eigen::Vector3d w = T_world_lidar * Eigen::Vector3d(p.x, p.y, p.z);
        ASSERT_NEAR(w.y(), 1.5, 0.45);
        ASSERT_LT(w.z(), 2.0);
      }
  }
  EXPECT_GT(person_points, 1000);
}

TEST(Simulator, DeterministicForASeedAndDifferentForAnother) {
  auto run = [](std::uint64_t seed) {
    Scenario sc = load_scenario(kScenarios / "demo.yaml");
    sc.seed = seed;
    sc.duration = 2.0;
    Simulator sim(sc);
    std::vector<float> xs;
    std::vector<double> accel;
    while (!sim.done()) {
      const SensorData& d = sim.advance({0.5, 0.0, 0.2});
      for (const auto& f : d.lidar_frames)
        for (const auto& p : f.points) xs.push_back(p.x);
      for (const auto& s : d.imu) accel.push_back(s.accel.x());
    }
    return std::make_pair(xs, accel);
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
}

TEST(Simulator, CollisionWithAPersonIsDetectedAndLoggedNotPrevented) {
  // A scripted person walks straight through a standing robot.
  Scenario sc = open_floor(9.0);
  sc.humans[0].start = {-4.0, 0.0};
  sc.humans[0].waypoints = {{4.0, 0.0}};
  Simulator sim(sc);
  while (!sim.done()) sim.advance({});
  ASSERT_EQ(sim.collisions().size(), 1u);
  EXPECT_EQ(sim.collisions()[0].kind, CollisionEvent::Kind::kPerson);
  // Contact starts when the 0.25 m disc reaches the 0.325 m half-length of the footprint.
  EXPECT_NEAR(sim.collisions()[0].t, 4.0 - 0.575, 0.02);
  EXPECT_LT(sim.min_person_clearance(), 0.0);
  // The person went on through (scripted walkers do not react).
  EXPECT_TRUE(sim.truth().people[0].arrived);
}

TEST(Simulator, WallCollisionIsDetected) {
  Scenario sc = load_scenario(kScenarios / "corridor_single.yaml");
  sc.humans.clear();
  sc.duration = 4.0;
  sc.robot.start = Pose2(5.0, 0.0, M_PI / 2);  // facing the wall 1.1 m away
  Simulator sim(sc, {.robot_present = true, .sensors = false});
  while (!sim.done()) sim.advance({0.8, 0.0, 0.0});
  ASSERT_FALSE(sim.collisions().empty());
  EXPECT_EQ(sim.collisions()[0].kind, CollisionEvent::Kind::kStatic);
  // The front of the trunk (0.325 m ahead) reaches the wall face at y = 1.1.
  EXPECT_GT(sim.truth().base.y(), 1.1 - 0.325 - 0.05);
}

TEST(Simulator, CounterfactualRunHasNoRobotAndIdenticalPeopleWhenTheyNeverMeetIt) {
  Scenario sc = open_floor(10.0);
  sc.humans[0].model = HumanSpec::Model::kSocialForce;
  // 50 m away the robot's social force is below the crowd's cut-off (exp(-d/B) < e^-30), so
  // only the random draws could make the runs differ, and they must not depend on the robot.
  sc.humans[0].start = {-4.0, 50.0};
  sc.humans[0].waypoints = {{4.0, 50.0}};
  Simulator with(sc), without(sc, {.robot_present = false, .sensors = false});
  while (!with.done()) with.advance({});
  while (!without.done()) without.advance({});
  EXPECT_TRUE(with.collisions().empty());
  EXPECT_TRUE(std::isinf(without.min_person_clearance()));
  const PersonState a = with.truth().people[0];  // truth() returns by value: copy, don't refer
  const PersonState b = without.truth().people[0];
  EXPECT_EQ(a.arrival_time, b.arrival_time);
  EXPECT_EQ(a.path_length, b.path_length);
}

}  // namespace
}  // namespace stepaside::sim
