#include "pipeline/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/segment.hpp"
#include "prediction/along_walls.hpp"
#include "prediction/predicted_person.hpp"

namespace stepaside::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void require_positive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0)
    throw std::invalid_argument(fmt::format("pipeline: {} must be finite and > 0 (got {})", name, value));
}

Pose2 planar(const Pose3& T) {
  const Eigen::Vector3d x_axis = T.rotation().col(0);
  return {T.t.head<2>(), std::atan2(x_axis.y(), x_axis.x())};
}

// Index of the polyline segment nearest p.
std::size_t nearest_segment(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& p) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double d = distance_to_segment(p, path[i], path[i + 1]);
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

// Where a robot walking at body-frame velocity v comes to rest if it brakes now: one control
// period at v (the command holds that long), then the TEB's deceleration limit.
Eigen::Vector2d stopping_point(const Pose2& robot, const Command& v, const planning::TebConfig& teb) {
  const Eigen::Vector2d velocity = robot.rotation() * Eigen::Vector2d(v.vx, v.vy);
  const double speed = velocity.norm();
  if (!(speed > 0.0)) return robot.t;
  const double deceleration = std::min(teb.acc_lim_x, teb.acc_lim_y);
  return robot.t + velocity / speed * (speed * teb.control_period + speed * speed / (2.0 * deceleration));
}

// The conventional baseline is teb_local_planner's behaviour: with no feasible band it brakes
// to a stop, its band starts at the measured velocity, and its command is the band's first
// segment. Escaping from a person who walks at the robot (TebConfig::escape_horizon), starting
// the band at the command the base is speeding up to (TebConfig::start_from_command) and
// leading the command by the base's lag (TebConfig::command_lead) are the proactive strategy's.
planning::TebConfig teb_for(const PipelineConfig& c) {
  planning::TebConfig teb = c.teb;
  if (c.strategy == "conventional") {
    teb.escape_horizon = 0.0;
    teb.start_from_command = false;
    teb.command_lead = 0.0;
  }
  return teb;
}

}  // namespace

void validate(const PipelineConfig& c) {
  if (c.strategy != "proactive" && c.strategy != "conventional" && c.strategy != "orca")
    throw std::invalid_argument(
        fmt::format("pipeline: strategy must be proactive, conventional or orca (got '{}')", c.strategy));
  require_positive(c.sensor_timeout, "sensor_timeout");
  if (!std::isfinite(c.perception_warm_up) || c.perception_warm_up < 0.0)
    throw std::invalid_argument(
        fmt::format("pipeline: perception_warm_up must be finite and >= 0 (got {})", c.perception_warm_up));
  require_positive(c.track_timeout, "track_timeout");
  require_positive(c.replan_period, "replan_period");
  require_positive(c.nominal_speed, "nominal_speed");
  require_positive(c.came_from_length, "came_from_length");
  require_positive(c.local_goal_distance, "local_goal_distance");
  if (!std::isfinite(c.final_approach_distance) || c.final_approach_distance < 0.0)
    throw std::invalid_argument(fmt::format("pipeline: final_approach_distance must be finite and >= 0 (got {})",
                                            c.final_approach_distance));
  validate(c.resume);
  planning::validate(c.avoidance_heading);
  prediction::validate(c.along_walls);
}

Pipeline::Pipeline(const PipelineConfig& config, const OccupancyGrid* known_map)
    : config_((validate(config), config)),
      perception_(make_perception_front_end(config_)),
      watchdog_(perception_->needed_streams(), config.sensor_timeout),
      predictor_(config.prediction),
      risk_(config.risk),
      local_costmap_(config.costmap),
      field_(config.potential_field),
      selector_(config.avoidance_point),
      teb_(teb_for(config)),
      orca_(config.orca, config.teb),
      behavior_(config.behavior),
      proactive_(config.strategy == "proactive") {
  if (known_map) {
    known_map_ = *known_map;
    global_planner_ = std::make_unique<planning::GlobalPlanner>(*known_map_, config.global_planner);
  }
}

Pipeline::~Pipeline() = default;

void Pipeline::set_task(const Task& task, Time t) {
  behavior_.set_task(task, t);
  global_path_.clear();
  global_goal_.reset();
  previous_avoidance_point_.reset();
  previous_field_goal_.reset();
  detour_.reset();
}

