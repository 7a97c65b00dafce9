#pragma once
// The static-obstacle term of the Timed Elastic Band (TEB EdgeInflatedObstacle) on the exact
// EDT of the map. The band needs the distance between cell centres and a gradient that agrees
// with it: the distance is interpolated bilinearly and the gradient is that of the same
// interpolant, so a Levenberg-Marquardt step predicts what the next evaluation sees (a finite
// difference across a cell edge does not, and stalls the band beside an obstacle).

#include <ceres/ceres.h>

#include <Eigen/Core>

#include "core/occupancy_grid.hpp"

namespace stepaside::planning::teb {

struct FieldSample {
  double distance = 0.0;                                ///< m; +inf when the map has no obstacle
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();   ///< d distance / d position
};

/// Bilinear distance between the four cell centres around p and its exact gradient. Outside the
/// span of centres: the nearest border value plus the distance to it (as DistanceField does),
/// whose gradient points outward. Agrees with DistanceField::distance().
FieldSample sample_field(const DistanceField& field, const Eigen::Vector2d& p);

/// Residuals (scale_min (min_dist - d)_+, scale_inflation (inflation_dist - d)_+) of one pose
/// (x, y, theta) at distance d from the nearest obstacle: TEB's two hinges.
class ObstacleTerm final : public ceres::SizedCostFunction<2, 3> {
 public:
  ObstacleTerm(const DistanceField& field, double min_dist, double inflation_dist, double scale_min,
               double scale_inflation);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const DistanceField& field_;
  double min_dist_, inflation_dist_, scale_min_, scale_inflation_;
};

}  // namespace stepaside::planning::teb
