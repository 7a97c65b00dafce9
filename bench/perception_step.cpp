// The whole perception step (ever-free detection, clustering, TSDF integration, ever-free
// update, tracking) on simulated MID360 frames of the hall, with a ceiling so that every beam returns
// (about 20,000 points a frame). Frames are simulated and placed with ground-truth per-point
// poses beforehand; the detector is warmed up on the first 4 s, then timed frame by frame on
// the following ones, cycling.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "perception/perception_step.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace stepaside;

constexpr int kWarmupFrames = 40;
constexpr int kTimedFrames = 40;

struct StampedCloud {
  Time t;
  perception::PosedCloud cloud;
};

std::vector<StampedCloud> simulate(const std::string& scenario) {
  sim::Scenario sc = sim::load_scenario(std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios" / scenario);
  sc.duration = 0.1 * (kWarmupFrames + kTimedFrames);
  sc.world.boxes.push_back({{0.0, 0.0, 3.1}, {30.0, 30.0, 0.2}, 0.0});  // ceiling at 3 m
  sim::Simulator sim(sc);
  std::unique_ptr<sim::Controller> controller;
  if (sc.controller == "waypoints")
    controller = std::make_unique<sim::WaypointsController>(sc.robot.path, sc.robot.loop_path, sc.waypoints);
  else
    controller = std::make_unique<sim::PassiveController>();
  std::vector<StampedPose> trajectory = {{0.0, Pose3::from_pose2(sc.robot.start)}};
  std::vector<StampedCloud> clouds;
  Command cmd;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance(cmd);
    cmd = controller->step(data);
    trajectory.erase(trajectory.begin(), trajectory.end() - 1);
    trajectory.insert(trajectory.end(), data.truth_poses.begin(), data.truth_poses.end());
    for (const PointFrame& f : data.lidar_frames)
      clouds.push_back({f.stamp, perception::place_in_world(f, [&](Time t) {
                          return perception::pose_at(trajectory, t) * sim.T_base_lidar();
                        })});
  }
  return clouds;
}

void run(benchmark::State& state, const std::string& scenario) {
  const auto clouds = simulate(scenario);
  perception::PerceptionStep step;
  for (int i = 0; i < kWarmupFrames; ++i) {
    const StampedCloud& c = clouds[static_cast<std::size_t>(i)];
    step.process(c.t, c.cloud);
  }
  // Cycling restarts the frames' clock: each pass is stamped a whole sequence later.
  double clock_offset = 0.0;
  std::size_t next = kWarmupFrames, points = 0, objects = 0, rays = 0;
  for (auto _ : state) {
    const StampedCloud& c = clouds[next];
    const perception::PerceptionFrame f = step.process(c.t + clock_offset, c.cloud);
    points += c.cloud.size();
    objects += f.detection.objects.size();
    rays += step.detector().map().rays_cast();
    benchmark::DoNotOptimize(f.tracks.data());
    if (++next == clouds.size()) {
      next = kWarmupFrames;
      clock_offset += 0.1 * static_cast<double>(clouds.size());
    }
  }
  state.counters["points_per_frame"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
  state.counters["objects_per_frame"] = benchmark::Counter(static_cast<double>(objects), benchmark::Counter::kAvgIterations);
  state.counters["rays_per_frame"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kAvgIterations);
  state.counters["blocks"] = static_cast<double>(step.detector().map().blocks().block_count());
}

void BM_PerceptionStepStandingPersonWalking(benchmark::State& state) { run(state, "stationary_single.yaml"); }
void BM_PerceptionStepTrottingStaticHall(benchmark::State& state) { run(state, "static_trot.yaml"); }

BENCHMARK(BM_PerceptionStepStandingPersonWalking)->Unit(benchmark::kMillisecond)->Iterations(kTimedFrames);
BENCHMARK(BM_PerceptionStepTrottingStaticHall)->Unit(benchmark::kMillisecond)->Iterations(kTimedFrames);

}  // namespace
