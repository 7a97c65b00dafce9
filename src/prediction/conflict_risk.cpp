#include "prediction/conflict_risk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace stepaside::prediction {

const char* to_string(ConflictStatus status) {
  switch (status) {
    case ConflictStatus::kEvaluated: return "evaluated";
    case ConflictStatus::kRejectedNotFinite: return "rejected: time or robot pose not finite";
    case ConflictStatus::kRejectedTimeBackwards: return "rejected: earlier than the last evaluation";
    case ConflictStatus::kRejectedNoRobotPose: return "rejected: no robot pose";
    case ConflictStatus::kRejectedRobotOutOfOrder: return "rejected: robot poses not in time order";
  }
  return "unknown";
}

Eigen::Vector2d robot_position_at(std::span<const StampedPose> robot_future, Time t) {
  const auto after = std::upper_bound(robot_future.begin(), robot_future.end(), t,
                                      [](Time value, const StampedPose& p) { return value < p.t; });
  if (after == robot_future.begin()) return robot_future.front().pose.t.head<2>();
  if (after == robot_future.end()) return robot_future.back().pose.t.head<2>();
  const StampedPose& a = *(after - 1);
  const StampedPose& b = *after;
  const double s = (t - a.t) / (b.t - a.t);  // b.t > t >= a.t, so no division by zero
  return (a.pose.t + s * (b.pose.t - a.pose.t)).head<2>();
}

namespace {

// Distance of the robot to the person's k-sigma ellipse along the line between them (the
// supporting-line bound of the header comment), at least 0.
double uncertain_distance(const Eigen::Vector2d& e, const Eigen::Matrix2d& covariance, double k) {
  const double d = e.norm();
  if (d < 1e-9) return 0.0;
  const Eigen::Vector2d u = e / d;
  return std::max(0.0, d - k * std::sqrt(std::max(0.0, u.dot(covariance * u))));
}

}  // namespace

ConflictRisk::ConflictRisk(const ConflictRiskConfig& c) : config_(c) {
  const auto non_negative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!non_negative(c.max_velocity_sigma) || !non_negative(c.safety_radius) || !non_negative(c.uncertainty_sigmas) ||
      !non_negative(c.clear_uncertainty_sigmas) || !non_negative(c.uncertainty_horizon) ||
      !non_negative(c.rise_time) || !non_negative(c.clear_time) || !non_negative(c.clear_margin) ||
      !non_negative(c.unknown_motion_reach))
    throw std::invalid_argument(
        "conflict risk: max_velocity_sigma, safety_radius, uncertainty_sigmas, clear_uncertainty_sigmas, "
        "uncertainty_horizon, rise_time, clear_time, clear_margin and unknown_motion_reach must be finite and >= 0");
}

bool ConflictRisk::risk() const {
  return held_ || std::any_of(state_.begin(), state_.end(), [](const auto& entry) { return entry.second.risk; });
}

bool ConflictRisk::step(Hysteresis& h, Time t, bool conflict, bool clear) const {
  // The condition that would flip the flag: conflict while clear, clear while at risk.
  const bool flipping = h.risk ? clear : conflict;
  if (!flipping) {
    h.counting = false;
    return h.risk;
  }
  if (!h.counting) {
    h.counting = true;
    h.since = t;
  }
  if (t - h.since >= (h.risk ? config_.clear_time : config_.rise_time) - 1e-9) {
    h.risk = !h.risk;
    h.counting = false;
  }
  return h.risk;
}

std::optional<TrackConflict> ConflictRisk::assess(Time t_now, const Predictor& predictor, TrackId id,
                                                 std::span<const StampedPose> robot_future) const {
  const ConstantVelocityEkf* filter = predictor.find(id);
  if (filter == nullptr) return std::nullopt;
  // A measurement stamped after t_now (clocks a frame apart) is predicted from, not behind.
  const Time t0 = std::max(t_now, filter->time());
  TrackConflict c;
  c.id = id;
  const Eigen::Matrix2d Pvv = filter->covariance().bottomRightCorner<2, 2>();
  // Largest eigenvalue of the symmetric 2x2 velocity covariance, in closed form.
  const double mid = 0.5 * (Pvv(0, 0) + Pvv(1, 1));
  const double half_gap = std::hypot(0.5 * (Pvv(0, 0) - Pvv(1, 1)), Pvv(0, 1));
  c.horizon_trusted = std::sqrt(mid + half_gap) <= config_.max_velocity_sigma;
  std::vector<PositionPrediction> samples{*predictor.predict(id, t0)};
  if (c.horizon_trusted) {
    const std::vector<PositionPrediction> horizon = predictor.predict_horizon(id, t0);
    samples.insert(samples.end(), horizon.begin(), horizon.end());
  }

  c.min_distance = std::numeric_limits<double>::infinity();
  c.min_distance_with_uncertainty = std::numeric_limits<double>::infinity();
  c.min_distance_for_clearing = std::numeric_limits<double>::infinity();
  // The rise takes the spread no further than uncertainty_horizon ahead; beyond, it stays at
  // its value there (the last sample within it).
  const Time spread_end = t0 + config_.uncertainty_horizon + 1e-9;
  Eigen::Matrix2d spread_at_end = samples[0].covariance;
  for (const PositionPrediction& p : samples)
    if (p.t <= spread_end) spread_at_end = p.covariance;
  const auto consider = [&](Time t, const Eigen::Vector2d& e, const Eigen::Matrix2d& covariance) {
    c.min_distance = std::min(c.min_distance, e.norm());
    const double du = uncertain_distance(e, t <= spread_end ? covariance : spread_at_end, config_.uncertainty_sigmas);
    if (du < c.min_distance_with_uncertainty) {
      c.min_distance_with_uncertainty = du;
      c.time_of_closest_approach = t;
    }
    c.min_distance_for_clearing =
        std::min(c.min_distance_for_clearing, uncertain_distance(e, covariance, config_.clear_uncertainty_sigmas));
  };
  Eigen::Vector2d e_prev = samples[0].mean - robot_position_at(robot_future, samples[0].t);
  c.current_distance = e_prev.norm();
  consider(samples[0].t, e_prev, samples[0].covariance);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const PositionPrediction& a = samples[i - 1];
    const PositionPrediction& b = samples[i];
    const Eigen::Vector2d e = b.mean - robot_position_at(robot_future, b.t);
    // Both move linearly over the interval: the relative vector is e_prev + s (e - e_prev).
    const Eigen::Vector2d de = e - e_prev;
    const double dd = de.squaredNorm();
    if (dd > 1e-12) {
      const double s = -e_prev.dot(de) / dd;
      if (s > 0.0 && s < 1.0)
        consider(a.t + s * (b.t - a.t), e_prev + s * de, (1.0 - s) * a.covariance + s * b.covariance);
    }
    consider(b.t, e, b.covariance);
    e_prev = e;
  }
  c.in_safety_zone = c.current_distance < config_.safety_radius;
  c.predicted_conflict = c.min_distance_with_uncertainty < config_.safety_radius;
  // The minimum includes the present, so a clear prediction also means the person has left the
  // safety zone (by clear_margin and the ellipse): a person standing close keeps the flag up.
  c.clear = c.min_distance_for_clearing > config_.safety_radius + config_.clear_margin;
  return c;
}

