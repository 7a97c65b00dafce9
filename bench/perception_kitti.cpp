// The whole perception step (ever-free detection, clustering, TSDF integration, ever-free
// update, tracking) on the six real KITTI scans of ../shared/data/lidar/kitti_patchworkpp (124k
// points each, scan-to-scan GICP poses; issue 4's KITTI speed target is 18 ms median per scan).
// BM_PerceptionKittiScan/k times scan k alone: each iteration starts a fresh PerceptionStep,
// feeds it scans 0..k-1 untimed, then times scan k. The per-scan figure of the issue is the
// median over k of these benchmarks' medians (scan 0 allocates the whole map, the others a
// strip of it: the car drives 0.7 m a scan). Skipped with a message without the data.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "perception/kitti_sequence.hpp"
#include "perception/perception_step.hpp"

namespace {

using namespace stepaside;

const std::filesystem::path kKitti = std::filesystem::path(STEPASIDE_SHARED_DIR) / "data/lidar/kitti_patchworkpp";
constexpr int kScans = 6;

// The scans placed in the world (as `stepaside eval perception --kitti` does), read once;
// empty when the data is absent.
const std::vector<perception::PosedCloud>& clouds() {
  static const std::vector<perception::PosedCloud> placed = [] {
    std::vector<perception::PosedCloud> out;
    if (!std::filesystem::exists(kKitti / "poses_gicp.txt")) return out;
    for (const perception::PosedScan& s : perception::read_kitti_sequence(kKitti, kKitti / "poses_gicp.txt")) {
      perception::PosedCloud cloud;
      const Eigen::Matrix3f R = s.T_world_sensor.rotation().cast<float>();
      const Eigen::Vector3f origin = s.T_world_sensor.t.cast<float>();
      cloud.points.reserve(s.points.size());
      for (const Eigen::Vector3f& p : s.points) cloud.points.push_back(R * p + origin);
      cloud.origins.assign(cloud.points.size(), origin);
      out.push_back(std::move(cloud));
    }
    return out;
  }();
  return placed;
}

void BM_PerceptionKittiScan(benchmark::State& state) {
  const auto scan = static_cast<std::size_t>(state.range(0));
  if (clouds().size() != kScans) {
    state.SkipWithError(("no six KITTI scans with poses_gicp.txt at " + kKitti.string() +
                         " (set STEPASIDE_SHARED_DIR)").c_str());
    return;
  }
  std::size_t rays = 0, blocks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto step = std::make_unique<perception::PerceptionStep>();
    for (std::size_t k = 0; k < scan; ++k) step->process(0.1 * static_cast<double>(k), clouds()[k]);
    state.ResumeTiming();
    const perception::PerceptionFrame f = step->process(0.1 * static_cast<double>(scan), clouds()[scan]);
    benchmark::DoNotOptimize(f.tracks.data());
    state.PauseTiming();
    rays += step->detector().map().rays_cast();
    blocks = step->detector().map().blocks().block_count();
    step.reset();  // freeing the map is not part of a scan's step
    state.ResumeTiming();
  }
  state.counters["points"] = static_cast<double>(clouds()[scan].size());
  state.counters["rays_cast"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kAvgIterations);
  state.counters["blocks"] = static_cast<double>(blocks);
}

BENCHMARK(BM_PerceptionKittiScan)->DenseRange(0, kScans - 1)->Unit(benchmark::kMillisecond)->Iterations(8);

}  // namespace
