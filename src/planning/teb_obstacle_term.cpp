#include "planning/teb_obstacle_term.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::planning::teb {

FieldSample sample_field(const DistanceField& field, const Eigen::Vector2d& p) {
  const OccupancyGrid& grid = field.grid();
  FieldSample s;
  if (grid.empty() || !std::isfinite(field.at(0, 0)) || !p.allFinite()) {
    s.distance = std::numeric_limits<double>::infinity();
    return s;
  }
  // Continuous cell coordinates with the centres on integers.
  const Eigen::Vector2d c = (p - grid.origin) / grid.resolution - Eigen::Vector2d(0.5, 0.5);
  const Eigen::Vector2d clamped(std::clamp(c.x(), 0.0, double(grid.width - 1)),
                                std::clamp(c.y(), 0.0, double(grid.height - 1)));
  const int c0 = std::min(static_cast<int>(clamped.x()), std::max(grid.width - 2, 0));
  const int r0 = std::min(static_cast<int>(clamped.y()), std::max(grid.height - 2, 0));
  const int c1 = std::min(c0 + 1, grid.width - 1), r1 = std::min(r0 + 1, grid.height - 1);
  const double fx = clamped.x() - c0, fy = clamped.y() - r0;
  const double d00 = field.at(c0, r0), d10 = field.at(c1, r0), d01 = field.at(c0, r1), d11 = field.at(c1, r1);
  s.distance = (1 - fx) * (1 - fy) * d00 + fx * (1 - fy) * d10 + (1 - fx) * fy * d01 + fx * fy * d11;
  // Inside the span the interpolant's own slope; along a clamped axis it is flat.
  if (c.x() == clamped.x()) s.gradient.x() = ((1 - fy) * (d10 - d00) + fy * (d11 - d01)) / grid.resolution;
  if (c.y() == clamped.y()) s.gradient.y() = ((1 - fx) * (d01 - d00) + fx * (d11 - d10)) / grid.resolution;
  const Eigen::Vector2d out = (c - clamped) * grid.resolution;
  const double outside = out.norm();
  if (outside > 0.0) {
    s.distance += outside;
    s.gradient += out / outside;
  }
  return s;
}

Footprint Footprint::covering(double length, double width, int n) {
  if (!(length > 0.0) || !(width > 0.0) || !std::isfinite(length) || !std::isfinite(width) || n < 1)
    throw std::invalid_argument("footprint: length and width must be finite and > 0, and there must be a circle");
  Footprint f;
  const double slice = length / n;
  for (int k = 0; k < n; ++k) f.offsets.push_back(-0.5 * length + (k + 0.5) * slice);
  // Each circle reaches the corners of its slice.
  f.radius = std::hypot(0.5 * slice, 0.5 * width);
  return f;
}

Footprint footprint_of(const TebConfig& config) {
  return Footprint::covering(config.footprint_length, config.footprint_width, config.footprint_circles);
}

double Footprint::reach() const {
  double r = 0.0;
  for (double o : offsets) r = std::max(r, std::abs(o));
  return r;
}

std::vector<Eigen::Vector2d> Footprint::centres(const Eigen::Vector3d& pose) const {
  const Eigen::Vector2d axis(std::cos(pose.z()), std::sin(pose.z()));
  std::vector<Eigen::Vector2d> c;
  c.reserve(offsets.size());
  for (double o : offsets) c.emplace_back(pose.head<2>() + o * axis);
  return c;
}

double footprint_distance(const DistanceField& field, const Eigen::Vector3d& pose, const Footprint& footprint) {
  double d = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& c : footprint.centres(pose)) d = std::min(d, sample_field(field, c).distance);
  return d - footprint.radius;
}

ObstacleTerm::ObstacleTerm(const DistanceField& field, const Footprint& footprint, double min_dist,
                           double inflation_dist, double scale_min, double scale_inflation)
    : field_(field), footprint_(footprint), min_dist_(min_dist), inflation_dist_(inflation_dist),
      scale_min_(scale_min), scale_inflation_(scale_inflation) {
  set_num_residuals(2 * static_cast<int>(footprint.offsets.size()));
  mutable_parameter_block_sizes()->push_back(3);
}

bool ObstacleTerm::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Vector3d pose(parameters[0][0], parameters[0][1], parameters[0][2]);
  const Eigen::Vector2d axis(std::cos(pose.z()), std::sin(pose.z()));
  // d (centre_k) / d theta = offset_k (-sin theta, cos theta).
  const Eigen::Vector2d axis_rate(-axis.y(), axis.x());
  const int n = static_cast<int>(footprint_.offsets.size());
  if (jacobians && jacobians[0]) std::fill(jacobians[0], jacobians[0] + 6 * n, 0.0);  // row-major 2n x 3
  for (int k = 0; k < n; ++k) {
    const double offset = footprint_.offsets[static_cast<size_t>(k)];
    const FieldSample s = sample_field(field_, pose.head<2>() + offset * axis);
    const double d = s.distance - footprint_.radius;
    const bool near_min = d < min_dist_, near_inflation = d < inflation_dist_;  // false on +inf
    residuals[2 * k] = near_min ? scale_min_ * (min_dist_ - d) : 0.0;
    residuals[2 * k + 1] = near_inflation ? scale_inflation_ * (inflation_dist_ - d) : 0.0;
    if (!(jacobians && jacobians[0])) continue;
    const double d_theta = offset * s.gradient.dot(axis_rate);
    double* row = jacobians[0] + 6 * k;
    if (near_min) {
      row[0] = -scale_min_ * s.gradient.x();
      row[1] = -scale_min_ * s.gradient.y();
      row[2] = -scale_min_ * d_theta;
    }
    if (near_inflation) {
      row[3] = -scale_inflation_ * s.gradient.x();
      row[4] = -scale_inflation_ * s.gradient.y();
      row[5] = -scale_inflation_ * d_theta;
    }
  }
  return true;
}

}  // namespace stepaside::planning::teb
