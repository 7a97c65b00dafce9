#include "pipeline/perception_front_end.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "pipeline/full_perception.hpp"
#include "pipeline/pipeline_config.hpp"
#include "pipeline/truth_perception.hpp"

namespace stepaside::pipeline {

std::vector<std::string> perception_names() { return {"truth", "full"}; }

std::unique_ptr<PerceptionFrontEnd> make_perception_front_end(const PipelineConfig& config) {
  // The local map's corners are the farthest a static point can matter.
  const double reach = 0.5 * config.costmap.size * std::sqrt(2.0);
  if (config.perception == "truth") return std::make_unique<TruthPerception>(config.lio.extrinsics, reach);
  if (config.perception == "full") return std::make_unique<FullPerception>(config, reach);
  throw std::invalid_argument(fmt::format("pipeline: perception must be truth or full (got '{}')", config.perception));
}

}  // namespace stepaside::pipeline
