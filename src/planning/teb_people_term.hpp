#pragma once
// The people term of one band pose (TEB EdgeDynamicObstacle, with the prediction's own mean and
// covariance instead of a constant-velocity centroid): every predicted person near the pose at
// the pose's time stamp, in one Ceres residual block with analytic Jacobians. TEB adds one edge
// per person and pose; as separate blocks 10 people made ten times the blocks of every other
// term together, and Ceres' per-block work (evaluation bookkeeping, the J^T J structure rebuilt
// each outer iteration) was most of a cycle.

#include <ceres/ceres.h>

#include <vector>

namespace stepaside::planning::teb {

/// One person as the term sees it, at the pose's time stamp.
struct PersonAtPose {
  double mean[2] = {0, 0};
  double cov[3] = {0, 0, 0};  ///< xx, xy, yy
};

/// Hinges shared by every person of the band.
struct PersonHinges {
  double sigmas = 1.0;          ///< the spread widens a person by this many standard deviations
  double min_dist = 0.0;        ///< hinge with scale_min below this distance, m
  double inflation_dist = 0.0;  ///< hinge with scale_inflation below this distance, m
  double scale_min = 0.0, scale_inflation = 0.0;
};

/// Residuals 2k and 2k+1 for person k: scale_min (min_dist - d_k)_+ and
/// scale_inflation (inflation_dist - d_k)_+, with d_k = |p - mean| - sigmas sqrt(u^T C u) the
/// centre distance less the prediction's spread along the unit direction u from the person to
/// the pose p = (x, y) of the block (x, y, theta).
class PeopleTerm final : public ceres::CostFunction {
 public:
  /// `people` must not be empty.
  PeopleTerm(std::vector<PersonAtPose> people, const PersonHinges& hinges);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  /// d_k and its gradient with respect to (x, y) at the pose (x, y).
  static double distance(const PersonAtPose& person, double sigmas, double x, double y, double gradient[2]);

 private:
  std::vector<PersonAtPose> people_;
  PersonHinges hinges_;
};

}  // namespace stepaside::planning::teb
