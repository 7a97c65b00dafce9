#pragma once
// The scenario suite of `stepaside bench` (scenarios/suite.yaml, docs/benchmark.md): which
// scenarios, how each is randomised by seed, what each is for in the acceptance test, and the
// acceptance thresholds of issue 7.
//
// Seeds: bench seed N runs the scenario with `seed: N` (every random stream of the simulator
// derives from it). Seed 1 is the scenario file as written (its nominal start offsets, speeds and
// times, so that bench seed 1 is `stepaside sim FILE --seed 1`); every other seed draws them from
// the ranges below with core/random.hpp streams derived from the seed, one stream per person,
// one for the robot and one for the replayed people.

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace stepaside::eval {

/// How a scenario varies with the seed. Every range is uniform; zero ranges leave a value as written.
struct SuiteRandomisation {
  /// m, each walker's whole path (start and waypoints) is shifted by a draw in [-x, x] x [-y, y]:
  /// a head-on walker stays head-on but off-centre, a crossing one crosses elsewhere.
  Eigen::Vector2d person_offset = Eigen::Vector2d::Zero();
  /// m/s, [lo, hi] added to each walker's preferred speed.
  Eigen::Vector2d speed = Eigen::Vector2d::Zero();
  /// s, [lo, hi] added to each walker's start time (clamped at 0).
  Eigen::Vector2d start_time = Eigen::Vector2d::Zero();
  /// The robot's start pose is shifted by a draw in +-[x, y, yaw] (m, m, rad); a robot whose
  /// task is to stay holds its shifted start.
  Eigen::Vector3d robot_offset = Eigen::Vector3d::Zero();
  /// m, every replayed person is shifted by one common draw in [-x, x] x [-y, y] (a group stays
  /// a group).
  Eigen::Vector2d replay_offset = Eigen::Vector2d::Zero();
  /// s, [lo, hi], one common shift of the replayed people's clock.
  Eigen::Vector2d replay_time = Eigen::Vector2d::Zero();

  template <class V>
  void visit(V& v) {
    v("person_offset", person_offset, "each walker's path shifted by a draw in [-x, x] x [-y, y], m");
    v("speed", speed, "[lo, hi] added to each walker's preferred speed, m/s");
    v("start_time", start_time, "[lo, hi] added to each walker's start time (clamped at 0), s");
    v("robot_offset", robot_offset, "robot start shifted by a draw in +-[x, y, yaw], m, m, rad");
    v("replay_offset", replay_offset, "all replayed people shifted by one draw in [-x, x] x [-y, y], m");
    v("replay_time", replay_time, "[lo, hi], one shift of the replayed people's clock, s");
  }
};

/// A scenario of the suite and its part in the acceptance test.
struct SuiteScenario {
  std::string name;                 ///< the scenario file's stem (what results.csv calls it)
  std::filesystem::path file;       ///< absolute or relative to the working directory
  /// The most avoid-resume cycles a controller should need here: one per encounter.
  int encounters = 1;
  bool head_on = false;       ///< a person walks head-on at the robot: the reaction-margin criterion applies
  bool disturbance = false;   ///< one of the paper's experiments: counts in the disturbance comparison
  bool non_yielding = false;  ///< a person who does not yield: conventional should collide or block, proactive not
  SuiteRandomisation randomise;
  /// The scenario as its file says; empty when `skip_reason` is set.
  std::optional<sim::Scenario> nominal;
  /// Why the scenario cannot run here (a replayed recording that is absent), else empty.
  std::string skip_reason;

  /// The settings a suite entry has besides its `file`.
  template <class V>
  void visit(V& v) {
    v("encounters", encounters, "most avoid-resume cycles a controller should need (one per encounter)");
    v("head_on", head_on, "a person walks head-on at the robot: the reaction-margin criterion applies");
    v("disturbance", disturbance, "counts in the disturbance comparison (the paper's experiments)");
    v("non_yielding", non_yielding, "a person who does not yield: conventional should collide or block");
    v("randomise", randomise, "how the scenario varies with the seed");
  }
};

/// Issue 7's acceptance thresholds, as summary.md's "Acceptance" section checks them.
struct AcceptanceConfig {
  double min_clearance = 0.5;            ///< m
  double clearance_share = 0.95;         ///< of proactive runs at least this clear
  double min_reaction_margin = 1.5;      ///< s, on head-on scenarios
  double conventional_ratio = 0.5;       ///< proactive disturbance at most this times conventional's
  double conventional_failure_share = 0.5;  ///< non-yielding: share of conventional runs that collide or block
  double perception_tolerance = 0.1;     ///< full within this fraction of truth
  double tolerance_floor_s = 0.05;       ///< s, time differences below this always agree
  double tolerance_floor_m = 0.05;       ///< m, distance differences below this always agree
  double max_cycle_ms = 15.0;            ///< ms, median pipeline cycle
  double min_real_time_factor = 5.0;     ///< full perception runs at least this fast

  template <class V>
  void visit(V& v) {
    v("min_clearance", min_clearance, "clearance a proactive run should keep, m");
    v("clearance_share", clearance_share, "share of proactive runs that must keep min_clearance");
    v("min_reaction_margin", min_reaction_margin, "predicted time to conflict when avoidance starts, head-on scenarios, s");
    v("conventional_ratio", conventional_ratio,
      "proactive's mean extra travel time and path deviation at most this times conventional's");
    v("conventional_failure_share", conventional_failure_share,
      "non-yielding scenarios: share of conventional runs that collide or block, at least");
    v("perception_tolerance", perception_tolerance, "full perception's figures within this fraction of truth's");
    v("tolerance_floor_s", tolerance_floor_s, "time differences below this count as agreeing, s");
    v("tolerance_floor_m", tolerance_floor_m, "distance differences below this count as agreeing, m");
    v("max_cycle_ms", max_cycle_ms, "median wall-clock time of one pipeline cycle, ms");
    v("min_real_time_factor", min_real_time_factor, "full-perception runs: simulated seconds per wall second");
  }
};

struct Suite {
  std::filesystem::path file;
  std::vector<SuiteScenario> scenarios;
  AcceptanceConfig acceptance;
};

/// Loads and checks a suite file and every scenario it names (relative to the suite file).
/// Problems throw formats::FormatError naming the file, line and key; a scenario that replays a
/// recording which is absent is kept with its `skip_reason` instead (users may not have the
/// shared data folder).
Suite load_suite(const std::filesystem::path& path);
/// The same from text, as if it were the file `as_file`.
Suite parse_suite(const std::string& text, const std::filesystem::path& as_file);

/// The scenario for a bench seed (>= 1): seed 1 is the nominal scenario, other seeds draw its
/// randomisation. Deterministic; throws std::invalid_argument for a skipped scenario or seed 0.
sim::Scenario suite_scenario(const SuiteScenario& entry, std::uint64_t seed);

}  // namespace stepaside::eval
