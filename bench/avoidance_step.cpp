// One avoidance step on the default 10 m x 10 m grid at 0.05 m with 10 people: fuse the known
// map, 2000 static points and the people's swept footprints (with the exact distance transform),
// compute the potential field (goal placement included) and score 500 candidates. Target:
// <= 2 ms median on one core. The stages are also timed apart.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/random.hpp"
#include "planning/avoidance_point_selector.hpp"

namespace {

using namespace stepaside;
using prediction::PredictedPerson;

constexpr int kPeople = 10;

struct World {
  OccupancyGrid known;
  std::vector<Eigen::Vector3d> points;
  std::vector<PredictedPerson> people;
  Eigen::Vector2d robot{0.3, -0.2};

  World() : known(400, 400, 0.05, Eigen::Vector2d(-10.0, -10.0)) {
    // A 12 m x 8 m room with 0.2 m walls and a pillar.
    for (int r = 0; r < known.height; ++r)
      for (int c = 0; c < known.width; ++c) {
        const Eigen::Vector2d p = known.center_of(c, r);
        const bool wall = (std::abs(p.x()) > 5.8 && std::abs(p.x()) < 6.0 && std::abs(p.y()) < 4.0) ||
                          (std::abs(p.y()) > 3.8 && std::abs(p.y()) < 4.0 && std::abs(p.x()) < 6.0);
        const bool pillar = (p - Eigen::Vector2d(2.0, 2.0)).norm() < 0.3;
        if (wall || pillar) known.at(c, r) = OccupancyGrid::kOccupied;
      }
    // Four 0.6 m boxes of furniture seen by perception, 500 points each on their sides, some
    // above the height band.
    Rng rng(7);
    const Eigen::Vector2d boxes[] = {{-3.0, 2.5}, {-3.0, -2.5}, {4.0, -2.5}, {-1.0, 3.0}};
    for (const Eigen::Vector2d& box : boxes)
      for (int i = 0; i < 500; ++i) {
        const double s = rng.uniform(-0.3, 0.3);
        const int side = i % 4;
        const Eigen::Vector2d offset = side < 2 ? Eigen::Vector2d(s, side == 0 ? -0.3 : 0.3)
                                                : Eigen::Vector2d(side == 2 ? -0.3 : 0.3, s);
        points.emplace_back(box.x() + offset.x(), box.y() + offset.y(), rng.uniform(0.0, 1.2));
      }
    for (int i = 0; i < kPeople; ++i) {
      const double heading = 0.63 * i, speed = 0.8 + 0.07 * i;
      const Eigen::Vector2d at(3.5 * std::cos(1.1 * i), 2.5 * std::sin(1.7 * i));
      people.push_back({i, at, speed * Eigen::Vector2d(std::cos(heading), std::sin(heading))});
    }
  }
};

void BM_AvoidanceStep10People500Candidates(benchmark::State& state) {
  const World world;
  planning::LocalCostmap costmap;
  planning::PotentialField field;
  const planning::AvoidancePointSelector selector;
  planning::AvoidanceRequest request;
  request.robot = world.robot;
  request.people = world.people;
  for (auto _ : state) {
    costmap.update(world.robot, &world.known, world.points, world.people);
    field.compute(costmap, world.people);
    const planning::AvoidanceChoice choice = selector.select(costmap, field, request);
    benchmark::DoNotOptimize(choice.point.x());
    state.counters["feasible"] = static_cast<double>(choice.candidates.size());
  }
  state.counters["people"] = kPeople;
}

void BM_CostmapFusionAndDistanceTransform(benchmark::State& state) {
  const World world;
  planning::LocalCostmap costmap;
  for (auto _ : state) {
    costmap.update(world.robot, &world.known, world.points, world.people);
    benchmark::DoNotOptimize(costmap.static_field().at(100, 100));
  }
}

void BM_PotentialField(benchmark::State& state) {
  const World world;
  planning::LocalCostmap costmap;
  costmap.update(world.robot, &world.known, world.points, world.people);
  planning::PotentialField field;
  for (auto _ : state) {
    field.compute(costmap, world.people);
    benchmark::DoNotOptimize(field.at(100, 100));
  }
}

void BM_Select500Candidates(benchmark::State& state, bool tree) {
  const World world;
  planning::LocalCostmap costmap;
  costmap.update(world.robot, &world.known, world.points, world.people);
  planning::PotentialField field;
  field.compute(costmap, world.people);
  planning::AvoidancePointConfig config;
  config.rrt_tree = tree;
  const planning::AvoidancePointSelector selector(config);
  planning::AvoidanceRequest request;
  request.robot = world.robot;
  request.people = world.people;
  for (auto _ : state) {
    const planning::AvoidanceChoice choice = selector.select(costmap, field, request);
    benchmark::DoNotOptimize(choice.point.x());
  }
}
void BM_Select500CandidatesDirect(benchmark::State& state) { BM_Select500Candidates(state, false); }
void BM_Select500CandidatesRrtTree(benchmark::State& state) { BM_Select500Candidates(state, true); }

BENCHMARK(BM_AvoidanceStep10People500Candidates)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CostmapFusionAndDistanceTransform)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PotentialField)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Select500CandidatesDirect)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Select500CandidatesRrtTree)->Unit(benchmark::kMicrosecond);

}  // namespace
