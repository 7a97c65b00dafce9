#include "perception/perception_step.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <limits>
#include <set>

#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace stepaside::perception {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios";

// Paper experiment 1, shortened: the robot stands, one person walks at it from 6 m at 1.3 m/s
// from t = 2 s. With ground-truth poses the person becomes one confirmed track, soon after they
// start, that keeps its id and whose velocity follows theirs.
TEST(PerceptionStep, OneWalkingPersonIsOneTrackWithTheirVelocity) {
  sim::Scenario sc = sim::load_scenario(kScenarios / "stationary_single.yaml");
  sc.duration = 6.0;
  sim::Simulator sim(sc);
  PerceptionStep step;
  const Pose3 T_base_lidar = sim.T_base_lidar();
  std::vector<StampedPose> trajectory = {{0.0, Pose3::from_pose2(sc.robot.start)}};
  std::set<int> ids;
  double first_confirmed = std::numeric_limits<double>::infinity(), worst_speed_error = 0.0;
  int frames_with_track = 0, scored = 0;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance({});
    trajectory.erase(trajectory.begin(), trajectory.end() - 1);
    trajectory.insert(trajectory.end(), data.truth_poses.begin(), data.truth_poses.end());
    for (const PointFrame& frame : data.lidar_frames) {
      const PosedCloud cloud = place_in_world(frame, [&](Time t) { return pose_at(trajectory, t) * T_base_lidar; });
      const PerceptionFrame out = step.process(frame.stamp, cloud);
      ASSERT_TRUE(out.accepted);
      for (const Track& t : out.tracks) ids.insert(t.id);
      if (!out.tracks.empty()) first_confirmed = std::min(first_confirmed, frame.stamp);
      if (frame.stamp < 3.5) continue;
      ++scored;
      if (out.tracks.size() != 1) continue;
      ++frames_with_track;
      const Eigen::Vector2d truth = data.truth.people.at(0).velocity;
      worst_speed_error = std::max(worst_speed_error, (out.tracks[0].velocity() - truth).norm());
    }
  }
  std::cout << "first confirmed track at " << first_confirmed << " s; one track in " << frames_with_track << "/"
            << scored << " frames from 3.5 s; worst velocity error " << worst_speed_error << " m/s; ids "
            << ids.size() << "\n";
  EXPECT_EQ(ids.size(), 1u);
  // They start at 2 s and speed up over about half a second; measured 2.9 s (they must first
  // leave the occupied shell around where they stood, docs/perception.md).
  EXPECT_LE(first_confirmed, 3.0);
  EXPECT_GE(frames_with_track, scored - 1);
  EXPECT_LT(worst_speed_error, 0.35);
}

TEST(PerceptionStep, RejectsFramesOutOfOrderOrMalformedAndIgnoresNonFinitePoints) {
  PerceptionStep step;
  PosedCloud cloud;
  cloud.points = {{3.f, 0.f, 0.5f}, {std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f},
                  {std::numeric_limits<float>::infinity(), 1.f, 0.f}};
  cloud.origins.assign(3, Eigen::Vector3f(0.f, 0.f, 0.5f));
  EXPECT_TRUE(step.process(1.0, cloud).accepted);
  EXPECT_EQ(step.detector().frames(), 1);

  PerceptionFrame late = step.process(0.9, cloud);
  EXPECT_FALSE(late.accepted);
  EXPECT_NE(std::string(late.rejection), "");
  EXPECT_FALSE(step.process(std::numeric_limits<double>::quiet_NaN(), cloud).accepted);
  cloud.origins.pop_back();
  EXPECT_FALSE(step.process(1.1, cloud).accepted);
  EXPECT_EQ(step.rejected_frames(), 3);
  EXPECT_EQ(step.detector().frames(), 1);  // the map saw none of them

  EXPECT_TRUE(step.process(1.2, PosedCloud{}).accepted);  // an empty frame is fine
}

}  // namespace
}  // namespace stepaside::perception
