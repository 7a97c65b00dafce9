#pragma once
// The odometry the config names (LioConfig::odometry): "pointwise" or "frame".

#include <memory>
#include <string>
#include <vector>

#include "lio/lio_config.hpp"
#include "lio/odometry.hpp"

namespace stepaside::lio {

/// Names `make_odometry` accepts.
std::vector<std::string> odometry_names();
/// Throws std::invalid_argument for an unknown name or an unusable config.
std::unique_ptr<Odometry> make_odometry(const LioConfig& config);

}  // namespace stepaside::lio
