// One LIO step per simulated MID360 frame of the static hall trot (with its ceiling every beam
// returns: about 20,000 points a frame): the frame's IMU samples and the frame itself, with
// downsampling, the filter updates, deskewing every point and the map update. The sensor data is
// simulated beforehand; the odometry is warmed up on the first 4 s (its map built), then timed
// frame by frame on the next 4 s, a fresh odometry for each repetition.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "eval/lio_eval.hpp"
#include "eval/sim_run.hpp"
#include "lio/make_odometry.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace stepaside;

constexpr int kWarmupFrames = 40;
constexpr int kTimedFrames = 40;

struct Period {
  std::vector<ImuSample> imu;
  std::vector<PointFrame> frames;
};

struct Recording {
  sim::Scenario scenario;
  Pose3 start;
  std::vector<Period> periods;
};

const Recording& recording() {
  static const Recording r = [] {
    Recording rec;
    rec.scenario = sim::load_scenario(std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios" / "static_trot.yaml");
    rec.scenario.duration = 0.1 * (kWarmupFrames + kTimedFrames);
    sim::Simulator sim(rec.scenario);
    rec.start = sim.truth().T_world_base;
    auto controller = eval::make_controller(rec.scenario.controller, rec.scenario);
    Command cmd;
    while (!sim.done()) {
      const sim::SensorData& data = sim.advance(cmd);
      cmd = controller->step(data);
      rec.periods.push_back({data.imu, data.lidar_frames});
    }
    return rec;
  }();
  return r;
}

void run(benchmark::State& state, const std::string& odometry) {
  const Recording& rec = recording();
  lio::LioConfig config = eval::config_for_scenario(rec.scenario, {});
  config.odometry = odometry;
  const auto odom = lio::make_odometry(config);
  odom->initialize(rec.start, 0.0);
  std::size_t next = 0;
  const auto step = [&] {
    const Period& p = rec.periods[next++];
    for (const auto& s : p.imu) odom->push_imu(s);
    std::size_t n = 0;
    for (const auto& f : p.frames) n += odom->push_frame(f).points.size();
    return n;
  };
  while (next < static_cast<std::size_t>(kWarmupFrames)) step();
  std::size_t points = 0;
  for (auto _ : state) points += step();
  state.counters["points_per_frame"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
}

BENCHMARK_CAPTURE(run, pointwise, std::string("pointwise"))->Iterations(kTimedFrames)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, frame, std::string("frame"))->Iterations(kTimedFrames)->Unit(benchmark::kMillisecond);

}  // namespace
