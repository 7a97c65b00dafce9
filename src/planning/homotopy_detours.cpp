#include "planning/homotopy_detours.hpp"

#include <cmath>

namespace stepaside::planning {

double winding_angle(std::span<const Eigen::Vector2d> polyline, const Eigen::Vector2d& q) {
  double angle = 0.0;
  for (size_t k = 1; k < polyline.size(); ++k) {
    const Eigen::Vector2d a = polyline[k - 1] - q, b = polyline[k] - q;
    // Angle from a to b in (-pi, pi]: each segment sweeps less than half a turn around q.
    angle += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return angle;
}

bool distinct_class(double winding_a, double winding_b) {
  // Same side: equal; opposite sides: 2 pi apart.
  return std::abs(winding_a - winding_b) > 0.5 * M_PI;
}

std::optional<Eigen::Vector2d> detour_point(const std::function<double(const Eigen::Vector2d&)>& clearance,
                                            const Eigen::Vector2d& from, const Eigen::Vector2d& direction,
                                            double target, double max_offset, double step) {
  if (!(step > 0.0) || !(max_offset > 0.0) || !from.allFinite() || !direction.allFinite()) return std::nullopt;
  const int steps = static_cast<int>(std::ceil(max_offset / step));
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector2d p = from + (k * step) * direction;
    if (clearance(p) >= target) return p;
  }
  return std::nullopt;
}

}  // namespace stepaside::planning
