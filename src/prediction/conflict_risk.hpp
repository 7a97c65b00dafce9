#pragma once
// Conflict risk (paper section IV-B, "upon detecting a potential conflict"; section IV-C, "once
// the dynamic obstacle leaves the predefined safe zone"): for each tracked person, how close the
// prediction comes to the robot within the horizon, when, and whether that is a risk.
//
// The robot's future is a time-stamped sequence of poses: one pose when it is idle (held for the
// whole horizon), or its planned path with timing when it navigates (linear between samples,
// held after the last). Each track is predicted by the Predictor at its horizon samples; between
// two samples person and robot move linearly, so the closest approach of the means is found
// exactly per interval, not only at the samples.
//
// The distance "with the prediction's uncertainty" is the centre distance minus k standard
// deviations of the prediction towards the robot, k sqrt(u^T Sigma u) with u the unit vector
// from robot to person: the distance from the robot to the supporting line of the person's
// k-sigma ellipse, which the person crosses toward the robot with probability 1 - Phi(k). A
// conflict is predicted at k = 1.645 (5%); clearing measures at the 95% ellipse's k = 2.447
// (0.7%), so a flag, once up, comes down only when even that bound has left the safe zone.
// The rise takes the spread of at most uncertainty_horizon ahead (the time the robot needs to
// step aside): a deviation later than that the robot sees as it starts and answers then.
// Clearing commits the robot to resuming, and takes the spread over the whole horizon.
//
// The risk flag of a track rises once the uncertain distance has stayed under the safety radius
// for rise_time, and clears once the clearing's (at the 95% ellipse) has stayed over
// safety_radius + clear_margin for clear_time,
// so the robot does not flip between avoiding and resuming as the prediction wobbles. The
// minimum starts at the present, so clearing also requires the person to have left the safety
// zone: someone who stopped close to the robot keeps the flag up.
//
// Bad input is rejected with a status and leaves the state unchanged: a time earlier than the
// last evaluation, a time or robot pose that is not finite, an empty robot future, robot poses
// out of time order. Track ids the predictor does not know are skipped and counted.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "core/pose.hpp"
#include "core/time.hpp"
#include "prediction/predictor.hpp"

namespace stepaside::prediction {

struct ConflictRiskConfig {
  /// A new track starts at rest with a wide velocity spread, so its horizon says nothing yet
  /// (a 3 s ellipse of metres); until the velocity's standard deviation (largest axis) falls
  /// under this, only the person's present position is assessed. 0.15 m/s takes 5 frames at 10 Hz.
  double max_velocity_sigma = 0.15;
  /// Centre-to-centre distance of the safe zone: a Go1's 0.36 m circumscribed radius, a person's
  /// 0.3 m, and 0.54 m of personal space (the near edge of Hall's 0.45-1.2 m personal zone).
  double safety_radius = 1.2;
  /// A conflict is predicted when the person may come within safety_radius with 5% probability:
  /// 1.645 is the one-sided 95% bound of the prediction's spread toward the robot. (The 95%
  /// ellipse's reach, 2.447, is a 0.7% bound in that direction: it flagged people walking past
  /// 2.7 m to the side, and in the crowd the robot yielded to them.)
  double uncertainty_sigmas = 1.645;
  /// Clearing asks more: the distance less the reach of the 95% ellipse the predictor is
  /// calibrated to, sqrt(5.991). With the rise's 1.645 here too, the robot resumed in front of
  /// someone crossing its way, 1.2 s into avoiding, and yielded again (hall_crossing, 1 of 20
  /// runs with each perception).
  double clear_uncertainty_sigmas = 2.447;
  /// The rise's spread grows only this far ahead, then stays: about the 1.5 s the robot needs
  /// to step out of a person's way (its reaction margin). The robot decides again every frame,
  /// so a person who starts to deviate later is seen doing it, with time left to act. Growing
  /// over the whole 3 s, the spread put people walking by 2 m to the side, in the crowd at every
  /// moment, in conflict (about 0.6 m of standard deviation toward the robot at 3 s), and the
  /// robot, pressed to the shop fronts by a stream it could never join, waited out the run
  /// (crowd_replay, 20 seeds: goals 12 -> 15 with truth perception, 9 -> 15 with full).
  /// Clearing keeps the whole horizon's spread: with this cap for it too, the robot resumed on a
  /// lane the way a crossing person was walking and yielded again (hall_crossing, bench seed 16).
  double uncertainty_horizon = 1.5;
  /// Two LiDAR frames: one spurious prediction does not start an avoidance.
  double rise_time = 0.1;
  /// A second of predicted safety before the robot resumes its task.
  double clear_time = 1.0;
  /// The clearing distance must exceed safety_radius by this much to count towards clearing.
  /// The 2.447 sigmas and clear_time already keep the flag from flipping, so none is added: with
  /// 0.3 m the robot waited for a stream to pass 1.5 m from its way where 1.2 m would have done,
  /// and missed its goal in the crowd more often (crowd_replay, 60 seeds: goals 44 -> 52 of 60
  /// with truth perception, 36 -> 44 with full, the other scenarios' cycles unchanged).
  double clear_margin = 0.0;
  /// A raised risk does not clear while a track whose velocity is not known yet
  /// (max_velocity_sigma) is within safety_radius + this: it may be walking at the robot. Its
  /// velocity is known within half a second, in which a walker covers 0.7 m. Without it, a
  /// person found 1.6 m behind a robot that was backing away from others was judged where they
  /// stood, the robot resumed, and the person, catching up at 1.4 m/s, walked into it
  /// (crowd_replay, full perception, bench seed 4).
  double unknown_motion_reach = 1.0;

