#include "planning/timed_elastic_band.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "planning/escape_velocity.hpp"
#include "planning/homotopy_detours.hpp"
#include "planning/teb_obstacle_term.hpp"

namespace stepaside::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool finite(const Pose2& p) { return p.t.allFinite() && std::isfinite(p.yaw); }
bool finite(const Command& c) { return std::isfinite(c.vx) && std::isfinite(c.vy) && std::isfinite(c.wz); }

const TebConfig& validated(const TebConfig& c) {
  if (!(c.escape_horizon >= 0.0 && c.escape_horizon <= 10.0))
    throw std::invalid_argument("TebConfig.escape_horizon: must be within [0, 10] s");
  if (c.escape_directions < 1 || c.escape_directions > 360)
    throw std::invalid_argument("TebConfig.escape_directions: must be within [1, 360]");
  if (!(c.control_period > 0.0)) throw std::invalid_argument("TebConfig.control_period: must be positive");
  if (!(c.command_lead >= 0.0 && c.command_lead <= 2.0))
    throw std::invalid_argument("TebConfig.command_lead: must be within [0, 2] s");
  if (!(c.footprint_length > 0.0 && c.footprint_length < 10.0 && c.footprint_width > 0.0 && c.footprint_width < 10.0))
    throw std::invalid_argument("TebConfig.footprint_length, footprint_width: must be within (0, 10) m");
  if (c.footprint_circles < 1 || c.footprint_circles > 16)
    throw std::invalid_argument("TebConfig.footprint_circles: must be within [1, 16]");
  return c;
}

// Moves `from` toward `to` by at most `step`.
double approach(double from, double to, double step) { return std::clamp(to, from - step, from + step); }

// The part of the path ahead of the robot: from the point nearest to it on. The part behind
// would pull the band back.
std::vector<Eigen::Vector2d> remaining_path(std::span<const Eigen::Vector2d> path, const Eigen::Vector2d& robot) {
  if (path.size() < 2) return {};
  size_t segment = 0;
  Eigen::Vector2d foot = path.front();
  double nearest = kInf;
  for (size_t k = 1; k < path.size(); ++k) {
    const Eigen::Vector2d d = path[k] - path[k - 1];
    const double l2 = d.squaredNorm();
    const double f = l2 > 0.0 ? std::clamp((robot - path[k - 1]).dot(d) / l2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d p = path[k - 1] + f * d;
    if ((p - robot).norm() < nearest) {
      nearest = (p - robot).norm();
      segment = k;
      foot = p;
    }
  }
  std::vector<Eigen::Vector2d> ahead{foot};
  ahead.insert(ahead.end(), path.begin() + static_cast<long>(segment), path.end());
  return ahead;
}

// Via-points every `separation` metres along the path, none within half a separation of its
// end (the goal is the band's fixed last pose).
std::vector<Eigen::Vector2d> via_points(std::span<const Eigen::Vector2d> path, double separation) {
  std::vector<Eigen::Vector2d> points;
  if (path.size() < 2 || !(separation > 0.0)) return points;
  double total = 0.0;
  for (size_t k = 1; k < path.size(); ++k) total += (path[k] - path[k - 1]).norm();
  double next = separation, along = 0.0;
  for (size_t k = 1; k < path.size(); ++k) {
    const Eigen::Vector2d d = path[k] - path[k - 1];
    const double length = d.norm();
    while (length > 0.0 && next <= along + length && next <= total - 0.5 * separation) {
      points.push_back(path[k - 1] + d * ((next - along) / length));
      next += separation;
    }
    along += length;
  }
  return points;
}

}  // namespace

struct TimedElasticBand::Approach {
  double margin = kInf;  ///< smallest clearance margin along the band, m
  int index = 0;         ///< at this pose
  Eigen::Vector2d obstacle = Eigen::Vector2d::Zero();  ///< the nearest obstacle point or person there
  Time t = 0.0;          ///< time stamp of that pose
};

std::string_view to_string(TebResult::Status status) {
  switch (status) {
    case TebResult::Status::kOk: return "ok";
    case TebResult::Status::kGoalReached: return "goal reached";
    case TebResult::Status::kInvalidInput: return "invalid input";
    case TebResult::Status::kTimeWentBackwards: return "time went backwards";
    case TebResult::Status::kNoFeasibleBand: return "no feasible band";
    case TebResult::Status::kEscaping: return "escaping";
  }
  return "unknown";
}

