#pragma once
// A tracked person as the avoidance stage uses it: where they are now and the velocity the
// predictor expects them to keep (paper section IV-B: x_obj(t + dt), v_obj(t + dt)). A plain
// value, so the local costmap and the avoidance goal can be fed from the Predictor or straight
// from the simulator's ground truth.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/time.hpp"
#include "prediction/predictor.hpp"

namespace stepaside::prediction {

struct PredictedPerson {
  TrackId id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< m, map frame
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< m/s, map frame
};

/// The listed tracks predicted to t (or to their last measurement, if that is later); ids the
/// predictor does not know are left out.
std::vector<PredictedPerson> predicted_people(const Predictor& predictor, std::span<const TrackId> tracks, Time t);

}  // namespace stepaside::prediction