void Pipeline::set_initial_pose(const Pose3& T_map_base, Time t) { perception_->set_initial_pose(T_map_base, t); }

void Pipeline::push_imu(const ImuSample& sample) {
  if (perception_->push_imu(sample)) feed("imu", sample.stamp);
}

void Pipeline::push_points(const PointFrame& frame) {
  if (perception_->push_points(frame)) feed("lidar", frame.stamp);
}

void Pipeline::push_odometry(const OdometrySample& o) {
  if (perception_->push_odometry(o)) feed("odometry", o.t);
}

void Pipeline::push_people(Time t, std::span<const ObservedPerson> people) {
  if (perception_->push_people(t, people)) feed("people", t);
}

void Pipeline::feed(const char* stream, Time t) {
  if (watchdog_.watches(stream)) watchdog_.feed(stream, t);
}

void Pipeline::update_tracks(Time t) {
  for (const PersonObservation& o : perception_->take_people())
    if (prediction::accepted(predictor_.update(o.person.id, o.t, o.person.position))) last_seen_[o.person.id] = o.t;
  for (auto it = last_seen_.begin(); it != last_seen_.end();) {
    if (t - it->second > config_.track_timeout) {
      predictor_.drop(it->first);
      it = last_seen_.erase(it);
    } else {
      ++it;
    }
  }
}

std::vector<Eigen::Vector2d> Pipeline::course_route(const Eigen::Vector2d& robot,
                                                   const std::optional<Detour>& detour) const {
  const Eigen::Vector2d& goal = behavior_.task().goal.t;
  if (detour) return detour->route(robot, goal, config_.resume);
  std::vector<Eigen::Vector2d> route{robot};
  if (global_path_.size() >= 2) {
    for (std::size_t i = nearest_segment(global_path_, robot) + 1; i < global_path_.size(); ++i)
      route.push_back(global_path_[i]);
  } else {
    route.push_back(goal);
  }
  return route;
}

std::vector<StampedPose> Pipeline::lay_out(Time t, const Pose2& robot, std::span<const Eigen::Vector2d> route) const {
  return lay_along(route, t, robot.yaw, config_.nominal_speed, config_.prediction.horizon_step,
                   config_.prediction.horizon);
}

std::vector<StampedPose> Pipeline::robot_future(Time t, const Pose2& robot) const {
  // ConflictRisk's "pose when idle, planned path with its timing when navigating". While the
  // robot yields (AVOIDING, RESUMING) the question is whether it could resume now, so the future
  // is the resumed task's, not the pose it is holding: the course to the goal (the interrupted
  // one, or the detour in force), or the walk back to the remembered pose. Judged against the
  // held pose instead, a robot that stops for a person still 4 m away sees no conflict within
  // the horizon, resumes, and meets the same person again (two cycles for one encounter).
  const behavior::State state = behavior_.state();
  const bool yielding = state == behavior::State::kAvoiding || state == behavior::State::kResuming;
  const bool navigating = behavior_.task().kind == Task::Kind::kGoTo;
  std::vector<Eigen::Vector2d> route{robot.t};
  if (navigating && (state == behavior::State::kNavigating || yielding))
    route = course_route(robot.t, detour_);
  else if (!navigating && yielding)
    route.push_back(behavior_.task().goal.t);
  return lay_out(t, robot, route);
}

void Pipeline::choose_course(Time t, const Pose2& robot, std::span<const prediction::TrackId> ids,
                             bool in_force_clear) {
  // The course in force is clear: the risk flag is counting down on it.
  if (in_force_clear) return;
  const double clear = config_.risk.safety_radius + config_.risk.clear_margin;
  if (detour_ && course_clearance(t, robot, ids, std::nullopt) > clear) {
    detour_.reset();
    return;
  }
  const std::vector<Eigen::Vector2d> interrupted = course_route(robot.t, std::nullopt);
  const Eigen::Vector2d& goal = behavior_.task().goal.t;
  const DistanceField& field = local_costmap_.static_field();
  std::optional<Detour> best;
  double best_score = clear;
  for (const Detour& d : detours(robot.t, point_along(interrupted, config_.resume.detour_ahead), goal, &field,
                                 config_.resume)) {
    // Beyond the local map, the known map says whether the lane is open to the goal.
    if (global_planner_ && global_planner_->first_blocked_segment(d.route(robot.t, goal, config_.resume))) continue;
    const double score = std::min(course_clearance(t, robot, ids, d), clear + config_.resume.ample_clearance);
    if (score > best_score + 1e-9) best = d, best_score = score;
  }
  if (best) detour_ = best;
}