TimedElasticBand::TimedElasticBand(const TebConfig& config)
    : config_(validated(config)),
      model_(kinematics_of(config.kinematics)),
      footprint_(teb::footprint_of(config)) {}

double TimedElasticBand::margin(const Eigen::Vector2d& p, Time t, const TebScene& scene) const {
  double m = kInf;
  // Without a heading, the worst footprint circle: its centre is within the footprint's reach of p.
  if (scene.field)
    m = teb::sample_field(*scene.field, p).distance - footprint_.reach() - footprint_.radius - config_.min_obstacle_dist;
  for (const PredictedPerson& person : scene.people) {
    if (!predicted_until(person, t, config_.person_prediction_extension)) continue;
    const perception::PositionPrediction at = predicted_at(person, t);
    const Eigen::Vector2d d = p - at.mean;
    const double n2 = std::max(d.squaredNorm(), 1e-12);
    const double spread = std::sqrt(std::max(0.0, d.dot(at.covariance * d) / n2));
    m = std::min(m, std::sqrt(n2) - config_.person_uncertainty_sigmas * spread - config_.min_person_dist);
  }
  return m;
}

TimedElasticBand::Approach TimedElasticBand::closest_approach(const TebBand& band, const TebScene& scene) const {
  Approach a;
  for (int i = 1; i + 1 < band.size(); ++i) {
    const Eigen::Vector2d p = band.pose(i).t;
    const Time t = scene.now + band.time_of(i);
    if (scene.field) {
      for (const Eigen::Vector2d& c : footprint_.centres(band.pose_vector(i))) {
        const teb::FieldSample s = teb::sample_field(*scene.field, c);
        const double m = s.distance - footprint_.radius - config_.min_obstacle_dist;
        if (m < a.margin) {
          const double g = s.gradient.norm();
          a = {m, i, g > 1e-9 ? Eigen::Vector2d(c - s.gradient / g * s.distance) : c, t};
        }
      }
    }
    for (const PredictedPerson& person : scene.people) {
      if (!predicted_until(person, t, config_.person_prediction_extension)) continue;
      const perception::PositionPrediction at = predicted_at(person, t);
      const double m = (p - at.mean).norm() - config_.min_person_dist;
      if (m < a.margin) a = {m, i, at.mean, t};
    }
  }
  return a;
}

bool TimedElasticBand::feasible(const TebBand& band, const TebScene& scene) const {
  const int last = std::min(band.size() - 1, config_.feasibility_check_no_poses);
  // A robot that already stands closer to a wall than feasibility_min_obstacle_dist (the base
  // overshot its command, or a person pushed it there) may leave on any band that comes no
  // closer: held to the floor it would stand by the wall for good.
  const double floor =
      scene.field ? std::min(config_.feasibility_min_obstacle_dist,
                             teb::footprint_distance(*scene.field, band.pose_vector(0), footprint_) - 1e-3)
                  : 0.0;
  const auto clear = [&](const Eigen::Vector3d& pose, Time t) {
    if (!pose.allFinite()) return false;
    if (scene.field && teb::footprint_distance(*scene.field, pose, footprint_) < floor) return false;
    for (const PredictedPerson& person : scene.people)
      if (predicted_until(person, t, config_.person_prediction_extension) &&
          (pose.head<2>() - predicted_at(person, t).mean).norm() < config_.feasibility_min_person_dist)
        return false;
    return true;
  };
  // The first pose is the robot itself: it is where it is. Midpoints (at the mean heading) catch
  // a segment that jumps a thin wall between two clear poses.
  double t = scene.now;
  for (int i = 1; i <= last; ++i) {
    const double dt = band.time_step(i - 1);
    const Eigen::Vector3d a = band.pose_vector(i - 1), b = band.pose_vector(i);
    const Eigen::Vector3d mid(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()),
                              a.z() + 0.5 * std::remainder(b.z() - a.z(), 2.0 * M_PI));
    if (!clear(mid, t + 0.5 * dt)) return false;
    t += dt;
    if (!clear(b, t)) return false;
  }
  return true;
}

double TimedElasticBand::selection_cost(const TebBand& band, const TebScene& scene) const {
  double violation = 0.0;
  for (int i = 1; i + 1 < band.size(); ++i) {
    const double m = margin(band.pose(i).t, scene.now + band.time_of(i), scene);
    if (m < 0.0) violation += m * m;
  }
  return band.total_time() + config_.selection_obst_cost_scale * violation;
}

