// One control cycle of the predictor with 20 tracked people: each gets a position update (one
// LiDAR frame, 0.1 s after the last) and a 3 s prediction, either the whole horizon at 0.1 s
// (30 samples, what the costmap sweeps) or the single point 3 s ahead. Target: <= 0.1 ms.
#include <benchmark/benchmark.h>

#include <cmath>

#include "prediction/predictor.hpp"

namespace {

using namespace stepaside;

constexpr int kTracks = 20;

// People walking in different directions at 1.0 .. 1.6 m/s, tracked for 2 s.
prediction::Predictor twenty_walkers(double& t) {
  prediction::Predictor predictor;
  for (t = 0.0; t < 2.0; t += 0.1)
    for (int i = 0; i < kTracks; ++i) {
      const double heading = 0.3 * i, speed = 1.0 + 0.03 * i;
      predictor.update(i, t, Eigen::Vector2d(i + speed * t * std::cos(heading), speed * t * std::sin(heading)));
    }
  return predictor;
}

void cycle(benchmark::State& state, bool whole_horizon) {
  double t = 0.0;
  prediction::Predictor predictor = twenty_walkers(t);
  for (auto _ : state) {
    for (int i = 0; i < kTracks; ++i) {
      const double heading = 0.3 * i, speed = 1.0 + 0.03 * i;
      predictor.update(i, t, Eigen::Vector2d(i + speed * t * std::cos(heading), speed * t * std::sin(heading)));
      if (whole_horizon) {
        const auto samples = predictor.predict_horizon(i, t);
        benchmark::DoNotOptimize(samples.back().covariance(0, 0));
      } else {
        const auto p = predictor.predict(i, t + 3.0);
        benchmark::DoNotOptimize(p->covariance(0, 0));
      }
    }
    t += 0.1;
  }
  state.counters["tracks"] = kTracks;
}

void BM_UpdateAndPredictHorizon20Tracks(benchmark::State& state) { cycle(state, true); }
void BM_UpdateAndPredict3s20Tracks(benchmark::State& state) { cycle(state, false); }

BENCHMARK(BM_UpdateAndPredictHorizon20Tracks)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_UpdateAndPredict3s20Tracks)->Unit(benchmark::kMicrosecond);

}  // namespace