double Pipeline::course_clearance(Time t, const Pose2& robot, std::span<const prediction::TrackId> ids,
                                  const std::optional<Detour>& detour) const {
  return risk_.clearance(t, predictor_, ids, lay_out(t, robot, course_route(robot.t, detour)));
}

void Pipeline::record_came_from(const Pose2& robot) {
  if (!came_from_.empty() && (came_from_.back() - robot.t).norm() < 0.1) return;
  came_from_.push_back(robot.t);
  double length = 0.0;
  std::size_t keep_from = came_from_.size() - 1;
  while (keep_from > 0 && length < config_.came_from_length) {
    length += (came_from_[keep_from] - came_from_[keep_from - 1]).norm();
    --keep_from;
  }
  came_from_.erase(came_from_.begin(), came_from_.begin() + static_cast<std::ptrdiff_t>(keep_from));
}

void Pipeline::select_avoidance_point(const Pose2& robot, std::span<const prediction::PredictedPerson> people,
                                      behavior::BehaviorInput& input) {
  // x_g of equation 6: on the final approach the task's goal (final_approach_distance), else
  // the side step beside the people's paths.
  const Task& task = behavior_.task();
  if (task.kind == Task::Kind::kGoTo && (task.goal.t - robot.t).norm() < config_.final_approach_distance)
    field_.compute(local_costmap_, task.goal.t);
  else
    field_.compute(local_costmap_, people, previous_field_goal_, previous_avoidance_point_);
  previous_field_goal_ = planning::previous_for_next_cycle(previous_field_goal_, field_.goal());
  planning::AvoidanceRequest request;
  request.robot = robot.t;
  request.robot_yaw = robot.yaw;
  request.previous_point = previous_avoidance_point_;
  request.stopping_point = stopping_point(robot, perception_->velocity(), config_.teb);
  request.came_from = came_from_;
  request.people = people;
  planning::AvoidanceChoice choice = selector_.select(local_costmap_, field_, request);
  previous_avoidance_point_ = choice.point;
  // The robot walks there without turning round: backward or sideways is free (section IV-C).
  // It only squares up with the wall it stands beside (avoidance_heading.hpp).
  input.avoidance_point = Pose2(choice.point, planning::avoidance_heading(choice.point, robot.yaw,
                                                                          local_costmap_.static_field(),
                                                                          config_.avoidance_heading));
  diagnostics_.field_goal = field_.goal();
  diagnostics_.avoidance = std::move(choice);
}

void Pipeline::update_global_path(Time t, const Pose2& robot, const Pose2& goal, bool now) {
  const bool new_goal = !global_goal_ || (*global_goal_ - goal.t).norm() > 1e-6;
  if (!now && !new_goal && !global_path_.empty() && t - global_path_time_ < config_.replan_period) return;
  global_goal_ = goal.t;
  global_path_time_ = t;
  if (!global_planner_) {
    global_path_ = {robot.t, goal.t};
    return;
  }
  const planning::GlobalPlan plan = global_planner_->plan(robot.t, goal.t);
  global_path_ = plan.ok() ? plan.path : std::vector<Eigen::Vector2d>{robot.t, goal.t};
}

