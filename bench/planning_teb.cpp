// One TimedElasticBand cycle (issue 6): the robot crosses a 14 m x 8 m hall toward a goal 8 m
// ahead (about 40 band poses at dt_ref 0.2 s), warm-started from the previous cycle, with 10
// people walking across it in random directions, each predicted over 3 s at 0.1 s; default 4
// outer x 5 inner iterations. Each iteration is one cycle of a closed loop (the command
// integrated for 0.1 s); when the robot is within 4 m of the goal robot and people start again,
// outside the timing. Target: <= 5 ms median, <= 15 ms at the 99th percentile, on one core.
// The footprint's circles (default 4) against TEB's two_circles (2), the baseline, in the same run.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

#include "core/random.hpp"
#include "planning/timed_elastic_band.hpp"

namespace stepaside::planning {
namespace {

constexpr double kPeriod = 0.1;

// Thread CPU time, ms: the percentiles are per core, and the machine may be shared.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

OccupancyGrid hall() {
  OccupancyGrid map(280, 160, 0.05, {-2.0, -4.0});
  for (int c = 0; c < map.width; ++c) {
    for (int r = 0; r < map.height; ++r) {
      const Eigen::Vector2d p = map.center_of(c, r);
      if (std::abs(p.y()) > 3.8 || p.x() < -1.8 || p.x() > 11.8) map.at(c, r) = OccupancyGrid::kOccupied;
    }
  }
  return map;
}

struct Walker {
  Eigen::Vector2d position, velocity;
};

std::vector<Walker> walkers(Rng& rng, int count) {
  std::vector<Walker> people;
  for (int k = 0; k < count; ++k) {
    const double heading = rng.uniform(-M_PI, M_PI), speed = rng.uniform(0.5, 1.3);
    people.push_back({{rng.uniform(1.0, 10.0), rng.uniform(-3.5, 3.5)},
                      speed * Eigen::Vector2d(std::cos(heading), std::sin(heading))});
  }
  return people;
}

std::vector<PredictedPerson> predictions(const std::vector<Walker>& people, Time now) {
  std::vector<PredictedPerson> out;
  for (const Walker& w : people) {
    PredictedPerson p;
    for (int k = 1; k <= 30; ++k) {
      const double dt = 0.1 * k;
      p.samples.push_back({now + dt, w.position + w.velocity * dt, (0.01 + 0.02 * dt) * Eigen::Matrix2d::Identity()});
    }
    out.push_back(std::move(p));
  }
  return out;
}

void BM_TebCycle(benchmark::State& state) {
  const OccupancyGrid map = hall();
  const DistanceField field(map);
  TebConfig config;
  config.kinematics = state.range(0) == 0 ? "omnidirectional" : "differential";
  config.footprint_circles = static_cast<int>(state.range(2));
  Rng rng(7);
  TimedElasticBand teb(config);
  const int count = static_cast<int>(state.range(1));
  std::vector<Walker> people = walkers(rng, count);
  Pose2 pose(0.0, 0.0, 0.0);
  const Pose2 goal(8.0, 0.0, 0.0);
  Command velocity;
  Time now = 0.0;
  std::vector<double> cycle_ms;
  double poses = 0.0, candidates = 0.0, reinitialised = 0.0, stalled = 0.0, band_time = 0.0, travelled = 0.0;
  for (auto _ : state) {
    const std::vector<PredictedPerson> predicted = predictions(people, now);
    TebRequest request;
    request.now = now;
    request.start = pose;
    request.velocity = velocity;
    request.goal = goal;
    request.field = &field;
    request.people = predicted;
    const double t0 = cpu_ms();
    const TebResult result = teb.plan(request);
    cycle_ms.push_back(cpu_ms() - t0);
    candidates += result.candidates;
    reinitialised += result.reinitialised ? 1.0 : 0.0;
    stalled += result.stalled ? 1.0 : 0.0;
    poses += teb.band() ? teb.band()->size() : 0;
    band_time += teb.band() ? teb.band()->total_time() : 0.0;

    state.PauseTiming();
    velocity = result.command;
    pose.t += pose.rotation() * Eigen::Vector2d(velocity.vx, velocity.vy) * kPeriod;
    travelled += std::hypot(velocity.vx, velocity.vy) * kPeriod;
    pose.yaw = wrap_angle(pose.yaw + velocity.wz * kPeriod);
    for (Walker& w : people) w.position += w.velocity * kPeriod;
    now += kPeriod;
    if ((pose.t - goal.t).norm() < 4.0) {
      pose = Pose2(0.0, 0.0, 0.0);
      velocity = {};
      people = walkers(rng, count);
      teb.clear();
    }
    state.ResumeTiming();
  }
  std::sort(cycle_ms.begin(), cycle_ms.end());
  const auto quantile = [&](double q) { return cycle_ms[static_cast<size_t>(q * (cycle_ms.size() - 1))]; };
  state.counters["p50_cpu_ms"] = quantile(0.5);
  state.counters["p99_cpu_ms"] = quantile(0.99);
  state.counters["poses"] = poses / static_cast<double>(cycle_ms.size());
  state.counters["candidates"] = candidates / static_cast<double>(cycle_ms.size());
  state.counters["reinitialised"] = reinitialised / static_cast<double>(cycle_ms.size());
  state.counters["stalled"] = stalled / static_cast<double>(cycle_ms.size());
  // The band's duration and the robot's mean speed say whether a long band is a slow one.
  state.counters["band_s"] = band_time / static_cast<double>(cycle_ms.size());
  state.counters["speed_mps"] = travelled / (kPeriod * static_cast<double>(cycle_ms.size()));
}
BENCHMARK(BM_TebCycle)
    ->ArgNames({"differential", "people", "circles"})
    ->Args({0, 10, 4})  // the target: the relaxed model among 10 people
    ->Args({0, 10, 2})  // the baseline: TEB's two circles
    ->Args({1, 10, 4})
    ->Args({0, 0, 4})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

}  // namespace
}  // namespace stepaside::planning
