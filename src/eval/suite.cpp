#include "eval/suite.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <stdexcept>

#include "core/random.hpp"
#include "formats/yaml_config.hpp"

namespace stepaside::eval {

using formats::YamlNode;

namespace {

void check_range(const YamlNode& entry, const char* key, const Eigen::Vector2d& range) {
  if (range.x() > range.y()) entry["randomise"][key].fail("expected [lo, hi] with lo <= hi");
}

void check_half_widths(const YamlNode& entry, const char* key, const Eigen::VectorXd& widths) {
  if (widths.minCoeff() < 0.0) entry["randomise"][key].fail("half-widths must be >= 0");
}

// The first replay entry whose recording is absent, as a reason to skip the scenario.
std::string missing_recording(const std::filesystem::path& scenario_file) {
  const YamlNode root = YamlNode::load_file(scenario_file);
  if (!root.is_map()) return {};
  const auto humans = root.find("humans");
  if (!humans) return {};
  for (const YamlNode& h : humans->elements()) {
    if (!h.is_map() || !h.has("replay")) continue;
    const std::filesystem::path recording = h["replay"].resolve_path();
    if (!std::filesystem::exists(recording))
      return fmt::format("the recording it replays, {}, is absent (it comes with the shared data folder next to the "
                         "checkout)",
                         recording.lexically_normal().string());
  }
  return {};
}

void check_randomisation(const YamlNode& entry, const SuiteScenario& s) {
  const SuiteRandomisation& r = s.randomise;
  check_half_widths(entry, "person_offset", r.person_offset);
  check_half_widths(entry, "robot_offset", r.robot_offset);
  check_half_widths(entry, "replay_offset", r.replay_offset);
  check_range(entry, "speed", r.speed);
  check_range(entry, "start_time", r.start_time);
  check_range(entry, "replay_time", r.replay_time);
  if (!s.nominal) return;
  for (const sim::HumanSpec& h : s.nominal->humans)
    if (h.model != sim::HumanSpec::Model::kReplay && h.speed + r.speed.x() <= 0.0)
      entry["randomise"]["speed"].fail(
          fmt::format("person {} walks at {} m/s: a lower bound of {} would stop them", h.id, h.speed, r.speed.x()));
}

SuiteScenario read_entry(const YamlNode& entry) {
  if (!entry.is_map()) entry.fail("expected a scenario: {file: NAME.yaml, ...}");
  SuiteScenario s;
  formats::read_config(entry, s, {"file"});
  const YamlNode file = entry["file"];
  s.file = file.resolve_path();
  if (!std::filesystem::exists(s.file)) file.fail(fmt::format("scenario file '{}' does not exist", s.file.string()));
  s.name = s.file.stem().string();
  if (s.encounters < 0) entry["encounters"].fail("must be >= 0");
  s.skip_reason = missing_recording(s.file);
  if (s.skip_reason.empty()) s.nominal = sim::load_scenario(s.file);
  check_randomisation(entry, s);
  return s;
}

Suite read_suite(const YamlNode& root, const std::filesystem::path& path) {
  if (!root.is_map()) root.fail("expected a suite: a map with 'scenarios'");
  root.expect_only({"scenarios", "acceptance"});
  Suite suite;
  suite.file = path;
  std::set<std::string> names;
  const YamlNode list = root["scenarios"];
  for (const YamlNode& entry : list.elements()) {
    SuiteScenario s = read_entry(entry);
    if (!names.insert(s.name).second) entry["file"].fail(fmt::format("scenario '{}' is already in the suite", s.name));
    suite.scenarios.push_back(std::move(s));
  }
  if (suite.scenarios.empty()) list.fail("the suite has no scenarios");
  if (auto acceptance = root.find("acceptance")) formats::read_config(*acceptance, suite.acceptance);
  return suite;
}

// The two coordinates of a uniform draw in [-w, w] x [-h, h].
Eigen::Vector2d draw_offset(Rng& rng, const Eigen::Vector2d& half_widths) {
  const double x = rng.uniform(-half_widths.x(), half_widths.x());
  const double y = rng.uniform(-half_widths.y(), half_widths.y());
  return {x, y};
}

}  // namespace

Suite load_suite(const std::filesystem::path& path) { return read_suite(YamlNode::load_file(path), path); }

Suite parse_suite(const std::string& text, const std::filesystem::path& as_file) {
  return read_suite(YamlNode::load_string(text, as_file.string(), as_file.parent_path()), as_file);
}

sim::Scenario suite_scenario(const SuiteScenario& entry, std::uint64_t seed) {
  if (!entry.nominal) throw std::invalid_argument(fmt::format("scenario {} is skipped: {}", entry.name, entry.skip_reason));
  if (seed == 0) throw std::invalid_argument("bench seeds start at 1");
  sim::Scenario sc = *entry.nominal;
  sc.seed = seed;
  if (seed == 1) return sc;
  const SuiteRandomisation& r = entry.randomise;

  // Each draw comes from a stream of its own, so widening one range does not move the others.
  Rng robot_rng(derive_seed(seed, "suite/robot"));
  const double dx = robot_rng.uniform(-r.robot_offset.x(), r.robot_offset.x());
  const double dy = robot_rng.uniform(-r.robot_offset.y(), r.robot_offset.y());
  const double dyaw = robot_rng.uniform(-r.robot_offset.z(), r.robot_offset.z());
  sc.robot.start = Pose2(sc.robot.start.t.x() + dx, sc.robot.start.t.y() + dy, wrap_angle(sc.robot.start.yaw + dyaw));
  if (sc.robot.task.kind == Task::Kind::kStay) sc.robot.task = Task::stay(sc.robot.start);

  Rng replay_rng(derive_seed(seed, "suite/replay"));
  const Eigen::Vector2d replay_shift = draw_offset(replay_rng, r.replay_offset);
  const double replay_dt = replay_rng.uniform(r.replay_time.x(), r.replay_time.y());

  for (sim::HumanSpec& h : sc.humans) {
    if (h.model == sim::HumanSpec::Model::kReplay) {
      for (auto& [t, p] : h.samples) {
        t += replay_dt;
        p += replay_shift;
      }
      h.start = h.samples.front().second;
      continue;
    }
    Rng rng(derive_seed(seed, "suite/person", static_cast<std::uint64_t>(h.id)));
    const Eigen::Vector2d shift = draw_offset(rng, r.person_offset);
    h.start += shift;
    for (Eigen::Vector2d& w : h.waypoints) w += shift;
    h.speed += rng.uniform(r.speed.x(), r.speed.y());
    h.start_time = std::max(0.0, h.start_time + rng.uniform(r.start_time.x(), r.start_time.y()));
  }
  return sc;
}

}  // namespace stepaside::eval