Command TimedElasticBand::braking(const Command& previous) const {
  const double h = config_.control_period;
  return {approach(previous.vx, 0.0, config_.acc_lim_x * h), approach(previous.vy, 0.0, config_.acc_lim_y * h),
          approach(previous.wz, 0.0, config_.acc_lim_theta * h)};
}

// Per axis: the last command while the base speeds up toward it (same sign, larger), else the
// measured velocity (TebConfig::start_from_command).
Command TimedElasticBand::band_start_velocity(const Command& measured) const {
  if (!config_.start_from_command || !last_command_) return measured;
  const auto axis = [](double command, double velocity) {
    return command * velocity >= 0.0 && std::abs(command) > std::abs(velocity) ? command : velocity;
  };
  return {axis(last_command_->vx, measured.vx), axis(last_command_->vy, measured.vy),
          axis(last_command_->wz, measured.wz)};
}

Command TimedElasticBand::command_from(const TebBand& band, const Command& previous) const {
  const TebConfig& c = config_;
  const double h = c.control_period;
  const Command v = band.velocity_at(0.5 * h + c.command_lead);
  const bool omni = model_ == teb::Kinematics::kOmnidirectional;
  Command cmd{std::clamp(v.vx, -c.max_vel_x_backwards, c.max_vel_x),
              omni ? std::clamp(v.vy, -c.max_vel_y, c.max_vel_y) : 0.0,
              std::clamp(v.wz, -c.max_vel_theta, c.max_vel_theta)};
  // The band's start term keeps this within the limits softly; a hard clip makes sure.
  cmd.vx = approach(previous.vx, cmd.vx, c.acc_lim_x * h);
  cmd.vy = approach(omni ? previous.vy : 0.0, cmd.vy, c.acc_lim_y * h);
  cmd.wz = approach(previous.wz, cmd.wz, c.acc_lim_theta * h);
  return cmd;
}

