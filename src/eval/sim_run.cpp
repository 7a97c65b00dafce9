#include "eval/sim_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "core/statistics.hpp"
#include "eval/json_number.hpp"
#include "eval/pipeline_controller.hpp"
#include "eval/progress.hpp"
#include "eval/run_metrics.hpp"
#include "eval/run_report.hpp"
#include "formats/sensor_log.hpp"
#include "sim/simulator.hpp"

namespace stepaside::eval {

std::vector<std::string> controller_names() { return {"passive", "waypoints", "proactive", "conventional", "orca"}; }

std::unique_ptr<sim::Controller> make_controller(const std::string& name, const sim::Scenario& scenario,
                                                 const pipeline::PipelineConfig& pipeline) {
  if (name == "passive") return std::make_unique<sim::PassiveController>();
  if (name == "waypoints") {
    std::vector<Eigen::Vector2d> path = scenario.robot.path;
    if (scenario.robot.task.kind == Task::Kind::kGoTo) path.push_back(scenario.robot.task.goal.t);
    if (path.empty())
      throw std::invalid_argument(fmt::format("{}: the waypoints controller needs robot.path or a goal task",
                                              scenario.file.string()));
    return std::make_unique<sim::WaypointsController>(path, scenario.robot.loop_path, scenario.waypoints);
  }
  if (name == "proactive" || name == "conventional" || name == "orca") {
    pipeline::PipelineConfig config = pipeline;
    config.strategy = name;
    return std::make_unique<PipelineController>(name, config, scenario);
  }
  throw std::invalid_argument(fmt::format("unknown controller '{}' (available: {})", name,
                                          fmt::join(controller_names(), ", ")));
}

namespace {

nlohmann::json recording_meta(const sim::Scenario& sc, const sim::Simulator& sim, const std::string& controller) {
  auto pose_json = [](const Pose3& p) {
    return nlohmann::json{{"t", {p.t.x(), p.t.y(), p.t.z()}}, {"q_wxyz", {p.q.w(), p.q.x(), p.q.y(), p.q.z()}}};
  };
  return {{"format", "stepaside-sensor-log"},
          {"version", 1},
          {"scenario", sc.name},
          {"scenario_file", sc.file.string()},
          {"seed", sc.seed},
          {"controller", controller},
          {"T_base_lidar", pose_json(sim.T_base_lidar())},
          {"T_base_imu", pose_json(sim.T_base_imu())},
          {"lidar", {{"rate", sc.lidar.frame_rate}, {"points_per_second", sc.lidar.points_per_second}}},
          {"imu", {{"rate", sc.imu.rate},
                   {"accel_unit", sc.imu.accel_in_g ? "g" : "m/s^2"},
                   {"gyro_range", sc.imu.gyro_range},
                   {"accel_range", sc.imu.accel_range}}}};
}

TraceSample trace_sample(const sim::GroundTruth& truth, const std::vector<double>& clearances,
                         double static_clearance) {
  TraceSample s{truth.t, truth.base, {}, static_clearance};
  s.people.reserve(truth.people.size());
  for (std::size_t i = 0; i < truth.people.size(); ++i) {
    const sim::PersonState& p = truth.people[i];
    s.people.push_back({p.id, p.position, p.velocity.norm(), p.present,
                        p.present && !p.arrived && p.path_length > 0.0,
                        i < clearances.size() ? clearances[i] : std::numeric_limits<double>::infinity()});
  }
  return s;
}

std::vector<PersonOutcome> outcomes(const std::vector<sim::PersonState>& people) {
  std::vector<PersonOutcome> out;
  for (const sim::PersonState& p : people)
    out.push_back({p.id, p.arrived ? std::optional<Time>(p.arrival_time) : std::nullopt});
  return out;
}

// Each stage's percentile over the cycles.
pipeline::StageTimings stage_percentile(const std::vector<pipeline::CycleDiagnostics>& cycles, double q) {
  const auto pick = [&](double pipeline::StageTimings::*field) {
    std::vector<double> v;
    v.reserve(cycles.size());
    for (const auto& c : cycles) v.push_back(c.timings.*field);
    return percentile(std::move(v), q);
  };
  using T = pipeline::StageTimings;
  return {pick(&T::odometry), pick(&T::perception), pick(&T::prediction),
          pick(&T::avoidance), pick(&T::planning),  pick(&T::total)};
}

}  // namespace

// The same scenario and seed with the robot removed; people RNG streams do not depend on it.
Counterfactual run_counterfactual(const sim::Scenario& sc) {
  sim::Simulator sim(sc, {.robot_present = false, .sensors = false});
  Counterfactual cf;
  cf.trace.push_back(trace_sample(sim.truth(), {}, sim.static_clearance()));
  while (!sim.done()) {
    sim.advance({});
    cf.trace.push_back(trace_sample(sim.truth(), {}, sim.static_clearance()));
  }
  cf.final_states = sim.truth().people;
  return cf;
}

RunResult run_scenario(const sim::Scenario& sc, const RunOptions& options) {
  auto controller = make_controller(options.controller, sc, options.pipeline);
  sim::Simulator sim(sc);
  std::optional<formats::SensorLogWriter> recorder;
  if (options.record_dir) recorder.emplace(*options.record_dir, recording_meta(sc, sim, controller->name()));

  RunReportBuilder report(sc, sim.world(), controller->name(), sim.T_base_lidar());
  double result_real_time_factor = 0.0;
  ProgressBar bar(fmt::format("sim {}", sc.name), options.progress);
  const auto wall_start = std::chrono::steady_clock::now();
  sim::SensorData start;  // the scene before the first period: no sensor data yet
  start.truth = sim.truth();
  start.time = sim.time();
  if (options.report) report.add(start, sim.person_clearances());
  RunTraces traces;
  traces.task = sc.robot.task;
  traces.run.push_back(trace_sample(start.truth, sim.person_clearances(), sim.static_clearance()));
  Command cmd;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance(cmd);
    cmd = controller->step(data);
    const auto* pipeline_controller = dynamic_cast<const PipelineController*>(controller.get());
    const pipeline::Pipeline* pipe = pipeline_controller ? &pipeline_controller->pipeline() : nullptr;
    if (options.report) report.add(data, sim.person_clearances(), pipe);
    traces.run.push_back(trace_sample(data.truth, sim.person_clearances(), sim.static_clearance()));
    if (options.on_period) options.on_period(sim, data, pipe);
    if (recorder) {
      for (const auto& f : data.lidar_frames) recorder->write(f);
      for (const auto& s : data.imu) recorder->write(s);
      for (const auto& p : data.truth_poses) recorder->write(p);
      for (const auto& p : data.truth.people)
        if (p.present) recorder->write(formats::PersonSample{data.time, p.id, p.position, p.velocity});
    }
    bar.update(sim.time() / sc.duration, fmt::format("t={:.1f} s", sim.time()));
  }
  // Timing goes to the terminal, not to summary.json, which stays identical for a seed.
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  bar.finish(fmt::format("({:.1f}x real time)", sc.duration / std::max(wall, 1e-9)));
  result_real_time_factor = sc.duration / std::max(wall, 1e-9);

