#pragma once
// People as the Timed Elastic Band sees them: each a predicted trajectory (the Predictor's
// horizon, or any samples of mean and covariance over time), looked up at the time stamp of
// each band pose, so the band keeps away from where a person will be when the robot gets there
// rather than from where the person is now (TEB's dynamic obstacles, which only extrapolate a
// constant velocity).

#include <vector>

#include "core/time.hpp"
#include "perception/constant_velocity_ekf.hpp"

namespace stepaside::planning {

struct PredictedPerson {
  /// Increasing in time (absolute, the front end's epoch); one sample is a standing person.
  std::vector<perception::PositionPrediction> samples;
};

/// Linear interpolation of mean and covariance between the samples around t. Before the first
/// sample: the first; after the last: the last two samples' velocity continued, with the last
/// covariance. Requires a non-empty trajectory (see usable()).
perception::PositionPrediction predicted_at(const PredictedPerson& person, Time t);

/// Whether the prediction covers time t: a standing person (one sample) always, a moving one
/// up to `extension` seconds past its last sample. The band keeps no distance from a person
/// beyond that: a constant velocity continued past the horizon sweeps a person through the whole
/// scene (through a corridor and the robot's retreat point), and the band learns to wait for
/// that ghost to pass instead of moving (TEB extrapolates dynamic obstacles without end). The
/// next cycle's prediction reaches further.
bool predicted_until(const PredictedPerson& person, Time t, double extension);

/// Finite samples with strictly increasing times: what predicted_at() needs. The planner
/// skips (and counts) people that fail it rather than plan around NaN.
bool usable(const PredictedPerson& person);

}  // namespace stepaside::planning
