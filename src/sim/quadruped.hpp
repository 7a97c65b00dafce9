#pragma once
// A Go1-class quadruped base: it tracks a body-frame velocity command with a first-order lag
// under velocity and acceleration limits, and its trunk moves with the trot gait (roll and pitch
// oscillation, vertical bounce, foot-impact jolts). The motion is C2-smooth so that the IMU
// computed from it is consistent: integrating exact IMU readings reproduces the trajectory.
//
// Gait, with W = 2 pi frequency and env(t) in [0, 1] the C2 blend envelope:
//   roll  = env A_r sin(W t),  pitch = env A_p sin(W t + pitch_phase)
//   z     = body_height + env (-bounce sin(2 W t) + sum_k jolt(t - k / (2 frequency)))
//   jolt(s) = -impact_accel w^2 exp(-s^2 / (2 w^2)), w = impact_width (peak z'' = impact_accel)
// composed on the planar pose as R = Rz(yaw) Ry(pitch) Rx(roll). state() gives exact analytic
// derivatives of all of it.

#include <Eigen/Core>

#include "core/command.hpp"
#include "core/pose.hpp"
#include "sim/kinematic_state.hpp"

namespace stepaside::sim {

/// Velocity and acceleration limits and response of the base: Go1-like values in trot, not
/// measurements (docs/simulator.md gives the reasoning).
struct BaseLimits {
  double vx_min = -1.1, vx_max = 1.5;  ///< m/s, body x (backward, forward)
  double vy_max = 1.0;                 ///< m/s, |body y|
  double wz_max = 4.0;                 ///< rad/s, |yaw rate|
  double ax_max = 2.0, ay_max = 1.5;   ///< m/s^2
  double alpha_max = 6.0;              ///< rad/s^2, yaw acceleration
  double tau = 0.2;                    ///< s, first-order lag of velocity to the command
  /// s, lag of acceleration (keeps it continuous). With tau >= 4 tau_accel the response is
  /// overdamped: the velocity does not overshoot the command, so it stays within the limits.
  double tau_accel = 0.04;

  template <class V>
  void visit(V& v) {
    v("vx_min", vx_min, "fastest backward speed (negative), m/s");
    v("vx_max", vx_max, "fastest forward speed, m/s");
    v("vy_max", vy_max, "fastest sideways speed, m/s");
    v("wz_max", wz_max, "fastest yaw rate, rad/s");
    v("ax_max", ax_max, "forward/backward acceleration limit, m/s^2");
    v("ay_max", ay_max, "sideways acceleration limit, m/s^2");
    v("alpha_max", alpha_max, "yaw acceleration limit, rad/s^2");
    v("tau", tau, "velocity response time constant, s");
    v("tau_accel", tau_accel, "acceleration response time constant, s");
  }
};

struct GaitConfig {
  double frequency = 2.5;         ///< Hz, trot cycle (two diagonal footfalls per cycle)
  double roll_amp_deg = 3.0;      ///< trunk roll amplitude, deg
  double pitch_amp_deg = 4.0;     ///< trunk pitch amplitude, deg
  double pitch_phase_deg = 90.0;  ///< phase of the pitch oscillation ahead of roll, deg
  /// Vertical oscillation amplitude at twice the frequency, m. Its acceleration amplitude is
  /// bounce (4 pi frequency)^2 (5.9 m/s^2 here), which must stay below g: legs only push.
  double bounce = 0.006;
  double impact_accel = 4.0;    ///< peak vertical acceleration of a foot-impact jolt, m/s^2
  double impact_width = 0.015;  ///< duration scale (Gaussian sigma) of a jolt, s
  double body_height = 0.30;    ///< trunk origin above the floor when standing, m
  bool trot_in_place = false;   ///< keep trotting when the command is zero
  double fade_time = 0.3;       ///< s for the gait to blend in (or out) by 95%

  template <class V>
  void visit(V& v) {
    v("frequency", frequency, "trot cycle frequency, Hz");
    v("roll_amp_deg", roll_amp_deg, "trunk roll amplitude, deg");
    v("pitch_amp_deg", pitch_amp_deg, "trunk pitch amplitude, deg");
    v("pitch_phase_deg", pitch_phase_deg, "phase of the pitch oscillation ahead of roll, deg");
    v("bounce", bounce, "vertical bounce amplitude, m");
    v("impact_accel", impact_accel, "peak vertical acceleration of a foot impact, m/s^2");
    v("impact_width", impact_width, "duration scale of a foot impact, s");
    v("body_height", body_height, "trunk height above the floor, m");
    v("trot_in_place", trot_in_place, "trot even when the command is zero");
    v("fade_time", fade_time, "time for the gait to blend in or out by 95%, s");
  }
};

class QuadrupedBase {
 public:
  QuadrupedBase(const BaseLimits& limits, const GaitConfig& gait, const Pose2& start,
                Time t0 = 0.0);

  /// The command is held until the next call (clipped to the limits).
  void set_command(const Command& cmd);
  /// Advances by dt (the simulator calls it at its physics step, 1 ms by default).
  void step(double dt);

  Time time() const { return t_; }
  /// Full 3D state at the current time, gait included.
  KinematicState state() const;
  /// Planar pose of the base (x, y, yaw) without the gait motion.
  Pose2 planar_pose() const { return {s_.x, s_.y, s_.yaw}; }
  /// Current body-frame velocity (vx, vy, wz) of the planar base.
  Command velocity() const { return {s_.v.x(), s_.v.y(), s_.w}; }
  /// Body-frame acceleration (d vx/dt, d vy/dt, d wz/dt) of the planar base.
  Command acceleration() const { return {s_.a.x(), s_.a.y(), s_.dw}; }
  /// How much of the gait motion is blended in: 0 standing, 1 trotting. It heads for 1 while
  /// the command or the base itself is moving (or with trot_in_place), for 0 otherwise.
  double gait_envelope() const { return s_.lag.z(); }

  const BaseLimits& limits() const { return limits_; }
  const GaitConfig& gait() const { return gait_; }

 private:
  /// What step() integrates.
  struct State {
    double x = 0.0, y = 0.0, yaw = 0.0;
    Eigen::Vector2d v = Eigen::Vector2d::Zero();  ///< body-frame linear velocity
    Eigen::Vector2d a = Eigen::Vector2d::Zero();  ///< body-frame d(v)/dt
    double w = 0.0, dw = 0.0;                     ///< yaw rate and its derivative
    /// The gait envelope is the last of three equal first-order lags on the target (0 or 1):
    /// a critically damped third-order filter, so it is C2 and can never leave [0, 1].
    Eigen::Vector3d lag = Eigen::Vector3d::Zero();
  };

  /// Time derivative of the state under the held command; the envelope heads for `target`.
  State rate(const State& s, double target) const;
  /// s + h * ds, the building block of the RK4 step.
  static State advanced(const State& s, const State& ds, double h);

  BaseLimits limits_;
  GaitConfig gait_;
  Command cmd_;
  Time t_ = 0.0;
  State s_;
};

}  // namespace stepaside::sim
