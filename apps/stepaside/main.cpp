// The stepaside command line: one binary, one subcommand per front end (see commands.hpp).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <exception>

#include "commands.hpp"
#include "formats/format_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "stepaside: a quadruped shares space with people. It sees them coming with a MID360 LiDAR,\n"
      "predicts where they go, steps out of their way, and resumes its task."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "stepaside 0.1.0");
  stepaside::cli::add_sim_command(app);
  stepaside::cli::add_defaults_command(app);
  stepaside::cli::add_node_command(app);
  stepaside::cli::add_replay_command(app);
  stepaside::cli::add_bench_command(app);
  stepaside::cli::add_eval_prediction_command(app);
  stepaside::cli::add_eval_perception_command(app);
  stepaside::cli::add_eval_retreat_command(app);
  stepaside::cli::add_eval_lio_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const stepaside::formats::FormatError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
