// One MID360 frame (0.1 s at 200,000 points/s = 20,000 beams) in a 30 m x 3 m corridor with
// 2 m walls, a few boxes and a pillar, and 10 people walking; the sensor drives down the
// corridor at 1 m/s with a trot's pitch. Target: <= 5 ms per frame on one core.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "sim/mid360.hpp"

namespace stepaside::sim {
namespace {

constexpr double kResolution = 0.05;

// Interior x in [0, 30], y in [-1.5, 1.5]; 0.2 m walls all round.
StaticWorld corridor() {
  const int wall = 4;  // cells
  const int cols = 600 + 2 * wall, rows = 60 + 2 * wall;
  OccupancyGrid map(cols, rows, kResolution, {-wall * kResolution, -1.5 - wall * kResolution});
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (r < wall || r >= rows - wall || c < wall || c >= cols - wall)
        map.at(c, r) = OccupancyGrid::kOccupied;
  std::vector<Box> boxes;
  for (const double x : {4.0, 11.0, 17.5, 24.0}) {
    Box box;
    box.center = {x, x < 15.0 ? 1.2 : -1.2, 0.4};
    box.size = {0.6, 0.5, 0.8};
    box.yaw = 0.2 * x;
    boxes.push_back(box);
  }
  Cylinder pillar;
  pillar.center = {20.0, 1.25};
  pillar.radius = 0.2;
  pillar.height = 2.0;
  return StaticWorld(map, 2.0, boxes, {pillar});
}

// 10 people spread along the corridor, half walking each way at 1.3 m/s; `t` in seconds.
std::vector<PersonBody> people_at(double t) {
  std::vector<PersonBody> people;
  for (int i = 0; i < 10; ++i) {
    PersonBody p;
    p.id = i + 1;
    const double direction = i % 2 == 0 ? 1.0 : -1.0;
    p.position = {3.0 + 2.5 * i + direction * 1.3 * t, -1.0 + 0.22 * i};
    p.heading = direction > 0 ? 0.0 : M_PI;
    p.height = 1.6 + 0.03 * i;
    p.gait_phase = 2.0 * M_PI * 0.9 * t + i;
    p.stride = 0.3;
    people.push_back(p);
  }
  return people;
}

Pose3 lidar_pose(double t) {  // base at 0.3 m driving +x at 1 m/s, MID360 0.15 m above it
  const double pitch = 0.07 * std::sin(2.0 * M_PI * 2.5 * t);
  return {quaternion_from_rpy(0.0, pitch, 0.0), Eigen::Vector3d(2.0 + t, 0.1, 0.45)};
}

void BM_Mid360CorridorFrame(benchmark::State& state) {
  const StaticWorld world = corridor();
  Mid360 lidar(Mid360Config{}, 1);
  const double period = 1.0 / lidar.config().frame_rate;
  PointFrame frame;
  frame.points.reserve(25000);
  double t0 = 0.0;
  std::size_t returns = 0;
  for (auto _ : state) {
    state.PauseTiming();
    // The sensor clock runs on; the motion restarts every 20 s to stay in the corridor.
    const double tau = std::fmod(t0, 20.0);
    const std::vector<PersonBody> people_t0 = people_at(tau), people_t1 = people_at(tau + period);
    const LidarScene scene{&world, t0, t0 + period, &people_t0, &people_t1};
    frame.stamp = t0;
    frame.points.clear();
    state.ResumeTiming();
    lidar.scan(scene, lidar_pose(tau), lidar_pose(tau + period), frame);
    benchmark::DoNotOptimize(frame.points.data());
    returns += frame.points.size();
    t0 += period;
  }
  state.counters["returns_per_frame"] =
      benchmark::Counter(static_cast<double>(returns) / state.iterations());
}
BENCHMARK(BM_Mid360CorridorFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stepaside::sim
