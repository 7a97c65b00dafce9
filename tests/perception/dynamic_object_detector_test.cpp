#include "perception/dynamic_object_detector.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace stepaside::perception {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios";

struct PointScores {
  long tp = 0, fp = 0, fn = 0;
  long objects = 0, frames = 0;
  double precision() const { return tp + fp > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 1.0; }
  double recall() const { return tp + fn > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 1.0; }
};

// Runs the detector on a simulated scenario with ground-truth poses (each point placed with the
// pose at its own time) and scores the points within 0.5-20 m of the sensor, from `score_from`
// on, against the simulator's labels (label > 0: on a person).
PointScores run(sim::Scenario sc, double duration, double score_from, sim::Controller& controller) {
  sc.duration = duration;
  sim::Simulator sim(sc);
  Command cmd;
  DynamicObjectDetector detector;
  const Pose3 T_base_lidar = sim.T_base_lidar();
  std::vector<StampedPose> trajectory = {{0.0, Pose3::from_pose2(sc.robot.start)}};
  PointScores s;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance(cmd);
    cmd = controller.step(data);
    // The period's poses, plus the last one of the previous period for the first points.
    trajectory.erase(trajectory.begin(), trajectory.end() - 1);
    trajectory.insert(trajectory.end(), data.truth_poses.begin(), data.truth_poses.end());
    for (const PointFrame& frame : data.lidar_frames) {
      const PosedCloud cloud = place_in_world(
          frame, [&](Time t) { return pose_at(trajectory, t) * T_base_lidar; });
      const Detection det = detector.process(cloud);
      if (frame.stamp < score_from) continue;
      ++s.frames;
      s.objects += static_cast<long>(det.objects.size());
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        const float range = (cloud.points[i] - cloud.origins[i]).norm();
        if (range < 0.5f || range > 20.f) continue;
        const bool person = frame.points[i].label > 0;
        if (det.dynamic[i] && person) ++s.tp;
        if (det.dynamic[i] && !person) ++s.fp;
        if (!det.dynamic[i] && person) ++s.fn;
      }
    }
  }
  return s;
}

// Paper experiment 1, shortened: the robot stands, one person walks at it from 6 m, starting at
// t = 2 s. Scored from 1 s after the person starts (before that they stand still, and a person
// standing still is static to a free-space test).
TEST(DynamicObjectDetector, FindsTheWalkingPersonWithGroundTruthPoses) {
  sim::PassiveController passive;
  const PointScores s = run(sim::load_scenario(kScenarios / "stationary_single.yaml"), 7.0, 3.0, passive);
  std::cout << "stationary_single 3-7 s: precision " << s.precision() << " recall " << s.recall()
            << " (tp " << s.tp << " fp " << s.fp << " fn " << s.fn << "), objects/frame "
            << static_cast<double>(s.objects) / static_cast<double>(s.frames) << "\n";
  EXPECT_GT(s.tp, 8000);
  EXPECT_GE(s.precision(), 0.98);
  // Measured 0.97 with the hall's ceiling (without one the beams above the person went to the
  // sky, that space was never seen free, and recall was 0.57).
  EXPECT_GE(s.recall(), 0.9);
  EXPECT_NEAR(static_cast<double>(s.objects) / static_cast<double>(s.frames), 1.0, 0.15);
}

// The static hall while the robot trots its loop: every detection is a false one. Points are
// placed with the true pose at their own time, so the gait's motion must not show up as motion.
TEST(DynamicObjectDetector, StaticSceneWhileTrottingGivesNoDetections) {
  const sim::Scenario sc = sim::load_scenario(kScenarios / "static_trot.yaml");
  sim::WaypointsController walker(sc.robot.path, sc.robot.loop_path, sc.waypoints);
  const PointScores s = run(sc, 8.0, 0.0, walker);
  std::cout << "static_trot 0-8 s: false dynamic points " << s.fp << " objects " << s.objects << " in "
            << s.frames << " frames\n";
  EXPECT_EQ(s.tp + s.fn, 0);
  EXPECT_LE(s.fp, 50);
  EXPECT_LE(s.objects, 2);
}

}  // namespace
}  // namespace stepaside::perception