  template <class V>
  void visit(V& v) {
    v("max_velocity_sigma", max_velocity_sigma,
      "velocity standard deviation under which a track's horizon is trusted (else only its present), m/s");
    v("safety_radius", safety_radius, "robot-person centre distance under which a conflict is predicted, m");
    v("uncertainty_sigmas", uncertainty_sigmas,
      "standard deviations of the prediction (toward the robot) taken off the distance to predict a conflict "
      "(1.645: the one-sided 95% bound)");
    v("clear_uncertainty_sigmas", clear_uncertainty_sigmas,
      "standard deviations taken off the distance to count toward clearing (2.447: the 95% ellipse)");
    v("uncertainty_horizon", uncertainty_horizon,
      "the rise's prediction spread grows only this far ahead, then stays (clearing takes the whole horizon's), s");
    v("rise_time", rise_time, "how long a predicted conflict must persist before the risk flag rises, s");
    v("clear_time", clear_time, "how long the prediction must stay clear before the risk flag clears, s");
    v("clear_margin", clear_margin, "extra distance beyond safety_radius the prediction must keep to clear, m");
    v("unknown_motion_reach", unknown_motion_reach,
      "a raised risk does not clear while a track of unknown velocity is within safety_radius + this, m");
  }
};

/// One track's assessment at one evaluation.
struct TrackConflict {
  TrackId id = 0;
  double min_distance = 0.0;  ///< m, predicted mean to robot over [t, t + horizon] (only t if untrusted)
  /// m, the same less uncertainty_sigmas standard deviations toward the robot, of the spread at
  /// most uncertainty_horizon ahead (>= 0): the rise's test
  double min_distance_with_uncertainty = 0.0;
  Time time_of_closest_approach = 0.0;         ///< s, absolute, of min_distance_with_uncertainty
  /// m, the same less clear_uncertainty_sigmas standard deviations: the clearing's test
  double min_distance_for_clearing = 0.0;
  double current_distance = 0.0;               ///< m, person (predicted to t) to the robot at t
  bool horizon_trusted = false;                ///< velocity known well enough (max_velocity_sigma)
  bool in_safety_zone = false;                 ///< current_distance < safety_radius
  bool predicted_conflict = false;             ///< min_distance_with_uncertainty < safety_radius now
  bool clear = false;  ///< min_distance_for_clearing > safety_radius + clear_margin: counts toward clearing
  bool risk = false;                           ///< the hysteresis-filtered flag
};

enum class ConflictStatus {
  kEvaluated,
  kRejectedNotFinite,        ///< time or a robot pose not finite
  kRejectedTimeBackwards,    ///< earlier than the last evaluation
  kRejectedNoRobotPose,      ///< empty robot future
  kRejectedRobotOutOfOrder,  ///< robot poses not in non-decreasing time order
};
const char* to_string(ConflictStatus status);

struct ConflictAssessment {
  ConflictStatus status = ConflictStatus::kEvaluated;
  Time t = 0.0;
  std::vector<TrackConflict> tracks;  ///< in the order of the ids given (unknown ids left out)
  int unknown_tracks = 0;             ///< ids the predictor does not know
  bool risk = false;                  ///< any track's flag, or held
  /// Every flag is down, but a raised risk is held: a track of unknown velocity is near, or a
  /// conflict is rising.
  bool held = false;
};

class ConflictRisk {
 public:
  /// Throws std::invalid_argument for a config that cannot work (a negative or non-finite field).
  explicit ConflictRisk(const ConflictRiskConfig& config = {});

