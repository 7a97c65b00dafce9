#pragma once

#include "core/pose.hpp"

namespace stepaside {

/// What the robot is for, when nobody is in the way: hold a pose, or go to a goal.
struct Task {
  enum class Kind { kStay, kGoTo };
  Kind kind = Kind::kStay;
  Pose2 goal;  ///< the pose to hold (kStay) or to reach (kGoTo)

  static Task stay(const Pose2& pose) { return {Kind::kStay, pose}; }
  static Task go_to(const Pose2& goal) { return {Kind::kGoTo, goal}; }
};

}  // namespace stepaside
