// Global planning across a 50 m x 50 m office at 0.05 m (1000 x 1000 cells): five rows of
// 5 m x 7.5 m rooms, each row above a 2.3 m corridor; every room opens onto the corridor above
// it, a few onto the corridor below and some onto their neighbours, so the way from the
// south-west room to the north-east corner winds through the building. Target: <= 20 ms.

#include <benchmark/benchmark.h>

#include <cmath>

#include "core/random.hpp"
#include "planning/global_planner.hpp"

namespace stepaside::planning {
namespace {

constexpr double kResolution = 0.05;
constexpr double kSize = 50.0;
constexpr double kWall = 0.2;

class Office {
 public:
  Office() : map_(1000, 1000, kResolution, {0.0, 0.0}) {
    Rng rng(42);
    box(0, 0, kSize, kWall);
    box(0, kSize - kWall, kSize, kSize);
    box(0, 0, kWall, kSize);
    box(kSize - kWall, 0, kSize, kSize);
    for (int row = 0; row < 5; ++row) {
      const double y0 = 10.0 * row, top = y0 + 7.5;
      if (row > 0) box(0, y0, kSize, y0 + kWall);  // the corridor below
      box(0, top, kSize, top + kWall);             // the corridor above
      const int way_down = static_cast<int>(rng.uniform(0, 10));
      for (int room = 0; room < 10; ++room) {
        const double x0 = 5.0 * room;
        if (room > 0) {
          box(x0, y0, x0 + kWall, top);
          if (rng.uniform() < 0.3) door_y(x0, y0 + rng.uniform(1.0, 5.5));
        }
        door_x(x0 + rng.uniform(1.0, 3.5), top);
        if (row > 0 && (room == way_down || rng.uniform() < 0.15)) door_x(x0 + rng.uniform(1.0, 3.5), y0);
      }
    }
  }
  const OccupancyGrid& map() const { return map_; }

 private:
  void set(double x0, double y0, double x1, double y1, std::int8_t value) {
    const auto cell = [](double v) { return static_cast<int>(std::lround(v / kResolution)); };
    for (int r = std::max(0, cell(y0)); r < std::min(map_.height, cell(y1)); ++r)
      for (int c = std::max(0, cell(x0)); c < std::min(map_.width, cell(x1)); ++c) map_.at(c, r) = value;
  }
  void box(double x0, double y0, double x1, double y1) { set(x0, y0, x1, y1, OccupancyGrid::kOccupied); }
  void door_x(double x, double wall_y) { set(x, wall_y, x + 1.0, wall_y + kWall, OccupancyGrid::kFree); }
  void door_y(double wall_x, double y) { set(wall_x, y, wall_x + kWall, y + 1.0, OccupancyGrid::kFree); }

  OccupancyGrid map_;
};

const Eigen::Vector2d kStart(2.5, 3.0), kGoal(48.5, 48.8);

void BM_GlobalPlanOffice(benchmark::State& state) {
  const Office office;
  GlobalPlannerConfig config;
  config.coarse_factor = static_cast<int>(state.range(0));
  config.shortcut = state.range(1) != 0;
  GlobalPlanner planner(office.map(), config);
  GlobalPlan plan;
  for (auto _ : state) {
    plan = planner.plan(kStart, kGoal);
    benchmark::DoNotOptimize(plan.path.data());
  }
  if (!plan.ok()) state.SkipWithError("no path through the office");
  state.counters["expanded"] = plan.expanded;
  state.counters["length_m"] = plan.length;
  state.counters["vertices"] = static_cast<double>(plan.path.size());
  state.counters["coarse"] = plan.coarse;
}
BENCHMARK(BM_GlobalPlanOffice)
    ->ArgNames({"coarse_factor", "shortcut"})
    ->Args({2, 1})  // the defaults
    ->Args({2, 0})
    ->Args({1, 1})  // full resolution only
    ->Unit(benchmark::kMillisecond);

// What set_map costs when new obstacles arrive: distance field, multipliers and search grids
// of 10^6 cells.
void BM_SetMapOffice(benchmark::State& state) {
  const Office office;
  GlobalPlanner planner(office.map());
  for (auto _ : state) {
    planner.set_map(office.map());
    benchmark::DoNotOptimize(&planner);
  }
}
BENCHMARK(BM_SetMapOffice)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stepaside::planning