Command Pipeline::plan_motion(Time t, const Pose2& robot, const behavior::BehaviorDecision& decision, bool resumed,
                              std::span<const prediction::TrackId> ids) {
  if (!decision.target) {
    diagnostics_.planner_status = "hold";
    diagnostics_.planner_message = "no target yet: holding still";
    teb_.clear();
    return {};
  }
  const bool follow_path = decision.navigating && decision.state != behavior::State::kAvoiding;
  // While avoiding, the global path is not followed but still replanned from where the robot
  // is: it is the course the robot resumes on, which robot_future() tests. Kept from before the
  // avoidance, the course ran straight from the robot to the path's next vertex, through the
  // wall of the doorway; judged clear there, the robot resumed on the planned path through the
  // door, toward the person it had yielded to, and yielded again (doorway, full perception,
  // bench seed 5).
  //
  // On resuming it is replanned at once: planned up to replan_period earlier from where the robot
  // stood then, the path joined the corridor's centre line behind the robot, which walked back
  // and sideways to it before setting off (non_yielding, bench seed 15: 1.5 s, 0.4 m forward).
  if (decision.navigating) update_global_path(t, robot, behavior_.task().goal, resumed);
  else global_path_.clear();

  planning::TebRequest request;
  request.now = t;
  request.start = robot;
  request.velocity = perception_->velocity();
  request.goal = *decision.target;
  // Nothing static within the local map: free space (the distance field would be +inf).
  if (std::isfinite(local_costmap_.static_field().distance(robot.t))) request.field = &local_costmap_.static_field();
  if (follow_path && global_path_.size() >= 2) {
    // TEB plans to a local goal on the course (the global path, through the detour's via point
    // when one is in force: teb_local_planner's max_global_plan_lookahead_dist), facing along
    // it, with via-points up to it.
    const std::vector<Eigen::Vector2d> route = course_route(robot.t, detour_);
    std::vector<Eigen::Vector2d> local{robot.t};
    double length = 0.0;
    for (std::size_t i = 1; i < route.size(); ++i) {
      const Eigen::Vector2d step = route[i] - local.back();
      if (length + step.norm() >= config_.local_goal_distance) {
        local.push_back(local.back() + (config_.local_goal_distance - length) * step.normalized());
        break;
      }
      length += step.norm();
      local.push_back(route[i]);
    }
    const bool at_final = (local.back() - decision.target->t).norm() < 1e-6;
    if (!at_final && local.size() >= 2) {
      const Eigen::Vector2d dir = local.back() - local[local.size() - 2];
      request.goal = Pose2(local.back(), std::atan2(dir.y(), dir.x()));
    }
    local_path_ = std::move(local);
    request.path = local_path_;
  }
  if (config_.strategy == "orca") return orca_motion(t, request, ids);
  // The TEB keeps clear of each person along their predicted path, at the band's own times.
  std::vector<planning::PredictedPerson> people;
  for (prediction::TrackId id : ids) {
    planning::PredictedPerson person;
    if (auto now = predictor_.predict(id, std::max(t, predictor_.find(id)->time()))) person.samples.push_back(*now);
    for (const auto& s : predictor_.predict_horizon(id, std::max(t, predictor_.find(id)->time())))
      person.samples.push_back(s);
    people.push_back(std::move(person));
  }
  request.people = people;
  const planning::TebResult result = teb_.plan(request);
  diagnostics_.planner_status = std::string(planning::to_string(result.status));
  diagnostics_.planner_message = result.message;
  diagnostics_.global_path = global_path_;
  if (const planning::TebBand* band = teb_.band())
    for (int i = 0; i < band->size(); ++i) diagnostics_.band.push_back(band->pose(i));
  return result.command;
}

Command Pipeline::orca_motion(Time t, const planning::TebRequest& request, std::span<const prediction::TrackId> ids) {
  const std::vector<prediction::PredictedPerson> people = prediction::predicted_people(predictor_, ids, t);
  const planning::OrcaPlan plan = orca_.plan({request.start, request.velocity, request.goal, request.field, people});
  diagnostics_.planner_status = std::string(planning::to_string(plan.status));
  diagnostics_.planner_message = plan.message;
  diagnostics_.global_path = global_path_;
  return plan.command;
}

