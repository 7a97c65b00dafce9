#pragma once
// A Go1-class quadruped base: it tracks a body-frame velocity command with a first-order lag
// under velocity and acceleration limits, and its trunk moves with the trot gait (roll and pitch
// oscillation, vertical bounce, foot-impact jolts). The motion is C2-smooth so that the IMU
// computed from it is consistent: integrating exact IMU readings reproduces the trajectory.

#include <Eigen/Core>

#include "core/command.hpp"
#include "core/pose.hpp"
#include "sim/kinematic_state.hpp"

namespace stepaside::sim {

/// Velocity and acceleration limits and response of the base (Go1 in trot, docs/simulator.md).
struct BaseLimits {
  double vx_min = -1.1, vx_max = 1.5;  ///< m/s, body x (backward, forward)
  double vy_max = 1.0;                 ///< m/s, |body y|
  double wz_max = 4.0;                 ///< rad/s, |yaw rate|
  double ax_max = 2.0, ay_max = 1.5;   ///< m/s^2
  double alpha_max = 6.0;              ///< rad/s^2, yaw acceleration
  double tau = 0.2;                    ///< s, first-order lag of velocity to the command
  double tau_accel = 0.04;             ///< s, lag of acceleration (keeps acceleration continuous)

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
  double frequency = 2.5;       ///< Hz, trot cycle (two diagonal footfalls per cycle)
  double roll_amp_deg = 3.0;    ///< trunk roll amplitude, deg
  double pitch_amp_deg = 4.0;   ///< trunk pitch amplitude, deg
  double bounce = 0.015;        ///< vertical oscillation amplitude, m (at twice the frequency)
  double impact_accel = 4.0;    ///< peak vertical acceleration of a foot-impact jolt, m/s^2
  double impact_width = 0.015;  ///< duration scale of a jolt, s
  double body_height = 0.30;    ///< trunk origin above the floor when standing, m
  bool trot_in_place = false;   ///< keep trotting when the command is zero
  double fade_time = 0.3;       ///< s to blend the gait in or out when starting or stopping

  template <class V>
  void visit(V& v) {
    v("frequency", frequency, "trot cycle frequency, Hz");
    v("roll_amp_deg", roll_amp_deg, "trunk roll amplitude, deg");
    v("pitch_amp_deg", pitch_amp_deg, "trunk pitch amplitude, deg");
    v("bounce", bounce, "vertical bounce amplitude, m");
    v("impact_accel", impact_accel, "peak vertical acceleration of a foot impact, m/s^2");
    v("impact_width", impact_width, "duration scale of a foot impact, s");
    v("body_height", body_height, "trunk height above the floor, m");
    v("trot_in_place", trot_in_place, "trot even when the command is zero");
    v("fade_time", fade_time, "time to blend the gait in or out, s");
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
  Pose2 planar_pose() const { return {x_, y_, yaw_}; }
  /// Current body-frame velocity (vx, vy, wz) of the planar base.
  Command velocity() const { return {v_.x(), v_.y(), w_}; }

  const BaseLimits& limits() const { return limits_; }
  const GaitConfig& gait() const { return gait_; }

 private:
  // Planar state: pose, body-frame velocity and acceleration, yaw rate and its derivative.
  // Fields are declared by the implementation (quadruped.cpp) as needed.
  BaseLimits limits_;
  GaitConfig gait_;
  Command cmd_;
  Time t_ = 0.0;
  double x_ = 0.0, y_ = 0.0, yaw_ = 0.0;
  Eigen::Vector2d v_ = Eigen::Vector2d::Zero();  ///< body-frame linear velocity
  Eigen::Vector2d a_ = Eigen::Vector2d::Zero();  ///< body-frame d(v)/dt
  double w_ = 0.0, dw_ = 0.0;                    ///< yaw rate and its derivative
  // Gait blend envelope in [0, 1] with its first and second derivatives.
  double env_ = 0.0, denv_ = 0.0;
};

}  // namespace stepaside::sim
