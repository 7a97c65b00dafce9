#pragma once
// Each subcommand of the CLI lives in its own file and registers itself on the app here. A
// command's callback throws CLI::RuntimeError(code) to exit with a status; file problems are
// formats::FormatError, which main() reports.

#include <CLI/CLI.hpp>

namespace stepaside::cli {

void add_sim_command(CLI::App& app);       // stepaside sim
void add_defaults_command(CLI::App& app);  // stepaside defaults
void add_node_command(CLI::App& app);      // stepaside node
void add_replay_command(CLI::App& app);    // stepaside replay
void add_bench_command(CLI::App& app);     // stepaside bench

/// The `eval` parent command, created on first use: each `eval X` adds itself under it.
CLI::App& eval_command(CLI::App& app);
void add_eval_prediction_command(CLI::App& app);  // stepaside eval prediction
void add_eval_perception_command(CLI::App& app);  // stepaside eval perception
void add_eval_retreat_command(CLI::App& app);     // stepaside eval retreat
void add_eval_lio_command(CLI::App& app);         // stepaside eval lio

}  // namespace stepaside::cli