Command Pipeline::step(Time t) {
  const auto start = Clock::now();
  diagnostics_ = CycleDiagnostics{};
  diagnostics_.t = t;
  diagnostics_.state = behavior_.state();

  perception_->update(t);
  diagnostics_.timings.odometry = perception_->odometry_ms();
  auto stage = Clock::now();
  update_tracks(t);
  diagnostics_.timings.perception = perception_->perception_ms() + ms_since(stage);

  // The pose is reported while the robot stands, too (a warming-up perception has one).
  if (!perception_->trajectory().empty()) diagnostics_.robot = planar(perception_->trajectory().back().pose);
  std::optional<std::string> stop = watchdog_.stale(t);
  if (!stop && !perception_->stop_reason().empty()) stop = perception_->stop_reason();
  if (!stop && perception_->trajectory().empty()) stop = "no pose yet: stopped";
  if (!stop) {
    if (!first_pose_time_) first_pose_time_ = t;
    if (const double since = t - *first_pose_time_; since < config_.perception_warm_up)
      stop = fmt::format("perception warming up: {:.1f} of {:.1f} s", since, config_.perception_warm_up);
  }
  if (stop) {
    diagnostics_.stop_reason = *stop;
    teb_.clear();
    diagnostics_.timings.total = ms_since(start);
    return {};
  }
  const Pose2 robot = diagnostics_.robot;
  record_came_from(robot);
  if (behavior_.task().kind != Task::Kind::kGoTo) detour_.reset();

  // Prediction and the conflict test.
  stage = Clock::now();
  std::vector<prediction::TrackId> ids;
  for (const auto& [id, seen] : last_seen_) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  diagnostics_.robot_future = robot_future(t, robot);
  const prediction::ConflictAssessment assessment = risk_.update(t, predictor_, ids, diagnostics_.robot_future);
  behavior::BehaviorInput input{t, robot, proactive_ && assessment.risk, std::nullopt, std::nullopt, std::nullopt};
  for (const prediction::TrackConflict& c : assessment.tracks) {
    if (c.risk) {
      const double ttc = std::max(0.0, c.time_of_closest_approach - t);
      input.time_to_conflict = input.time_to_conflict ? std::min(*input.time_to_conflict, ttc) : ttc;
    }
  }
  for (prediction::TrackId id : ids) {
    const perception::ConstantVelocityEkf* ekf = predictor_.find(id);
    TrackDiagnostics td{id, ekf->position(), ekf->velocity(), predictor_.predict_horizon(id, std::max(t, ekf->time())),
                        std::nullopt};
    for (const prediction::TrackConflict& c : assessment.tracks)
      if (c.id == id) td.conflict = c;
    diagnostics_.tracks.push_back(std::move(td));
  }
  diagnostics_.risk = assessment.risk;
  diagnostics_.time_to_conflict = input.time_to_conflict;
  diagnostics_.timings.prediction = ms_since(stage);

  // The local map (section IV-B, Fig. 4), and the avoidance point while a conflict is predicted
  // or the robot is still yielding: only then are the people swept into the map.
  stage = Clock::now();
  const bool avoid = proactive_ && (input.risk || behavior_.state() == behavior::State::kAvoiding);
  std::vector<prediction::PredictedPerson> people;
  if (avoid) {
    people = prediction::predicted_people(predictor_, ids, t);
    // People beside a wall of the known map, still some way off, keep walking along it
    // (along_walls.hpp). The known map reaches as far ahead as the robot chooses its side; the
    // local map does not.
    if (global_planner_)
      people = prediction::along_walls(people, robot.t, global_planner_->costmap().distance_field(),
                                      config_.along_walls);
  }
  local_costmap_.update(robot.t, known_map_ ? &*known_map_ : nullptr, perception_->static_points(), people);
  if (avoid) {
    select_avoidance_point(robot, people, input);
  } else {
    previous_avoidance_point_.reset();
    previous_field_goal_.reset();
  }
  // Yielding during navigation with the course in force at risk: look for a clear one to resume
  // on (resume_courses.hpp).
  if (proactive_ && assessment.risk && behavior_.state() == behavior::State::kAvoiding &&
      behavior_.task().kind == Task::Kind::kGoTo)
    choose_course(t, robot, ids,
                  std::all_of(assessment.tracks.begin(), assessment.tracks.end(),
                              [](const prediction::TrackConflict& c) { return c.clear; }));
  diagnostics_.detour = detour_;
  if (detour_) input.lane = std::pair(detour_->via, detour_->lane_end);
  diagnostics_.timings.avoidance = ms_since(stage);

  const behavior::State before = behavior_.state();
  const behavior::BehaviorDecision decision = behavior_.update(input);
  diagnostics_.state = decision.state;
  diagnostics_.target = decision.target;

  stage = Clock::now();
  const Command command =
      plan_motion(t, robot, decision, before == behavior::State::kAvoiding && decision.state != before, ids);
  diagnostics_.timings.planning = ms_since(stage);
  diagnostics_.command = command;
  diagnostics_.timings.total = ms_since(start);
  return command;
}

}  // namespace stepaside::pipeline
