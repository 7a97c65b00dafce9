#include "lio/make_odometry.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "lio/frame_lio.hpp"
#include "lio/pointwise_lio.hpp"

namespace stepaside::lio {

std::vector<std::string> odometry_names() { return {"pointwise", "frame"}; }

std::unique_ptr<Odometry> make_odometry(const LioConfig& config) {
  if (config.odometry == "pointwise") return std::make_unique<PointwiseLio>(config);
  if (config.odometry == "frame") return std::make_unique<FrameLio>(config);
  throw std::invalid_argument(
      fmt::format("unknown odometry '{}' (available: {})", config.odometry, fmt::join(odometry_names(), ", ")));
}

}  // namespace stepaside::lio
