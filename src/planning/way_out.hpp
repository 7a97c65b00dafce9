#pragma once
// The avoidance point's last resort when nothing is feasible and the way back is not taken
// (AvoidancePointSelector's fallback): a step out of the people's way, judged by where they are
// going rather than where they stand. Straight away from where they stood, a robot that someone
// was catching up with fled ahead of them, in their lane, at less than their speed.
//
// Of `directions` points `distance` from the robot, evenly spaced and tried from
// `first_direction` alternately to either side of it, each is walked to straight at `speed` and
// then held, and scored by its closest approach over `horizon` to every person's
// constant-velocity prediction, counted up to `enough` (beyond it a way is clear enough), less
// `w_hyst` per metre from the previous avoidance point. The best wins; among equal scores the
// one nearest first_direction.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <span>

#include "prediction/predicted_person.hpp"

namespace stepaside::planning {

struct WayOutOptions {
  double distance = 1.0;   ///< m
  int directions = 16;     ///< >= 1
  double speed = 0.8;      ///< m/s, > 0
  double horizon = 5.0;    ///< s
  double enough = 1.5;     ///< m
  double w_hyst = 0.2;     ///< per m
};

struct WayOut {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double closest_approach = 0.0;  ///< m, to the nearest person's prediction on the way there
};

/// The closest approach over [0, horizon] of a robot walking straight from `from` to `to` at
/// `speed` (> 0) and then standing there, to people moving at constant velocity (+inf with
/// nobody). Exact: the relative motion is linear while the robot walks and while it stands.
double closest_approach(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double speed,
                        std::span<const prediction::PredictedPerson> people, double horizon);

/// The way out of the file comment; directions whose point is not finite or for which
/// `passable(point)` is false are skipped, and with none left, or nobody with a finite
/// position and velocity, there is none.
std::optional<WayOut> way_out(const Eigen::Vector2d& robot, double first_direction,
                              std::span<const prediction::PredictedPerson> people,
                              const std::function<bool(const Eigen::Vector2d&)>& passable,
                              const std::optional<Eigen::Vector2d>& previous, const WayOutOptions& options);

}  // namespace stepaside::planning
