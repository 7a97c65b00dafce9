// The whole simulator: one control period (0.1 s = one MID360 frame) of the corridor scenario
// with 10 people, with and without sensor simulation. Real-time factor = 0.1 s / time per period.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace stepaside;

sim::Scenario corridor_with_ten_people() {
  sim::Scenario sc = sim::load_scenario(std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios/corridor_multi.yaml");
  sc.duration = 1e6;
  sc.humans.clear();
  for (int i = 0; i < 10; ++i) {
    sim::HumanSpec h;
    h.id = i + 1;
    const bool toward = i % 2 == 0;
    h.start = {toward ? 6.0 + 1.5 * i : 1.5 + 0.8 * i, -0.8 + 0.16 * i};
    h.waypoints = {{toward ? -1.5 : 23.5, h.start.y()}};
    h.speed = 1.1 + 0.04 * i;
    sc.humans.push_back(h);
  }
  return sc;
}

void run_periods(benchmark::State& state, bool sensors) {
  const sim::Scenario sc = corridor_with_ten_people();
  sim::Simulator sim(sc, {.robot_present = true, .sensors = sensors});
  std::size_t points = 0;
  for (auto _ : state) {
    const sim::SensorData& d = sim.advance({0.6, 0.0, 0.0});
    for (const auto& f : d.lidar_frames) points += f.points.size();
    benchmark::DoNotOptimize(d.time);
  }
  state.counters["points_per_period"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
  state.counters["real_time_factor"] =
      benchmark::Counter(0.1 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_SimulatorPeriodWithSensors(benchmark::State& state) { run_periods(state, true); }
void BM_SimulatorPeriodWithoutSensors(benchmark::State& state) { run_periods(state, false); }

BENCHMARK(BM_SimulatorPeriodWithSensors)->Unit(benchmark::kMillisecond)->Iterations(100);
BENCHMARK(BM_SimulatorPeriodWithoutSensors)->Unit(benchmark::kMillisecond)->Iterations(100);

}  // namespace
