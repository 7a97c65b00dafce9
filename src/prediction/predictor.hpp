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
#include <map>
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
  // A dropped track's filter is kept for reacquire_time after its last measurement, and a new
  // track whose first measurement lies within reacquire_gate of where that filter has the
  // person takes it over: the perception lost the person for a moment and found them again
  // under a new id. The velocity is then known at once rather than after about five frames, and
  // the conflict risk does not lapse in between (corridor_single, full perception, bench seed
  // 18: a person lost for 1.2 s at 13 m came back at rest, the risk cleared, the robot resumed
  // and yielded again 0.3 s later).
  double reacquire_time = 1.5;  ///< s
  double reacquire_gate = 1.0;  ///< m, the tracker's gate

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
    v("reacquire_time", reacquire_time,
      "a dropped track's filter is kept this long after its last measurement for a new track to take over, s");
    v("reacquire_gate", reacquire_gate,
      "a new track takes over a dropped one whose predicted position is within this of its first measurement, m");
  }
};

enum class UpdateStatus {
  kStarted,                ///< a new track began with this measurement
  kReacquired,             ///< a new track took over a recently dropped one's filter (reacquire_gate)
  kUpdated,                ///< fused into an existing track
  kRejectedNotFinite,      ///< time, position or covariance not finite
  kRejectedOutOfOrder,     ///< earlier than the track's last measurement
  kRejectedBadCovariance,  ///< covariance not symmetric positive definite
};
const char* to_string(UpdateStatus status);
inline bool accepted(UpdateStatus s) {
  return s == UpdateStatus::kStarted || s == UpdateStatus::kReacquired || s == UpdateStatus::kUpdated;
}

class Predictor {
 public:
  /// Throws std::invalid_argument for a config that cannot work (negative noise,
  /// velocity_deviation, heading_diffusion, reacquire_time or reacquire_gate, horizon_step <= 0).
  explicit Predictor(const PredictorConfig& config = {});

  /// Fuses a position measurement of a track (m, at time t), starting the track if it is new
  /// (from a recently dropped track's filter, if one has the person within reacquire_gate).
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
  /// Ends a track; false if it was unknown. Its filter is kept for reacquire_time (see
  /// PredictorConfig) but no longer answers for `id`.
  bool drop(TrackId id);
  std::size_t size() const { return tracks_.size(); }
  const PredictorConfig& config() const { return config_; }

 private:
  /// The track (nullptr if unknown); throws if t is not a valid query time for it.
  const ConstantVelocityEkf* checked(TrackId id, Time t) const;
  /// The person at t >= the track's time: the heading diffusion's mean, the filter's
  /// covariance plus (c (t - time) |v|)^2 on each axis.
  PositionPrediction person_at(const ConstantVelocityEkf& track, Time t) const;

  /// The dropped filter nearest `position` at t within reacquire_gate, taken out of lost_;
  /// forgets the ones older than reacquire_time first.
  std::optional<ConstantVelocityEkf> reacquire(Time t, const Eigen::Vector2d& position);

  PredictorConfig config_;
  Eigen::Matrix2d default_measurement_covariance_;
  std::unordered_map<TrackId, ConstantVelocityEkf> tracks_;
  std::map<TrackId, ConstantVelocityEkf> lost_;  ///< dropped, by their old id (ordered: an equal distance goes to the newest)
};

}  // namespace stepaside::prediction