  std::shared_ptr<const Counterfactual> cf_run = options.precomputed_counterfactual;
  if (options.counterfactual && !cf_run) cf_run = std::make_shared<const Counterfactual>(run_counterfactual(sc));
  if (!options.counterfactual) cf_run = std::make_shared<const Counterfactual>();
  const Counterfactual& cf = *cf_run;
  nlohmann::json people = nlohmann::json::array();
  const auto final_people = sim.truth().people;
  for (std::size_t i = 0; i < final_people.size(); ++i) {
    const auto& p = final_people[i];
    nlohmann::json j{{"id", p.id},
                     {"arrived", p.arrived},
                     {"arrival_time_s", number_or_null(p.arrival_time)},
                     {"path_length_m", p.path_length},
                     {"entry_delay_s", p.entry_delay}};
    if (i < cf.final_states.size()) {
      const auto& c = cf.final_states[i];
      j["counterfactual_arrival_time_s"] = number_or_null(c.arrival_time);
      j["counterfactual_path_length_m"] = c.path_length;
      j["extra_travel_time_s"] = number_or_null(p.arrival_time - c.arrival_time);
    }
    people.push_back(j);
  }
  nlohmann::json collisions = nlohmann::json::array();
  for (const auto& c : sim.collisions())
    collisions.push_back({{"t", c.t},
                          {"with", c.kind == sim::CollisionEvent::Kind::kPerson ? "person" : "static"},
                          {"person_id", c.person_id},
                          {"where", {c.where.x(), c.where.y()}}});

  traces.collisions = sim.collisions().size();
  nlohmann::json transitions = nlohmann::json::array();
  RunResult result;
  if (const auto* pc = dynamic_cast<const PipelineController*>(controller.get())) {
    if (!pc->history().empty()) {
      result.stage_median_ms = stage_percentile(pc->history(), 0.5);
      result.stage_p99_ms = stage_percentile(pc->history(), 0.99);
    }
    traces.transitions = pc->pipeline().behavior().transitions();
    for (const behavior::Transition& tr : traces.transitions)
      transitions.push_back({{"t", tr.t},
                             {"from", behavior::to_string(tr.from)},
                             {"to", behavior::to_string(tr.to)},
                             {"reason", tr.reason},
                             {"time_to_conflict_s", tr.time_to_conflict ? nlohmann::json(*tr.time_to_conflict) : nlohmann::json()}});
  }
  traces.run_outcomes = outcomes(final_people);
  traces.counterfactual = cf.trace;
  traces.counterfactual_outcomes = outcomes(cf.final_states);

  result.real_time_factor = result_real_time_factor;
  result.summary = {{"scenario", sc.name},
                    {"scenario_file", sc.file.string()},
                    {"seed", sc.seed},
                    {"controller", controller->name()},
                    {"duration_s", sc.duration},
                    {"collisions", collisions.size()},
                    {"collision_events", collisions},
                    {"min_person_clearance_m", number_or_null(sim.min_person_clearance())},
                    {"people", people},
                    {"metrics", compute_metrics(traces)},
                    {"behaviour_transitions", transitions}};
  if (const auto* pc = dynamic_cast<const PipelineController*>(controller.get())) {
    nlohmann::json counts = nlohmann::json::object();
    for (const auto& [reason, count] : pc->pipeline().perception().input_counts()) counts[reason] = count;
    result.summary["perception_input"] = counts;
  }
  std::filesystem::create_directories(options.out_dir);
  result.summary_path = options.out_dir / "summary.json";
  std::ofstream(result.summary_path) << result.summary.dump(2) << "\n";
  if (options.report) {
    result.report_path = options.out_dir / "report.html";
    report.write(result.report_path, result.summary);
  }
  return result;
}

}  // namespace stepaside::eval
