#include "eval/pipeline_controller.hpp"

namespace stepaside::eval {

namespace {

const OccupancyGrid* known_map(const sim::Scenario& scenario) {
  return scenario.world.map_file.empty() ? nullptr : &scenario.world.map;
}

}  // namespace

PipelineController::PipelineController(std::string name, const pipeline::PipelineConfig& config,
                                       const sim::Scenario& scenario)
    : name_(std::move(name)), pipeline_(config, known_map(scenario)) {
  pipeline_.set_task(scenario.robot.task, 0.0);
  // A robot knows where it stands in its map when it starts (its localisation, or the operator
  // placing it): the scenario's start pose at the standing trunk height.
  pipeline_.set_initial_pose(Pose3::from_pose2(scenario.robot.start, scenario.robot.gait.body_height), 0.0);
}

Command PipelineController::step(const sim::SensorData& data) {
  for (const ImuSample& s : data.imu) pipeline_.push_imu(s);
  for (const PointFrame& f : data.lidar_frames) pipeline_.push_points(f);
  if (pipeline_.config().perception == "truth") {
    pipeline_.push_odometry({data.truth.t, data.truth.T_world_base, data.truth.velocity});
    std::vector<pipeline::ObservedPerson> people;
    for (const sim::PersonState& p : data.truth.people)
      if (p.present) people.push_back({p.id, p.position});
    pipeline_.push_people(data.truth.t, people);
  }
  const Command cmd = pipeline_.step(data.time);
  history_.push_back(pipeline_.diagnostics());
  return cmd;
}

}  // namespace stepaside::eval
