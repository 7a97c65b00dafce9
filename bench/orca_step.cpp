// The `orca` baseline controller: one velocity selection among 10 people and 50 static obstacle
// points (Orca::select: 60 half-planes, the 2D program, the 3D fallback when the crowd leaves no
// room), and one full OrcaPlanner cycle on the default 10 m x 10 m costmap at 0.05 m (obstacle
// points from the grid, limits, selection, command).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/random.hpp"
#include "planning/orca_planner.hpp"

namespace {

using namespace stepaside;

constexpr int kPeople = 10;
constexpr int kObstacles = 50;

// People scattered around the robot walking in all directions, some toward it.
std::vector<planning::OrcaNeighbour> people(double spread) {
  std::vector<planning::OrcaNeighbour> out;
  for (int i = 0; i < kPeople; ++i) {
    const double heading = 0.63 * i, speed = 0.8 + 0.07 * i;
    const Eigen::Vector2d at(spread * std::cos(1.1 * i), spread * std::sin(1.7 * i));
    out.push_back({at, speed * Eigen::Vector2d(std::cos(heading), std::sin(heading)), 0.3});
  }
  return out;
}

void BM_OrcaSelect(benchmark::State& state, double spread) {
  // Two walls of a 3 m corridor, 25 points each, 0.2 m apart along them.
  std::vector<Eigen::Vector2d> obstacles;
  for (int i = 0; i < kObstacles; ++i) obstacles.emplace_back(-2.5 + 0.2 * (i / 2), i % 2 == 0 ? -1.5 : 1.5);
  const std::vector<planning::OrcaNeighbour> crowd = people(spread);
  const planning::Orca orca;
  planning::OrcaQuery query;
  query.velocity = {0.6, 0.1};
  query.preferred_velocity = {1.0, 0.0};
  query.people = crowd;
  query.obstacles = obstacles;
  query.obstacle_radius = 0.035;
  bool fallback = false;
  for (auto _ : state) {
    const planning::OrcaResult result = orca.select(query);
    benchmark::DoNotOptimize(result.velocity.x());
    fallback = result.fallback;
  }
  state.counters["fallback"] = fallback ? 1.0 : 0.0;
}
// People 1-3 m away: room to pass. Packed within 1 m: the 3D fallback.
void BM_OrcaSelect10People50Obstacles(benchmark::State& state) { BM_OrcaSelect(state, 3.0); }
void BM_OrcaSelect10People50ObstaclesCrowded(benchmark::State& state) { BM_OrcaSelect(state, 1.0); }

void BM_OrcaPlannerCycle(benchmark::State& state) {
  // A room of the default local costmap's size with 0.2 m walls and a pillar.
  OccupancyGrid grid(200, 200, 0.05, Eigen::Vector2d(-5.0, -5.0));
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c) {
      const Eigen::Vector2d p = grid.center_of(c, r);
      if (std::abs(p.x()) > 4.6 || std::abs(p.y()) > 2.8 || (p - Eigen::Vector2d(1.5, 1.0)).norm() < 0.3)
        grid.at(c, r) = OccupancyGrid::kOccupied;
    }
  const DistanceField field(grid);
  std::vector<prediction::PredictedPerson> crowd;
  for (const planning::OrcaNeighbour& p : people(3.0))
    crowd.push_back({static_cast<prediction::TrackId>(crowd.size()), p.position, p.velocity});
  const planning::OrcaPlanner planner;
  planning::OrcaRequest request;
  request.start = Pose2(0.3, -0.2, 0.1);
  request.velocity = Command{0.6, 0.0, 0.0};
  request.goal = Pose2(4.0, 0.0, 0.0);
  request.field = &field;
  request.people = crowd;
  std::size_t obstacles = 0;
  for (auto _ : state) {
    const planning::OrcaPlan plan = planner.plan(request);
    benchmark::DoNotOptimize(plan.command.vx);
    obstacles = plan.obstacles.size();
  }
  state.counters["obstacles"] = static_cast<double>(obstacles);
}

BENCHMARK(BM_OrcaSelect10People50Obstacles)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OrcaSelect10People50ObstaclesCrowded)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OrcaPlannerCycle)->Unit(benchmark::kMicrosecond);

}  // namespace
