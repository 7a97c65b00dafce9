#pragma once
// Predicts where each tracked person goes: one ConstantVelocityEkf per track, fed by the
// perception tracker (or by the simulator's ground truth), queried by the conflict-risk test
// and the local costmap for a position and its uncertainty at any future time.
//
// Bad input never throws from update(): a measurement that is not finite, comes earlier than
// the track's last one, or has a covariance that is not symmetric positive definite is
// rejected (the track is unchanged) and the returned status says why, so one bad detection
// does not stop the pipeline. Queries with a time before the track's last measurement are a
// caller's bug and throw std::invalid_argument (the filter does not smooth backwards).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/time.hpp"
#include "perception/constant_velocity_ekf.hpp"

namespace stepaside::prediction {

// The filter is the perception tracker's (the paper's "lightweight EKF"); the Predictor keeps
// one per track and speaks its types.
using perception::ConstantVelocityConfig;
using perception::ConstantVelocityEkf;
using perception::PositionPrediction;

using TrackId = std::int64_t;

struct PredictorConfig {
  ConstantVelocityConfig motion;
  // A prediction h seconds ahead adds (c h |v|)^2 I to the filter's covariance, v the
  // estimated velocity: the person keeps a velocity that differs from today's by a relative
  // deviation of standard deviation c for the whole horizon (a turn or a change of pace that
  // lasts, which the white-noise acceleration's t^3 growth averages away). Fitted by maximum
  // likelihood on Hotel with its calibrated noise, checked on ETH and Zara01
  // (docs/prediction.md). It is in units of the speed, so it holds whatever the frame period.
  double velocity_deviation = 0.04;  ///< c, dimensionless
  // The mean is a constant-velocity walker whose heading wanders as a random walk of this
  // diffusion D: its expected velocity h s ahead is v exp(-D h / 2), so the mean travels
  // v (1 - exp(-D h / 2)) / (D / 2) instead of v h. People on ETH, Hotel and Zara01 turn, so
  // their net displacement falls short of the straight line; fitted on Hotel's future steps,
  // checked on ETH and Zara01 (docs/prediction.md). 0 is the plain constant-velocity mean.
  double heading_diffusion = 0.0075;  ///< D, rad^2/s
  double horizon = 3.0;        ///< s
  double horizon_step = 0.1;   ///< s, one LiDAR frame

  template <class V>
  void visit(V& v) {
    v("motion", motion, "the per-person constant-velocity EKF");
    v("velocity_deviation", velocity_deviation,
      "standard deviation of a lasting change of velocity over the horizon, relative to the speed "
      "(covariance + (c h |v|)^2 at h s ahead)");
    v("heading_diffusion", heading_diffusion,
      "diffusion of a walker's heading, which shortens the mean's travel to v (1 - exp(-D h/2)) / (D/2) "
      "at h s ahead, rad^2/s (0: straight constant velocity)");
    v("horizon", horizon, "how far ahead predict_horizon() looks, s");
    v("horizon_step", horizon_step, "time between the samples of predict_horizon(), s");
  }
};

enum class UpdateStatus {
  kStarted,                ///< a new track began with this measurement
  kUpdated,                ///< fused into an existing track
  kRejectedNotFinite,      ///< time, position or covariance not finite
  kRejectedOutOfOrder,     ///< earlier than the track's last measurement
  kRejectedBadCovariance,  ///< covariance not symmetric positive definite
};
const char* to_string(UpdateStatus status);
inline bool accepted(UpdateStatus s) { return s == UpdateStatus::kStarted || s == UpdateStatus::kUpdated; }

class Predictor {
 public:
  /// Throws std::invalid_argument for a config that cannot work (negative noise,
  /// velocity_deviation or heading_diffusion, horizon_step <= 0).
  explicit Predictor(const PredictorConfig& config = {});

  /// Fuses a position measurement of a track (m, at time t), starting the track if it is new.
  /// Without a covariance the configured measurement noise is used. Two measurements at the
  /// same time are both fused (two detections of one person in one frame).
  UpdateStatus update(TrackId id, Time t, const Eigen::Vector2d& position,
                      const std::optional<Eigen::Matrix2d>& covariance = std::nullopt);

  /// Position and covariance of a track at t: the filter's state carried forward with the
  /// heading diffusion's shortened travel (PredictorConfig::heading_diffusion) and the
  /// filter's covariance plus the lasting velocity deviation
  /// (PredictorConfig::velocity_deviation); nullopt for an unknown track.
  std::optional<PositionPrediction> predict(TrackId id, Time t) const;
  /// Samples at t_now + k * horizon_step for k = 1 .. round(horizon / horizon_step); empty for
  /// an unknown track.
  std::vector<PositionPrediction> predict_horizon(TrackId id, Time t_now) const;

  /// The track's filter (its state and covariance at its last measurement), or nullptr. Its
  /// own predict() is straight constant velocity without the velocity deviation: use
  /// Predictor::predict.
  const ConstantVelocityEkf* find(TrackId id) const;
  /// Forgets a track; false if it was unknown.
  bool drop(TrackId id);
  std::size_t size() const { return tracks_.size(); }
  const PredictorConfig& config() const { return config_; }

 private:
  /// The track (nullptr if unknown); throws if t is not a valid query time for it.
  const ConstantVelocityEkf* checked(TrackId id, Time t) const;
  /// The person at t >= the track's time: the heading diffusion's mean, the filter's
  /// covariance plus (c (t - time) |v|)^2 on each axis.
  PositionPrediction person_at(const ConstantVelocityEkf& track, Time t) const;

  PredictorConfig config_;
  Eigen::Matrix2d default_measurement_covariance_;
  std::unordered_map<TrackId, ConstantVelocityEkf> tracks_;
};

}  // namespace stepaside::prediction
