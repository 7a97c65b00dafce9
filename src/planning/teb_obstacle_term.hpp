#pragma once
// The static-obstacle term of the Timed Elastic Band (TEB EdgeInflatedObstacle) on the exact
// EDT of the map. The band needs the distance between cell centres and a gradient that agrees
// with it: the distance is interpolated bilinearly and the gradient is that of the same
// interpolant, so a Levenberg-Marquardt step predicts what the next evaluation sees (a finite
// difference across a cell edge does not, and stalls the band beside an obstacle).
//
// The robot is a row of equal circles on its body axis (teb_local_planner's "two_circles"
// footprint generalised to n): n circles, each covering a 1/n slice of the trunk's length and
// its whole width. For the Go1's 0.65 m x 0.30 m trunk, two circles have radius 0.22 m and stick
// out 0.07 m beyond its sides; four have 0.17 m and stick out 0.02 m. Every distance is from the
// circles' surface, as in TEB. A single circle round the whole trunk (radius 0.36 m) would keep
// the robot's centre 0.4 m from a wall, twice its half width, and in a 2.2 m corridor leave the
// person barely more room than a robot in the middle would.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "planning/teb_config.hpp"

namespace stepaside::planning::teb {

struct FieldSample {
  double distance = 0.0;                                ///< m; +inf when the map has no obstacle
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();   ///< d distance / d position
};

/// Bilinear distance between the four cell centres around p and its exact gradient. Outside the
/// span of centres: the nearest border value plus the distance to it (as DistanceField does),
/// whose gradient points outward. Agrees with DistanceField::distance().
FieldSample sample_field(const DistanceField& field, const Eigen::Vector2d& p);

/// The footprint's circles in the body frame: centres at `offsets` along the x axis, all of one
/// radius.
struct Footprint {
  std::vector<double> offsets;  ///< m, ahead of the robot's centre (negative: behind)
  double radius = 0.0;          ///< m

  /// n circles covering a length x width rectangle centred on the robot. Throws
  /// std::invalid_argument unless length, width > 0 and n >= 1.
  static Footprint covering(double length, double width, int n);
  /// The farthest circle centre from the robot's centre, m.
  double reach() const;
  /// The circle centres of a pose (x, y, theta) in the map frame.
  std::vector<Eigen::Vector2d> centres(const Eigen::Vector3d& pose) const;
};

/// The footprint TebConfig describes (footprint_length, footprint_width, footprint_circles).
Footprint footprint_of(const TebConfig& config);

/// The smallest distance from the footprint's circles (their surface) to the nearest obstacle at
/// a pose (+inf without one; negative when a circle overlaps an obstacle cell centre).
double footprint_distance(const DistanceField& field, const Eigen::Vector3d& pose, const Footprint& footprint);

/// Residuals (scale_min (min_dist - d_k)_+, scale_inflation (inflation_dist - d_k)_+) for each
/// circle k of one pose (x, y, theta), d_k the distance from its surface to the nearest obstacle:
/// TEB's two hinges per circle, 2 n residuals. The field and the footprint are held by
/// reference: both must outlive the term (the band's problem, built and solved in one call).
class ObstacleTerm final : public ceres::CostFunction {
 public:
  ObstacleTerm(const DistanceField& field, const Footprint& footprint, double min_dist, double inflation_dist,
               double scale_min, double scale_inflation);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const DistanceField& field_;
  const Footprint& footprint_;
  double min_dist_, inflation_dist_, scale_min_, scale_inflation_;
};

}  // namespace stepaside::planning::teb