TebResult TimedElasticBand::plan(const TebRequest& request) {
  TebResult result;
  const auto fallback = [&](TebResult::Status status, std::string message) {
    band_.reset();
    result.status = status;
    result.message = std::move(message);
    const Command previous = last_command_.value_or(request.velocity);
    result.command = finite(previous) ? braking(previous) : Command{};
    last_command_ = result.command;
    return result;
  };
  if (!std::isfinite(request.now) || !finite(request.start) || !finite(request.goal) || !finite(request.velocity))
    return fallback(TebResult::Status::kInvalidInput, "non-finite time, start, goal or velocity");
  for (const Eigen::Vector2d& p : request.path)
    if (!p.allFinite()) return fallback(TebResult::Status::kInvalidInput, "non-finite point on the path");
  if (last_now_ && request.now < *last_now_) {
    last_now_ = request.now;
    return fallback(TebResult::Status::kTimeWentBackwards, "time went backwards: the warm start is dropped");
  }
  last_now_ = request.now;
  if ((request.start.t - request.goal.t).norm() < config_.xy_goal_tolerance &&
      std::abs(wrap_angle(request.start.yaw - request.goal.yaw)) < config_.yaw_goal_tolerance)
    return fallback(TebResult::Status::kGoalReached, "goal reached");

  std::vector<PredictedPerson> people;
  people.reserve(request.people.size());
  for (const PredictedPerson& person : request.people) {
    if (usable(person)) people.push_back(person);
    else ++result.skipped_people;
  }
  const std::vector<Eigen::Vector2d> ahead = remaining_path(request.path, request.start.t);
  const std::vector<Eigen::Vector2d> via = via_points(ahead, config_.viapoint_separation);
  const TebScene scene{request.now, request.field, people, via};
  const std::span<const Eigen::Vector2d> interior =
      ahead.size() >= 2 ? std::span<const Eigen::Vector2d>(ahead).subspan(1, ahead.size() - 2)
                        : std::span<const Eigen::Vector2d>{};

  // 1-2. The current band, warm-started unless the goal jumped.
  // A warm start that is already worse than a fresh band is no warm start: among people a band
  // that waited for someone keeps its knots (back-and-forth poses the acceleration bounds hold in
  // place) long after they are gone (TEB drops detouring candidates against fresh ones the same
  // way, max_ratio_detours_duration_best_duration).
  const Command start_velocity = band_start_velocity(request.velocity);
  TebBand fresh(config_, model_);
  fresh.initialise(request.start, start_velocity, request.goal, interior);
  bool warm = band_ && band_->size() >= 2 &&
              (band_->pose(band_->size() - 1).t - request.goal.t).norm() <= config_.force_reinit_new_goal_dist;
  TebBand current = warm ? *band_ : fresh;
  if (warm) {
    current.prune(request.start, request.goal);
    if (selection_cost(fresh, scene) < config_.selection_cost_hysteresis * selection_cost(current, scene)) {
      current = std::move(fresh);
      warm = false;
      result.reinitialised = true;
    }
  }
  std::vector<TebBand> bands;  // the usable ones, the current band first if it is one
  const bool current_solved = current.optimise(start_velocity, scene);
  if (current_solved) bands.push_back(current);
  result.candidates = 1;

  // 3. Bands around the other side of whatever the current band comes closest to.
  const Approach near = closest_approach(current, scene);
  if (near.margin < config_.homotopy_trigger_margin) {
    std::vector<Eigen::Vector2d> polyline;
    for (int i = 0; i < current.size(); ++i) polyline.push_back(current.pose(i).t);
    std::vector<double> windings{winding_angle(polyline, near.obstacle)};
    // The stretch of the band in conflict is replaced by the detour point.
    int first = near.index, last = near.index;
    while (first > 1 && margin(polyline[first - 1], request.now + current.time_of(first - 1), scene) <
                            config_.homotopy_trigger_margin)
      --first;
    while (last + 2 < current.size() && margin(polyline[last + 1], request.now + current.time_of(last + 1), scene) <
                                            config_.homotopy_trigger_margin)
      ++last;
    const Eigen::Vector2d along = polyline[std::min<size_t>(last + 1, polyline.size() - 1)] - polyline[first - 1];
    const Eigen::Vector2d way = along.norm() > 1e-6 ? along.normalized() : Eigen::Vector2d(1.0, 0.0);
    const Eigen::Vector2d normal(-way.y(), way.x());
    const auto clearance = [&](const Eigen::Vector2d& p) { return margin(p, near.t, scene); };
    for (const double side : {1.0, -1.0}) {
      const std::optional<Eigen::Vector2d> detour =
          detour_point(clearance, polyline[near.index], side * normal, config_.homotopy_detour_margin,
                       config_.homotopy_max_offset, 0.5 * config_.penalty_epsilon + 0.025);
      if (!detour) continue;
      std::vector<Eigen::Vector2d> corners(polyline.begin() + 1, polyline.begin() + first);
      corners.push_back(*detour);
      corners.insert(corners.end(), polyline.begin() + last + 1, polyline.end() - 1);
      std::vector<Eigen::Vector2d> route{request.start.t};
      route.insert(route.end(), corners.begin(), corners.end());
      route.push_back(request.goal.t);
      const double w = winding_angle(route, near.obstacle);
      if (!std::all_of(windings.begin(), windings.end(), [&](double o) { return distinct_class(w, o); })) continue;
      windings.push_back(w);
      TebBand band(config_, model_);
      band.initialise(request.start, start_velocity, request.goal, corners);
      ++result.candidates;
      if (band.optimise(start_velocity, scene)) bands.push_back(std::move(band));
    }
  }

  // 4. The cheapest feasible band; the current one stays unless clearly beaten.
  int best = -1;
  double best_cost = kInf, current_cost = kInf;
  for (size_t k = 0; k < bands.size(); ++k) {
    if (!feasible(bands[k], scene)) continue;
    const double cost = selection_cost(bands[k], scene);
    if (k == 0 && current_solved && warm) current_cost = cost;
    if (cost < best_cost) {
      best_cost = cost;
      best = static_cast<int>(k);
    }
  }
  if (best < 0) {
    const Command previous = last_command_.value_or(request.velocity);
    fallback(TebResult::Status::kNoFeasibleBand, "no feasible band: braking to a stop");
    const Escape escape = escape_velocity({request.now, request.start, previous, request.field, people}, config_, model_);
    if (!escape.escaping) return result;
    result.status = TebResult::Status::kEscaping;
    result.message = fmt::format("no feasible band: escaping, the nearest person {:.2f} m away instead of {:.2f} m",
                                 escape.clearance, escape.braking_clearance);
    result.command = escape.command;
    last_command_ = result.command;
    return result;
  }
  if (best > 0 && current_cost < kInf && best_cost >= config_.selection_cost_hysteresis * current_cost) best = 0;
  band_ = std::move(bands[static_cast<size_t>(best)]);
  result.stalled = band_->stalled();
  result.status = TebResult::Status::kOk;
  result.command = command_from(*band_, last_command_.value_or(request.velocity));
  last_command_ = result.command;
  return result;
}

}  // namespace stepaside::planning
