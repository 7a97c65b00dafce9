#include "prediction/predictor.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stepaside::prediction {

const char* to_string(UpdateStatus status) {
  switch (status) {
    case UpdateStatus::kStarted: return "started";
    case UpdateStatus::kReacquired: return "started from a recently dropped track";
    case UpdateStatus::kUpdated: return "updated";
    case UpdateStatus::kRejectedNotFinite: return "rejected: not finite";
    case UpdateStatus::kRejectedOutOfOrder: return "rejected: earlier than the track's last measurement";
    case UpdateStatus::kRejectedBadCovariance: return "rejected: covariance not symmetric positive definite";
  }
  return "unknown";
}

Predictor::Predictor(const PredictorConfig& config) : config_(config) {
  const ConstantVelocityConfig& m = config.motion;
  validate(m);
  if (!std::isfinite(config.velocity_deviation) || !(config.velocity_deviation >= 0.0))
    throw std::invalid_argument("prediction: velocity_deviation must be >= 0");
  if (!std::isfinite(config.heading_diffusion) || !(config.heading_diffusion >= 0.0))
    throw std::invalid_argument("prediction: heading_diffusion must be >= 0");
  if (!std::isfinite(config.horizon) || !(config.horizon >= 0.0) || !std::isfinite(config.horizon_step) ||
      !(config.horizon_step > 0.0))
    throw std::invalid_argument("prediction: horizon must be >= 0 and horizon_step > 0");
  if (!std::isfinite(config.reacquire_time) || !(config.reacquire_time >= 0.0) ||
      !std::isfinite(config.reacquire_gate) || !(config.reacquire_gate >= 0.0))
    throw std::invalid_argument("prediction: reacquire_time and reacquire_gate must be finite and >= 0");
  default_measurement_covariance_ = m.measurement_noise * m.measurement_noise * Eigen::Matrix2d::Identity();
}

UpdateStatus Predictor::update(TrackId id, Time t, const Eigen::Vector2d& position,
                               const std::optional<Eigen::Matrix2d>& covariance) {
  const Eigen::Matrix2d& R = covariance ? *covariance : default_measurement_covariance_;
  if (!std::isfinite(t) || !position.allFinite() || !R.allFinite()) return UpdateStatus::kRejectedNotFinite;
  // Symmetric to rounding, and a Cholesky factor exists.
  if (std::abs(R(0, 1) - R(1, 0)) > 1e-9 * (std::abs(R(0, 0)) + std::abs(R(1, 1))) ||
      R.llt().info() != Eigen::Success)
    return UpdateStatus::kRejectedBadCovariance;
  const auto it = tracks_.find(id);
  if (it == tracks_.end()) {
    if (std::optional<ConstantVelocityEkf> lost = reacquire(t, position)) {
      lost->update(t, position, R);
      tracks_.emplace(id, std::move(*lost));
      return UpdateStatus::kReacquired;
    }
    tracks_.emplace(id, ConstantVelocityEkf(config_.motion, t, position, R));
    return UpdateStatus::kStarted;
  }
  if (t < it->second.time()) return UpdateStatus::kRejectedOutOfOrder;
  it->second.update(t, position, R);
  return UpdateStatus::kUpdated;
}

const ConstantVelocityEkf* Predictor::find(TrackId id) const {
  const auto it = tracks_.find(id);
  return it == tracks_.end() ? nullptr : &it->second;
}

const ConstantVelocityEkf* Predictor::checked(TrackId id, Time t) const {
  const ConstantVelocityEkf* track = find(id);
  if (track != nullptr && (!std::isfinite(t) || t < track->time()))
    throw std::invalid_argument("prediction: query at t=" + std::to_string(t) + " s for track " +
                                std::to_string(id) + ", whose last measurement is at t=" +
                                std::to_string(track->time()) + " s");
  return track;
}

std::optional<PositionPrediction> Predictor::predict(TrackId id, Time t) const {
  const ConstantVelocityEkf* track = checked(id, t);
  if (track == nullptr) return std::nullopt;
  return person_at(*track, t);
}

PositionPrediction Predictor::person_at(const ConstantVelocityEkf& track, Time t) const {
  PositionPrediction p = track.predict(t);
  const double h = t - track.time();
  // E[cos] of a heading that diffused for s seconds is exp(-D s / 2); its integral over the
  // horizon is the mean's travel time. expm1 keeps it exact as D h goes to 0.
  const double k = 0.5 * config_.heading_diffusion;
  const double travel = k * h > 1e-12 ? -std::expm1(-k * h) / k : h;
  p.mean = track.position() + travel * track.velocity();
  const double sigma = config_.velocity_deviation * h * track.velocity().norm();
  p.covariance.diagonal().array() += sigma * sigma;
  return p;
}

std::vector<PositionPrediction> Predictor::predict_horizon(TrackId id, Time t_now) const {
  std::vector<PositionPrediction> samples;
  const ConstantVelocityEkf* track = checked(id, t_now);
  if (track == nullptr) return samples;
  const long n = std::lround(config_.horizon / config_.horizon_step);
  samples.reserve(static_cast<std::size_t>(n));
  for (long k = 1; k <= n; ++k)
    samples.push_back(person_at(*track, t_now + static_cast<double>(k) * config_.horizon_step));
  return samples;
}

std::optional<ConstantVelocityEkf> Predictor::reacquire(Time t, const Eigen::Vector2d& position) {
  std::erase_if(lost_, [&](const auto& lost) { return t - lost.second.time() > config_.reacquire_time; });
  auto best = lost_.end();
  double best_distance = config_.reacquire_gate;
  for (auto it = lost_.begin(); it != lost_.end(); ++it) {
    if (t < it->second.time()) continue;
    const double distance = (it->second.predict(t).mean - position).norm();
    if (distance <= best_distance) {
      best_distance = distance;
      best = it;
    }
  }
  if (best == lost_.end()) return std::nullopt;
  ConstantVelocityEkf filter = std::move(best->second);
  lost_.erase(best);
  return filter;
}

bool Predictor::drop(TrackId id) {
  const auto it = tracks_.find(id);
  if (it == tracks_.end()) return false;
  lost_.insert_or_assign(id, std::move(it->second));
  tracks_.erase(it);
  return true;
}

}  // namespace stepaside::prediction
