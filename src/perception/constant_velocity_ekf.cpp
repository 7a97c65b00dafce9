#include "perception/constant_velocity_ekf.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace stepaside::perception {

void validate(const ConstantVelocityConfig& c) {
  const auto finite_at_least = [](double value, double low) { return std::isfinite(value) && value >= low; };
  if (!finite_at_least(c.process_noise, 0.0) || !finite_at_least(c.along_track_noise, 0.0) ||
      !finite_at_least(c.cross_track_noise, 0.0))
    throw std::invalid_argument("prediction: process_noise, along_track_noise and cross_track_noise must be >= 0");
  if (!finite_at_least(c.measurement_noise, 0.0) || c.measurement_noise == 0.0 ||
      !finite_at_least(c.initial_velocity_sigma, 0.0) || c.initial_velocity_sigma == 0.0)
    throw std::invalid_argument("prediction: measurement_noise and initial_velocity_sigma must be > 0");
}

ConstantVelocityEkf::ConstantVelocityEkf(const ConstantVelocityConfig& config, Time t,
                                         const Eigen::Vector2d& position,
                                         const Eigen::Matrix2d& measurement_covariance)
    : q0_(config.process_noise),
      q_along_(config.along_track_noise),
      q_cross_(config.cross_track_noise),
      t_(t) {
  x_ << position, 0.0, 0.0;
  P_.setZero();
  P_.topLeftCorner<2, 2>() = measurement_covariance;
  P_.bottomRightCorner<2, 2>() =
      config.initial_velocity_sigma * config.initial_velocity_sigma * Eigen::Matrix2d::Identity();
}

void ConstantVelocityEkf::propagate(double dt, State& x, Covariance& P) const {
  // F = [I dt*I; 0 I]. The noise density Qc is held at the velocity at the start of the step,
  // which the mean keeps for the whole step, so Q is its exact discretisation:
  // [dt^3/3 Qc, dt^2/2 Qc; dt^2/2 Qc, dt Qc]. Written on 2x2 blocks: F P F^T costs a few adds.
  const Eigen::Vector2d v = x.tail<2>();
  const Eigen::Matrix2d vvT = v * v.transpose();
  const Eigen::Matrix2d Qc = q0_ * Eigen::Matrix2d::Identity() + q_along_ * vvT +
                             q_cross_ * (v.squaredNorm() * Eigen::Matrix2d::Identity() - vvT);
  x.head<2>() += dt * v;
  const Eigen::Matrix2d Ppp = P.topLeftCorner<2, 2>();
  const Eigen::Matrix2d Ppv = P.topRightCorner<2, 2>();
  const Eigen::Matrix2d Pvv = P.bottomRightCorner<2, 2>();
  P.topLeftCorner<2, 2>() = Ppp + dt * (Ppv + Ppv.transpose()) + dt * dt * Pvv + (dt * dt * dt / 3.0) * Qc;
  P.topRightCorner<2, 2>() = Ppv + dt * Pvv + (dt * dt / 2.0) * Qc;
  P.bottomLeftCorner<2, 2>() = P.topRightCorner<2, 2>().transpose();
  P.bottomRightCorner<2, 2>() = Pvv + dt * Qc;
}

void ConstantVelocityEkf::update(Time t, const Eigen::Vector2d& position,
                                 const Eigen::Matrix2d& measurement_covariance) {
  propagate(t - t_, x_, P_);
  t_ = t;
  // H = [I 0]: the innovation covariance is the position block plus R.
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + measurement_covariance;
  const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S.inverse();
  x_ += K * (position - x_.head<2>());
  // Joseph form: stays symmetric positive semi-definite even with a near-singular S.
  Covariance IKH = Covariance::Identity();
  IKH.leftCols<2>() -= K;
  P_ = IKH * P_ * IKH.transpose() + K * measurement_covariance * K.transpose();
}

PositionPrediction ConstantVelocityEkf::predict(Time t) const {
  State x = x_;
  Covariance P = P_;
  propagate(t - t_, x, P);
  return {t, x.head<2>(), P.topLeftCorner<2, 2>()};
}

}  // namespace stepaside::perception