  /// Assesses the listed tracks at t_now against the robot's future (see the file comment). A
  /// track not listed is forgotten, except that one whose flag was up keeps it (in `risk`, not
  /// in `tracks`) until clear_time has passed, as if its prediction had turned clear: losing a
  /// track for a few frames is no sign that the person has gone.
  /// A raised risk is held (ConflictAssessment::held) while a track whose horizon is not trusted
  /// yet stands within safety_radius + unknown_motion_reach, or a track's conflict is rising.
  /// A rejected call returns its status, no tracks and the risk flag as it was.
  ConflictAssessment update(Time t_now, const Predictor& predictor, std::span<const TrackId> tracks,
                            std::span<const StampedPose> robot_future);

  /// The least uncertain distance as the clearing measures it (min_distance_for_clearing) of
  /// the listed tracks' predictions to `robot_future`, without touching any flag: the test of a
  /// course the robot is not on, such as a way to resume other than the interrupted one. The
  /// course is clear (what counts toward clearing a flag) when this exceeds safety_radius +
  /// clear_margin.
  /// Unknown ids are skipped (+inf with none left). What update() rejects (a time or pose that
  /// is not finite, an empty future, poses out of time order) gives 0: never clear.
  double clearance(Time t_now, const Predictor& predictor, std::span<const TrackId> tracks,
                   std::span<const StampedPose> robot_future) const;

  /// Whether any track's flag was up after the last accepted update.
  bool risk() const;
  const ConflictRiskConfig& config() const { return config_; }

 private:
  struct Hysteresis {
    bool risk = false;
    Time since = 0.0;     ///< when the condition that would flip the flag started
    bool counting = false;
  };

  /// What update() and clearance() reject before looking at any track (the time going
  /// backwards aside, which only update() has a last time for); kEvaluated when none.
  static ConflictStatus check_input(Time t_now, std::span<const StampedPose> robot_future);
  /// One track against the robot's future (no flag); empty for an id the predictor does not know.
  std::optional<TrackConflict> assess(Time t_now, const Predictor& predictor, TrackId id,
                                      std::span<const StampedPose> robot_future) const;
  /// Advances one track's flag with this evaluation's conflict and clear conditions.
  bool step(Hysteresis& h, Time t, bool conflict, bool clear) const;

  ConflictRiskConfig config_;
  std::unordered_map<TrackId, Hysteresis> state_;
  bool held_ = false;
  Time last_t_ = 0.0;
  bool has_last_t_ = false;
};

/// Robot position at t on a time-stamped pose sequence (non-empty, in time order): linear
/// between samples, held before the first and after the last.
Eigen::Vector2d robot_position_at(std::span<const StampedPose> robot_future, Time t);

}  // namespace stepaside::prediction
