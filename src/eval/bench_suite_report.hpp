#pragma once
// The files of `stepaside bench` (docs/benchmark.md): results.csv (one row per run),
// summary.md (the acceptance section, then per scenario each controller's mean and worst value
// of the key metrics) and index.html (the same tables with SVG bar charts, mean bars with
// whiskers to the worst run, and links to every run's report). Self-contained: no network.

#include <filesystem>
#include <string>
#include <vector>

#include "eval/bench_suite.hpp"
#include "eval/suite.hpp"

namespace stepaside::eval {

/// results.csv's columns: scenario, controller, perception, seed, status, error, every figure of
/// summary.json's "metrics" (the known ones first, then any other scalar a run reported),
/// people_blocked, the per-stage timing medians (and the total's 99th percentile), ms,
/// real_time_factor, wall_s, run_dir.
std::vector<std::string> results_columns(const BenchResult& result);

void write_results_csv(const BenchResult& result, const std::filesystem::path& path);
void write_summary_md(const Suite& suite, const BenchOptions& options, const BenchResult& result,
                      const std::filesystem::path& path);
void write_index_html(const Suite& suite, const BenchOptions& options, const BenchResult& result,
                      const std::filesystem::path& path);

}  // namespace stepaside::eval
