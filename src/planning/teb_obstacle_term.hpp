#pragma once
// The static-obstacle term of the Timed Elastic Band (TEB EdgeInflatedObstacle) on the exact
// EDT of the map. The band needs the distance between cell centres and a gradient that agrees
// with it: the distance is interpolated bilinearly and the gradient is that of the same
// interpolant, so a Levenberg-Marquardt step predicts what the next evaluation sees (a finite
// difference across a cell edge does not, and stalls the band beside an obstacle).
//
// The robot is two circles on its body axis (teb_local_planner's "two_circles" footprint), at
// +-offset from the pose: for the Go1's 0.65 m x 0.30 m trunk, offset 0.1625 m and radius 0.22 m
// cover the rectangle. A single circle round the whole trunk (radius 0.36 m) would keep the
// robot's centre 0.4 m from a wall, twice its half width, and in a 2.2 m corridor leave the
// person barely more room than a robot in the middle would.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>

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

/// The two circle centres of a pose (x, y, theta): p +- offset (cos theta, sin theta).
std::array<Eigen::Vector2d, 2> footprint_circles(const Eigen::Vector3d& pose, double offset);

/// The smaller of the two circle centres' distances to the nearest obstacle (+inf without one).
double footprint_distance(const DistanceField& field, const Eigen::Vector3d& pose, double offset);

/// Residuals (scale_min (min_dist - d_k)_+, scale_inflation (inflation_dist - d_k)_+) for each
/// circle k of one pose (x, y, theta), d_k its centre's distance to the nearest obstacle: TEB's
/// two hinges per circle.
class ObstacleTerm final : public ceres::SizedCostFunction<4, 3> {
 public:
  ObstacleTerm(const DistanceField& field, double offset, double min_dist, double inflation_dist, double scale_min,
               double scale_inflation);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const DistanceField& field_;
  double offset_, min_dist_, inflation_dist_, scale_min_, scale_inflation_;
};

}  // namespace stepaside::planning::teb
