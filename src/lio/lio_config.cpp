#include "lio/lio_config.hpp"

#include <cmath>
#include <fmt/format.h>

namespace stepaside::lio {

std::optional<std::string> health_problem(const HealthConfig& h, bool finite, const Eigen::Vector3d& velocity,
                                          const Eigen::Vector3d& rotation_var, const Eigen::Vector3d& position_var,
                                          int matched, double mean_residual) {
  if (!finite) return "non-finite state";
  if (velocity.norm() > h.max_speed) return fmt::format("speed {:.1f} m/s above {:.1f}", velocity.norm(), h.max_speed);
  const double pos_std = std::sqrt(position_var.maxCoeff());
  if (!(pos_std <= h.max_position_std))
    return fmt::format("position std {:.2f} m above {:.2f}", pos_std, h.max_position_std);
  const double rot_std = std::sqrt(rotation_var.maxCoeff());
  if (!(rot_std <= h.max_rotation_std))
    return fmt::format("rotation std {:.2f} rad above {:.2f}", rot_std, h.max_rotation_std);
  if (matched >= h.min_points_for_residual_check && mean_residual > h.max_mean_residual)
    return fmt::format("mean point-to-plane residual {:.3f} m above {:.3f}", mean_residual, h.max_mean_residual);
  return std::nullopt;
}

}  // namespace stepaside::lio
