#pragma once
// A prior on where people walk: someone walking nearly parallel to a wall keeps walking parallel
// to it. A constant-velocity prediction carries the heading estimate's error out along the path.
// With full perception, a walker 0.19 m off the corridor's centre line (on the robot's right,
// non_yielding, bench seed 11) had their heading estimated 0-0.04 rad off, 0.025 rad (1.5
// degrees) when the robot chose its side 7 m ahead of them: that put their predicted line on the
// centre line there. The robot stepped to the narrow side of the 2.2 m corridor and passed them
// at 0.25 m (docs/prediction.md).
//
// The rule, per person: among headings within max_angle of their estimated one, find the one along
// which their distance to the nearest wall changes least over lookahead (sampled every metre),
// and if that change stays within tolerance on average, that is the wall's direction: their
// velocity is turned onto it (speed kept). People farther than reach from every wall, slower
// than min_speed, or whose nearest parallel is further off than max_angle keep their
// estimate: they may be crossing on purpose. So do people within min_distance of the robot:
// near it, a heading error moves their predicted line little, and a heading off the wall's
// direction is most likely their own swerve round the robot, which tells the robot which side
// they will pass on.

#include <span>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "prediction/predicted_person.hpp"

namespace stepaside::prediction {

struct AlongWallsConfig {
  /// Largest heading correction, rad: above the 0-0.04 rad of heading error in that run and the
  /// 0.067 rad of non_yielding seed 4 (full perception; 0.06 until 2026-12-17, and the robot
  /// stepped to the walker's side there), below the turn of someone who means to cross a
  /// corridor. 0: off.
  double max_angle = 0.08;
  /// A person counts as beside a wall within this distance of it, m (a 2.2 m corridor's
  /// centre line is 1.1 m from both).
  double reach = 2.0;
  /// How far ahead the wall's direction is measured, m.
  double lookahead = 5.0;
  /// Mean change of the distance to the wall along the chosen heading that still counts as
  /// parallel, m. Over a 5 m lookahead a heading 0.007 rad off a straight wall gives 0.02 m, and
  /// the headings tried are 1.3 mrad apart, so this passes only a wall that stays straight (to
  /// within a fraction of a cell) over the lookahead.
  double tolerance = 0.02;
  /// People slower than this have no heading to correct, m/s.
  double min_speed = 0.2;
  /// People nearer the robot than this keep their estimate, m. Corrected within 4 m as well,
  /// someone catching up from behind lost the start of their swerve round the robot from its
  /// prediction, and the robot stepped to the side they were swerving to: 14 instead of 19 of
  /// 20 corridor_overtaking runs kept 0.5 m (truth perception, bench seeds 1-20).
  double min_distance = 4.0;

  template <class V>
  void visit(V& v) {
    v("max_angle", max_angle, "largest correction of a person's heading onto a nearby wall's direction, rad (0: off)");
    v("reach", reach, "a person within this of a wall counts as walking beside it, m");
    v("lookahead", lookahead, "how far ahead of the person the wall's direction is measured, m");
    v("tolerance", tolerance, "mean change of the wall distance along a heading that still counts as parallel, m");
    v("min_speed", min_speed, "people slower than this keep their estimate, m/s");
    v("min_distance", min_distance, "people nearer the robot than this keep their estimate, m");
  }
};

/// Throws std::invalid_argument unless max_angle is in [0, pi/4], reach, lookahead and
/// tolerance are > 0 and min_speed, min_distance >= 0 (all finite).
void validate(const AlongWallsConfig& config);

/// `people` with each velocity turned onto the direction of the wall beside them by the rule of
/// the file comment; `walls` is the distance to the static obstacles, `robot` the robot's
/// position. A person or field value that is not finite leaves that person as they are.
std::vector<PredictedPerson> along_walls(std::span<const PredictedPerson> people, const Eigen::Vector2d& robot,
                                         const DistanceField& walls, const AlongWallsConfig& config);

}  // namespace stepaside::prediction
