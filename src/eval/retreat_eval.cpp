#include "eval/retreat_eval.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/json_number.hpp"
#include "planning/timed_elastic_band.hpp"
#include "sim/simulator.hpp"

namespace stepaside::eval {
namespace {

// The corridor along x, its walls 0.2 m thick, the robot at the origin facing +x.
OccupancyGrid corridor_map(const RetreatEvalConfig& c) {
  constexpr double kResolution = 0.05, kWall = 0.2, kBehind = 4.0;
  const double height = c.corridor_width + 2 * kWall;
  OccupancyGrid map(static_cast<int>(std::lround(c.corridor_length / kResolution)),
                    static_cast<int>(std::lround(height / kResolution)), kResolution,
                    {-kBehind, -0.5 * height});
  for (int r = 0; r < map.height; ++r) {
    for (int col = 0; col < map.width; ++col) {
      const Eigen::Vector2d p = map.center_of(col, r);
      if (std::abs(p.y()) > 0.5 * c.corridor_width || p.x() < -kBehind + kWall) map.at(col, r) = OccupancyGrid::kOccupied;
    }
  }
  return map;
}

sim::Scenario retreat_scenario(const RetreatEvalConfig& c) {
  sim::Scenario s;
  s.name = "retreat";
  s.description = "Robot in a corridor retreats straight back from a person walking toward it";
  s.duration = c.duration;
  s.world.map = corridor_map(c);
  s.world.wall_height = 2.5;
  s.robot.start = Pose2(0.0, 0.0, 0.0);
  s.robot.task = Task::stay(s.robot.start);
  sim::HumanSpec person;
  person.model = sim::HumanSpec::Model::kScripted;
  person.start = {c.person_start, 0.0};
  person.waypoints = {{c.person_stop, 0.0}};
  person.speed = c.person_speed;
  person.remain_at_goal = true;
  s.humans = {person};
  return s;
}

// Constant-velocity predictions of the people the simulator knows, with a spread that grows
// linearly in time.
std::vector<planning::PredictedPerson> predict(const sim::GroundTruth& truth, const RetreatEvalConfig& c,
                                               double step) {
  std::vector<planning::PredictedPerson> people;
  for (const sim::PersonState& p : truth.people) {
    if (!p.present) continue;
    planning::PredictedPerson person;
    for (double dt = 0.0; dt <= c.prediction_horizon + 1e-9; dt += step) {
      const double sigma = 0.05 + c.prediction_sigma_per_s * dt;
      person.samples.push_back({truth.t + dt, p.position + p.velocity * dt, sigma * sigma * Eigen::Matrix2d::Identity()});
    }
    people.push_back(std::move(person));
  }
  return people;
}

nlohmann::json run_model(const RetreatEvalConfig& c, const std::string& kinematics) {
  const sim::Scenario scenario = retreat_scenario(c);
  sim::SimOptions options;
  options.sensors = false;  // the planner reads the true state
  sim::Simulator sim(scenario, options);
  const DistanceField field(scenario.world.map);
  planning::TebConfig teb_config = c.teb;
  teb_config.kinematics = kinematics;
  planning::TimedElasticBand teb(teb_config);
  const Pose2 start = scenario.robot.start;
  const Pose2 retreat(start.t + start.rotation() * Eigen::Vector2d(-c.retreat_distance, 0.0), start.yaw);

  double time_to_clear = std::numeric_limits<double>::quiet_NaN(), max_heading_change = 0.0;
  int failures = 0;
  Command cmd;
  sim::GroundTruth truth = sim.truth();
  while (!sim.done()) {
    const std::vector<planning::PredictedPerson> people = predict(truth, c, teb_config.control_period);
    planning::TebRequest request;
    request.now = truth.t;
    request.start = truth.base;
    request.velocity = truth.velocity;
    request.goal = retreat;
    request.field = &field;
    request.people = people;
    const planning::TebResult result = teb.plan(request);
    if (!result.ok() && result.status != planning::TebResult::Status::kGoalReached) ++failures;
    cmd = result.command;
    truth = sim.advance(cmd).truth;
    max_heading_change = std::max(max_heading_change, std::abs(wrap_angle(truth.base.yaw - start.yaw)));
    if (std::isnan(time_to_clear) && (truth.base.t - retreat.t).norm() < c.clear_tolerance) time_to_clear = truth.t;
  }
  return {{"kinematics", kinematics},
          {"time_to_clear_s", number_or_null(time_to_clear)},
          {"cleared", std::isfinite(time_to_clear)},
          {"min_clearance_m", number_or_null(sim.min_person_clearance())},
          {"max_heading_change_rad", max_heading_change},
          {"collisions", sim.collisions().size()},
          {"planner_failures", failures},
          {"final_pose", {truth.base.x(), truth.base.y(), truth.base.yaw}}};
}

}  // namespace

RetreatEvalResult run_retreat_eval(const RetreatEvalConfig& config, const std::filesystem::path& out_dir) {
  RetreatEvalResult result;
  nlohmann::json& j = result.summary;
  j["scenario"] = {{"corridor_width_m", config.corridor_width},
                   {"retreat_distance_m", config.retreat_distance},
                   {"person_start_m", config.person_start},
                   {"person_stop_m", config.person_stop},
                   {"person_speed_mps", config.person_speed},
                   {"clear_tolerance_m", config.clear_tolerance},
                   {"duration_s", config.duration}};
  j["relaxed"] = run_model(config, "omnidirectional");
  j["standard"] = run_model(config, "differential");
  std::filesystem::create_directories(out_dir);
  result.summary_path = out_dir / "retreat.json";
  std::ofstream out(result.summary_path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + result.summary_path.string());
  return result;
}

}  // namespace stepaside::eval
