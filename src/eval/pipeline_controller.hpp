#pragma once
// The Pipeline as the simulator's controller: each control period it pushes the period's LiDAR
// frames and IMU samples (and, with truth perception, the true base pose and people), steps the
// pipeline and returns its command. The pipeline starts from the scenario's start pose (what a
// robot's localisation or operator would give it): with full perception the odometry starts
// there, in the known map's frame. The same Pipeline runs on a robot behind the ROS 2 node.

#include <vector>

#include "pipeline/pipeline.hpp"
#include "sim/controller.hpp"
#include "sim/scenario.hpp"

namespace stepaside::eval {

class PipelineController final : public sim::Controller {
 public:
  /// `name` is what reports call it (proactive, conventional).
  PipelineController(std::string name, const pipeline::PipelineConfig& config, const sim::Scenario& scenario);

  std::string name() const override { return name_; }
  Command step(const sim::SensorData& data) override;

  const pipeline::Pipeline& pipeline() const { return pipeline_; }
  /// Every cycle's diagnostics, in order (what the report draws).
  const std::vector<pipeline::CycleDiagnostics>& history() const { return history_; }

 private:
  std::string name_;
  pipeline::Pipeline pipeline_;
  std::vector<pipeline::CycleDiagnostics> history_;
};

}  // namespace stepaside::eval
