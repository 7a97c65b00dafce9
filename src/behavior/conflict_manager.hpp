#pragma once
// The behaviour of the paper's section IV (Fig. 2): the robot does its task (hold a pose, or go
// to a goal) until a person is predicted to come into conflict with it; then it remembers what
// it was doing, yields toward the avoidance point, and once the risk is gone returns to the
// remembered pose or goes on to the goal.
//
//   IDLE / NAVIGATING --risk--> AVOIDING --risk cleared, min_avoid_time--> RESUMING
//   RESUMING --home regained--> IDLE          RESUMING --back on course--> NAVIGATING
//   RESUMING --risk--> AVOIDING               NAVIGATING --goal reached--> IDLE (hold the goal)
//
// The manager decides *what to drive to*; the local planner decides how. It does not debounce
// the risk itself: prediction::ConflictRisk rises and clears with hysteresis and only clears
// once the person has left the safety zone, so one encounter gives one avoid-resume cycle. The
// manager adds a minimum time in AVOIDING so a risk that flickers off for one frame does not
// send the robot back into the person's way. Every transition is logged with its reason.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/pose.hpp"
#include "core/task.hpp"
#include "core/time.hpp"

namespace stepaside::behavior {

enum class State { kIdle, kNavigating, kAvoiding, kResuming };
const char* to_string(State state);

struct ConflictManagerConfig {
  double min_avoid_time = 1.0;        ///< s
  double home_position_tolerance = 0.1;  ///< m
  double home_yaw_tolerance_deg = 5.0;   ///< deg
  double goal_tolerance = 0.25;       ///< m
  double rejoin_distance = 0.3;       ///< m

  template <class V>
  void visit(V& v) {
    v("min_avoid_time", min_avoid_time,
      "shortest stay in AVOIDING, so a risk that flickers off does not send the robot back, s");
    v("home_position_tolerance", home_position_tolerance,
      "distance at which the remembered idle pose counts as regained, m");
    v("home_yaw_tolerance_deg", home_yaw_tolerance_deg,
      "heading error at which the remembered idle pose counts as regained, deg");
    v("goal_tolerance", goal_tolerance, "distance at which a navigation goal counts as reached, m");
    v("rejoin_distance", rejoin_distance,
      "after yielding while navigating: distance to the interrupted course (departure point to "
      "goal), or to the detour lane it resumed on, at which the robot counts as back on course, m");
  }
};

/// What the behaviour is told each cycle.
struct BehaviorInput {
  Time t = 0.0;
  Pose2 robot;                      ///< planar base pose, map frame
  bool risk = false;                ///< a predicted conflict (prediction::ConflictRisk, with hysteresis)
  std::optional<double> time_to_conflict;  ///< s, of the most urgent risky track, when risk
  std::optional<Pose2> avoidance_point;    ///< the selector's current choice, when risk
  /// Navigating on a detour (a lane beside the interrupted course, pipeline/resume_courses.hpp):
  /// the lane from its via point to its end. RESUMING then ends on reaching the lane instead of
  /// the interrupted course.
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> lane;
};

/// Where the local planner should drive this cycle.
struct BehaviorDecision {
  State state = State::kIdle;
  /// The pose to drive to: the task's pose (IDLE), the goal (NAVIGATING, RESUMING while
  /// navigating), the avoidance point (AVOIDING), the remembered pose (RESUMING while idle).
  /// Empty while AVOIDING without an avoidance point yet: hold still.
  std::optional<Pose2> target;
  bool navigating = false;  ///< the task is a goal (the planner follows the global path)
};

struct Transition {
  Time t = 0.0;
  State from = State::kIdle;
  State to = State::kIdle;
  std::string reason;
  std::optional<double> time_to_conflict;  ///< s, on entering AVOIDING: the reaction margin
};

class ConflictManager {
 public:
  /// Throws std::invalid_argument for negative or non-finite tolerances.
  explicit ConflictManager(const ConflictManagerConfig& config = {});

  /// A new task (replaces any remembered one): IDLE for kStay, NAVIGATING for kGoTo.
  void set_task(const Task& task, Time t);

  /// Advances the state machine by one cycle.
  BehaviorDecision update(const BehaviorInput& input);

  State state() const { return state_; }
  const Task& task() const { return task_; }
  /// Every transition since construction, in order.
  const std::vector<Transition>& transitions() const { return transitions_; }
  /// Completed avoid-resume cycles (entries into RESUMING that reached IDLE or NAVIGATING).
  int completed_cycles() const { return completed_cycles_; }

 private:
  void enter(State to, Time t, std::string reason, std::optional<double> ttc = std::nullopt);
  bool home_regained(const Pose2& robot) const;
  bool back_on_course(const BehaviorInput& input) const;
  BehaviorDecision decision() const;

  ConflictManagerConfig config_;
  Task task_;
  State state_ = State::kIdle;
  Time entered_at_ = 0.0;
  Pose2 departure_;                   ///< where the robot left its course to yield
  std::optional<Pose2> avoidance_point_;
  std::vector<Transition> transitions_;
  int completed_cycles_ = 0;
};

}  // namespace stepaside::behavior
