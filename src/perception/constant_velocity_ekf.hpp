#pragma once
// The per-person motion filter of the paper's avoidance stage (section IV-B: "a lightweight EKF
// to estimate its short-term position x_obj(t + dt) and velocity v_obj(t + dt)").
//
// State (x, y, vx, vy) on the ground plane, constant-velocity motion driven by white-noise
// acceleration, position measurements. The model is linear, so the EKF's Jacobians are its
// matrices and the filter is exact; the name follows the paper. Times may be irregular: every
// step uses its own dt. How the process noise was tuned is in docs/prediction.md.

#include <Eigen/Core>

#include "core/time.hpp"

namespace stepaside::perception {

struct ConstantVelocityConfig {
  // The acceleration noise has density Qc = q0 I + q_along v v^T + q_cross (|v|^2 I - v v^T)
  // (m^2/s^3), v the estimated velocity. The speed-scaled terms are off by default: on ETH,
  // Hotel and Zara01 they won aggregate coverage only by giving walkers ellipses ten times
  // their error while standing people stayed under-covered. q0 = 0.03 keeps walkers and slow
  // people near 95% separately (docs/prediction.md has the search and the figures).
  double process_noise = 0.03;          ///< q0, m^2/s^3
  double along_track_noise = 0.0;       ///< q_along, 1/s
  double cross_track_noise = 0.0;       ///< q_cross (turn-rate density), rad^2/s
  double measurement_noise = 0.05;      ///< m; fits ETH's annotations and a LiDAR centroid
  double initial_velocity_sigma = 1.0;  ///< m/s; a walker's speed is about 1.3 m/s

  template <class V>
  void visit(V& v) {
    v("process_noise", process_noise,
      "white-noise acceleration density on each axis at any speed, m^2/s^3");
    v("along_track_noise", along_track_noise,
      "acceleration density along the direction of motion per (m/s)^2 of speed, 1/s");
    v("cross_track_noise", cross_track_noise,
      "acceleration density across the direction of motion per (m/s)^2 of speed (turn rate), rad^2/s");
    v("measurement_noise", measurement_noise,
      "standard deviation of a position measurement on each axis (when none is given), m");
    v("initial_velocity_sigma", initial_velocity_sigma,
      "standard deviation of the velocity of a new track on each axis (it starts at rest), m/s");
  }
};

/// Throws std::invalid_argument unless every noise is >= 0 (finite) and the measurement and
/// initial velocity noises are > 0.
void validate(const ConstantVelocityConfig& config);

/// A predicted position: mean and covariance on the ground plane at time t.
struct PositionPrediction {
  Time t = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();           ///< m
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  ///< m^2
};

class ConstantVelocityEkf {
 public:
  using State = Eigen::Vector4d;       ///< x, y (m), vx, vy (m/s)
  using Covariance = Eigen::Matrix4d;  ///< of State

  /// Starts a track at its first measurement: at rest, with the configured velocity spread.
  /// `measurement_covariance` must be symmetric positive definite (m^2).
  ConstantVelocityEkf(const ConstantVelocityConfig& config, Time t, const Eigen::Vector2d& position,
                      const Eigen::Matrix2d& measurement_covariance);

  /// Propagates to t (not before time()) and fuses a position measurement. Inputs are assumed
  /// valid; Predictor checks them.
  void update(Time t, const Eigen::Vector2d& position, const Eigen::Matrix2d& measurement_covariance);

  /// Position and its covariance at t >= time(), without changing the filter.
  PositionPrediction predict(Time t) const;

  Time time() const { return t_; }  ///< of the last measurement
  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  Eigen::Vector2d position() const { return x_.head<2>(); }
  Eigen::Vector2d velocity() const { return x_.tail<2>(); }

 private:
  /// Mean and covariance dt seconds after the last measurement.
  void propagate(double dt, State& x, Covariance& P) const;

  double q0_, q_along_, q_cross_;
  Time t_;
  State x_;
  Covariance P_;
};

}  // namespace stepaside::perception
