#include "behavior/conflict_manager.hpp"

#include "core/segment.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace stepaside::behavior {

const char* to_string(State state) {
  switch (state) {
    case State::kIdle: return "IDLE";
    case State::kNavigating: return "NAVIGATING";
    case State::kAvoiding: return "AVOIDING";
    case State::kResuming: return "RESUMING";
  }
  return "?";
}

namespace {

void require_non_negative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0)
    throw std::invalid_argument(fmt::format("behavior: {} must be finite and >= 0 (got {})", name, value));
}


}  // namespace

ConflictManager::ConflictManager(const ConflictManagerConfig& config) : config_(config) {
  require_non_negative(config.min_avoid_time, "min_avoid_time");
  require_non_negative(config.home_position_tolerance, "home_position_tolerance");
  require_non_negative(config.home_yaw_tolerance_deg, "home_yaw_tolerance_deg");
  require_non_negative(config.goal_tolerance, "goal_tolerance");
  require_non_negative(config.rejoin_distance, "rejoin_distance");
}

void ConflictManager::set_task(const Task& task, Time t) {
  task_ = task;
  avoidance_point_.reset();
  const State to = task.kind == Task::Kind::kStay ? State::kIdle : State::kNavigating;
  enter(to, t, task.kind == Task::Kind::kStay ? "new task: hold a pose" : "new task: go to a goal");
}

void ConflictManager::enter(State to, Time t, std::string reason, std::optional<double> ttc) {
  transitions_.push_back({t, state_, to, std::move(reason), ttc});
  state_ = to;
  entered_at_ = t;
}

bool ConflictManager::home_regained(const Pose2& robot) const {
  const double yaw_tol = config_.home_yaw_tolerance_deg * M_PI / 180.0;
  return (robot.t - task_.goal.t).norm() <= config_.home_position_tolerance &&
         std::abs(wrap_angle(robot.yaw - task_.goal.yaw)) <= yaw_tol;
}

bool ConflictManager::back_on_course(const BehaviorInput& in) const {
  const double d = in.lane ? distance_to_segment(in.robot.t, in.lane->first, in.lane->second)
                           : distance_to_segment(in.robot.t, departure_.t, task_.goal.t);
  return d <= config_.rejoin_distance;
}

BehaviorDecision ConflictManager::update(const BehaviorInput& in) {
  const bool navigating = task_.kind == Task::Kind::kGoTo;
  if (in.risk && in.avoidance_point) avoidance_point_ = in.avoidance_point;
  const auto margin = [&] {
    return in.time_to_conflict ? fmt::format(" in {:.1f} s", *in.time_to_conflict) : std::string();
  };
  const auto goal_reached = [&] { return (in.robot.t - task_.goal.t).norm() <= config_.goal_tolerance; };

  switch (state_) {
    case State::kIdle:
    case State::kNavigating:
      if (state_ == State::kNavigating && goal_reached()) {
        task_ = Task::stay(task_.goal);
        enter(State::kIdle, in.t, "goal reached; holding it");
      } else if (in.risk) {
        departure_ = in.robot;
        enter(State::kAvoiding, in.t, "conflict predicted" + margin(), in.time_to_conflict);
      }
      break;
    case State::kAvoiding:
      if (!in.risk && in.t - entered_at_ >= config_.min_avoid_time) {
        enter(State::kResuming, in.t,
              fmt::format("risk cleared after {:.1f} s of avoiding; {}", in.t - entered_at_,
                          navigating ? "going on to the goal" : "returning to the remembered pose"));
        avoidance_point_.reset();
      }
      break;
    case State::kResuming:
      if (in.risk) {
        enter(State::kAvoiding, in.t, "conflict predicted again while resuming" + margin(),
              in.time_to_conflict);
      } else if (!navigating && home_regained(in.robot)) {
        ++completed_cycles_;
        enter(State::kIdle, in.t, "remembered pose regained");
      } else if (navigating && goal_reached()) {
        ++completed_cycles_;
        task_ = Task::stay(task_.goal);
        enter(State::kIdle, in.t, "goal reached while resuming; holding it");
      } else if (navigating && back_on_course(in)) {
        ++completed_cycles_;
        enter(State::kNavigating, in.t, in.lane ? "on the detour lane" : "back on the interrupted course");
      }
      break;
  }
  return decision();
}

BehaviorDecision ConflictManager::decision() const {
  BehaviorDecision d;
  d.state = state_;
  d.navigating = task_.kind == Task::Kind::kGoTo;
  if (state_ == State::kAvoiding)
    d.target = avoidance_point_;
  else
    d.target = task_.goal;
  return d;
}

}  // namespace stepaside::behavior
