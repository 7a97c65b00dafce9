#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "eval/retreat_eval.hpp"
#include "formats/yaml_config.hpp"

namespace stepaside::cli {
namespace {

struct EvalRetreatArgs {
  std::filesystem::path out = "out/retreat";
  std::optional<std::filesystem::path> config;
};

void print_model(const char* label, const nlohmann::json& m) {
  const auto number = [](const nlohmann::json& v) { return v.is_null() ? std::string("never") : fmt::format("{:.2f}", v.get<double>()); };
  fmt::print("  {:<8} ({}): time_to_clear {} s, min clearance {} m, max heading change {:.2f} rad, {} collisions\n",
             label, m["kinematics"].get<std::string>(), number(m["time_to_clear_s"]), number(m["min_clearance_m"]),
             m["max_heading_change_rad"].get<double>(), m["collisions"].get<std::size_t>());
}

void run_eval_retreat(const EvalRetreatArgs& args) {
  eval::RetreatEvalConfig config;
  if (args.config) formats::read_config(formats::YamlNode::load_file(*args.config), config);
  const eval::RetreatEvalResult r = eval::run_retreat_eval(config, args.out);
  fmt::print("retreat {:.1f} m in a {:.1f} m corridor, a person walking toward the robot:\n", config.retreat_distance,
             config.corridor_width);
  print_model("relaxed", r.summary["relaxed"]);
  print_model("standard", r.summary["standard"]);
  fmt::print("summary: {}\n", r.summary_path.string());
}

}  // namespace

void add_eval_retreat_command(CLI::App& app) {
  auto args = std::make_shared<EvalRetreatArgs>();
  CLI::App* cmd = eval_command(app).add_subcommand(
      "retreat",
      "Relaxed (omnidirectional) vs standard (differential) TEB retreating 2 m from a person in a corridor, in "
      "the simulator; writes retreat.json");
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--config", args->config, "YAML overriding the experiment's settings (teb: ... for the planner)")
      ->check(CLI::ExistingFile);
  cmd->callback([args] { run_eval_retreat(*args); });
}

}  // namespace stepaside::cli