ConflictStatus ConflictRisk::check_input(Time t_now, std::span<const StampedPose> robot_future) {
  if (!std::isfinite(t_now)) return ConflictStatus::kRejectedNotFinite;
  if (robot_future.empty()) return ConflictStatus::kRejectedNoRobotPose;
  for (std::size_t i = 0; i < robot_future.size(); ++i) {
    if (!std::isfinite(robot_future[i].t) || !robot_future[i].pose.t.allFinite())
      return ConflictStatus::kRejectedNotFinite;
    if (i > 0 && robot_future[i].t < robot_future[i - 1].t) return ConflictStatus::kRejectedRobotOutOfOrder;
  }
  return ConflictStatus::kEvaluated;
}

double ConflictRisk::clearance(Time t_now, const Predictor& predictor, std::span<const TrackId> tracks,
                               std::span<const StampedPose> robot_future) const {
  if (check_input(t_now, robot_future) != ConflictStatus::kEvaluated) return 0.0;
  double least = std::numeric_limits<double>::infinity();
  for (const TrackId id : tracks)
    if (const std::optional<TrackConflict> c = assess(t_now, predictor, id, robot_future))
      least = std::min(least, c->min_distance_for_clearing);
  return least;
}

ConflictAssessment ConflictRisk::update(Time t_now, const Predictor& predictor, std::span<const TrackId> tracks,
                                        std::span<const StampedPose> robot_future) {
  ConflictAssessment out;
  out.t = t_now;
  const auto reject = [&](ConflictStatus status) {
    out.status = status;
    out.risk = risk();
    return out;
  };
  if (const ConflictStatus status = check_input(t_now, robot_future); status != ConflictStatus::kEvaluated)
    return reject(status);
  if (has_last_t_ && t_now < last_t_) return reject(ConflictStatus::kRejectedTimeBackwards);
  last_t_ = t_now;
  has_last_t_ = true;

  const bool was_risk = risk();
  std::unordered_map<TrackId, Hysteresis> next_state;
  for (const TrackId id : tracks) {
    std::optional<TrackConflict> c = assess(t_now, predictor, id, robot_future);
    if (!c) {
      ++out.unknown_tracks;
      continue;
    }
    const auto it = state_.find(id);
    Hysteresis h = it == state_.end() ? Hysteresis{} : it->second;
    c->risk = step(h, t_now, c->predicted_conflict, c->clear);
    next_state[id] = h;
    out.risk = out.risk || c->risk;
    out.tracks.push_back(*c);
  }
  // A track at risk that is no longer listed (perception lost it for a few frames, or it left
  // the view) says nothing about the person having gone: its flag clears as if its prediction
  // were clear, after clear_time. Dropped at once, a detection gap ended the avoidance, and the
  // person, found again under a new id, started a second one.
  for (auto& [id, h] : state_) {
    if (next_state.count(id) || !h.risk) continue;
    if (step(h, t_now, false, true)) {
      next_state[id] = h;
      out.risk = true;
    }
  }
  state_ = std::move(next_state);
  const double reach = config_.safety_radius + config_.unknown_motion_reach;
  // A raised risk does not clear while someone near has no known velocity yet (they may be
  // walking at the robot), nor while a conflict is rising (rise_time): the risk would come down
  // for the frames between a newcomer's velocity becoming known and their own flag rising.
  out.held = was_risk && !out.risk && std::any_of(out.tracks.begin(), out.tracks.end(), [&](const TrackConflict& c) {
               return c.predicted_conflict || (!c.horizon_trusted && c.current_distance < reach);
             });
  held_ = out.held;
  out.risk = out.risk || out.held;
  return out;
}

}  // namespace stepaside::prediction
