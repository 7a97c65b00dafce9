#pragma once
// Ways back to a navigation task after yielding. The paper resumes along the interrupted course
// once the risk on it has cleared (section IV-C). In a crowd someone is always about to cross
// that one line, so the robot waited at its avoidance point until the time limit (crowd_replay,
// truth perception: 0 of 20 seeds reached the goal, although a search over the recorded people's
// paths found a way 1.5 m clear of everyone in all 20; 6 of 20 with detours); behind a slower
// walker it could only follow.
//
// While it yields, the pipeline therefore also tests detours: lanes parallel to the course,
// entered through a via point `detour_ahead` along it and `offset` to the robot's side, merging
// back to the goal at their end. Each is laid out in time and tested against every person's
// prediction exactly as the interrupted course is (prediction::ConflictRisk::clearance). The
// risk flag still clears only after clear_time of clear predictions on whichever course is in
// force, so a detour does not make the robot resume sooner, only along a way that is clear.
// The robot keeps to the lane until it yields again and finds the interrupted course clear. It
// does not merge back as soon as that course looks clear: the 3 s horizon sees only the start
// of an overtaking, so behind a slower walker the way back looked clear until the robot had
// nearly caught up, and it yielded again. Nor does it change lanes while walking, before the
// risk flag rises: tried, the crowd's success fell from 6 to 1 of 20 as the robot wandered from
// lane to lane.

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/occupancy_grid.hpp"
#include "core/pose.hpp"
#include "core/time.hpp"

namespace stepaside::pipeline {

struct ResumeCourseConfig {
  /// Lateral offsets of the via points (+ left of the course), in order of preference. The
  /// sidewalk and hall have room for 3 m either way; a corridor's walls rule them out.
  std::vector<double> detour_offsets = {1.5, -1.5, 3.0, -3.0};
  /// Distance of the via points along the course: about the 2.4 m the conflict test looks
  /// ahead at nominal_speed over the 3 s horizon, so the tested part of a detour is its side step.
  double detour_ahead = 2.0;
  /// Least distance to static obstacles along a detour's first detour_check_length: the Go1's
  /// 0.36 m circumscribed radius and 0.1 m of margin.
  double static_clearance = 0.46;
  /// The side step and about 4 m of lane beyond it, past the edge of the 10 m local map (5 m
  /// from the robot), beyond which nothing static is known and the check passes. Checked over
  /// 4 m, which covers only the side step, a lane laid through a line of lamp posts was taken,
  /// and the robot touched one (crowd_replay, full perception, bench seed 23 with
  /// risk.clear_margin 0.15).
  double detour_check_length = 8.0;
  /// Among the clear detours the one with the largest clearance (least uncertain distance to
  /// anyone's prediction) is taken, but clearance beyond the clearing criterion by more than
  /// this counts the same, so a nearer lane is preferred when both are amply clear. The 3 s
  /// horizon sees only the first part of an overtaking: a lane that is just clear now comes
  /// within the safety radius as the robot draws abreast, and it yields again.
  double ample_clearance = 1.0;
  /// A lane ends this many metres along the course per metre it lies beside the goal, and the
  /// robot merges back diagonally: at the Go1's 0.8 m/s a 3 m lane ends 6 m before the goal.
  double merge_taper = 2.0;
  /// A via point counts as passed once the robot is this close to it along the course.
  double via_passed_distance = 0.5;

  template <class V>
  void visit(V& v) {
    v("detour_offsets", detour_offsets,
      "lateral offsets of the detours tested while yielding during navigation, + left, in order of preference, m "
      "(empty: resume along the interrupted course only, as in the paper)");
    v("detour_ahead", detour_ahead, "distance of a detour's via point along the course, m");
    v("static_clearance", static_clearance, "least distance of a detour to static obstacles, m");
    v("detour_check_length", detour_check_length, "length of a detour checked against static obstacles, m");
    v("ample_clearance", ample_clearance,
      "clearance beyond the clearing criterion by more than this counts the same when choosing among clear detours, m");
    v("merge_taper", merge_taper,
      "a lane ends this far along the course per metre it lies beside the goal, so the robot merges back diagonally");
    v("via_passed_distance", via_passed_distance,
      "a detour's via point counts as passed once the robot is this close to it along the course, m");
  }
};

/// Throws std::invalid_argument naming the field for a config that cannot work.
void validate(const ResumeCourseConfig& config);

/// A lane beside the course.
struct Detour {
  Eigen::Vector2d via = Eigen::Vector2d::Zero();       ///< where the robot enters the lane
  Eigen::Vector2d forward = Eigen::Vector2d::UnitX();  ///< unit, the course's direction
  double offset = 0.0;  ///< m, + left of the course, measured from where the robot was when it was chosen
  Eigen::Vector2d lane_end = Eigen::Vector2d::Zero();  ///< where the lane turns back to the goal

  /// The way from `robot` to `goal` along the lane: the via point until the robot has come
  /// within via_passed_distance of it along the course, then the lane detour_ahead beyond the
  /// robot (so that the robot keeps to it), the lane's end (until the robot is as near it as
  /// that), the goal.
  std::vector<Eigen::Vector2d> route(const Eigen::Vector2d& robot, const Eigen::Vector2d& goal,
                                     const ResumeCourseConfig& config) const;
};

/// The detours from `robot` toward `heading_to` (a point ahead on the course, not the robot's
/// own position), in the config's order. A lane runs through its via point along the course and
/// ends abreast of the goal less merge_taper times its distance from it. Left out: lanes that
/// would end before they begin (the goal is too near), and those whose route passes within
/// static_clearance of an obstacle of `static_field` over its first detour_check_length (null:
/// nothing static is known).
std::vector<Detour> detours(const Eigen::Vector2d& robot, const Eigen::Vector2d& heading_to,
                            const Eigen::Vector2d& goal, const DistanceField* static_field,
                            const ResumeCourseConfig& config);

/// The point `distance` along a polyline (its end if shorter; its start if it has one point).
Eigen::Vector2d point_along(std::span<const Eigen::Vector2d> route, double distance);

/// The robot's future along a route (a polyline from its position) at constant speed, sampled
/// every `step` up to `horizon` after t and held at the route's end: ConflictRisk's robot future.
std::vector<StampedPose> lay_along(std::span<const Eigen::Vector2d> route, Time t, double yaw, double speed,
                                   double step, double horizon);

}  // namespace stepaside::pipeline
