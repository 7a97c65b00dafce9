// One Pipeline control cycle (10 Hz) as the robot runs it: the period's LiDAR frame and IMU
// samples pushed, then step(). The input is the corridor_single scenario (the README's main
// job) recorded once in closed loop with the proactive pipeline, so the replayed cycles meet the
// person, predict a conflict, select avoidance points and plan around them as the live run did
// (the replay is deterministic and makes the same decisions). Every iteration is one cycle; at
// the end of the recording a fresh pipeline starts over (untimed).
//
// Full perception (LiDAR and IMU only) is the figure of issue 7 (<= 15 ms median on one core);
// truth perception, measured in the same run, is the baseline: the same cycle with ground-truth
// pose and people, i.e. everything but odometry and detection.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "eval/pipeline_controller.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace stepaside;

constexpr double kRecordSeconds = 24.0;  // the approach, the avoidance and the resumption

struct Recording {
  sim::Scenario scenario;
  pipeline::PipelineConfig config;
  std::vector<sim::SensorData> cycles;
};

Recording record(const std::string& perception) {
  Recording r;
  r.scenario = sim::load_scenario(std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios" / "corridor_single.yaml");
  r.scenario.duration = kRecordSeconds;
  r.config.perception = perception;
  sim::Simulator sim(r.scenario);
  eval::PipelineController controller("proactive", r.config, r.scenario);
  Command cmd;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance(cmd);
    r.cycles.push_back(data);
    cmd = controller.step(data);
  }
  return r;
}

void run(benchmark::State& state, const std::string& perception) {
  const Recording r = record(perception);
  auto controller = std::make_unique<eval::PipelineController>("proactive", r.config, r.scenario);
  std::size_t next = 0;
  std::size_t avoiding = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller->step(r.cycles[next]));
    if (controller->pipeline().diagnostics().state == behavior::State::kAvoiding) ++avoiding;
    if (++next == r.cycles.size()) {
      state.PauseTiming();
      controller = std::make_unique<eval::PipelineController>("proactive", r.config, r.scenario);
      next = 0;
      state.ResumeTiming();
    }
  }
  state.counters["avoiding_share"] =
      benchmark::Counter(static_cast<double>(avoiding), benchmark::Counter::kAvgIterations);
}

void BM_PipelineCycleFullPerception(benchmark::State& state) { run(state, "full"); }
void BM_PipelineCycleTruthPerception(benchmark::State& state) { run(state, "truth"); }

// A whole recording per repetition: 240 cycles.
BENCHMARK(BM_PipelineCycleFullPerception)->Unit(benchmark::kMillisecond)->Iterations(240);
BENCHMARK(BM_PipelineCycleTruthPerception)->Unit(benchmark::kMillisecond)->Iterations(240);

}  // namespace
