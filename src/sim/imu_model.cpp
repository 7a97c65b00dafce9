#include "sim/imu_model.hpp"

#include <algorithm>
#include <cmath>

namespace stepaside::sim {
namespace {

Eigen::Vector3d gaussian(Rng& rng, double sigma) {
  const double x = rng.normal(), y = rng.normal(), z = rng.normal();
  return sigma * Eigen::Vector3d(x, y, z);
}

Eigen::Vector3d clip(const Eigen::Vector3d& v, double range) {
  return v.cwiseMax(-range).cwiseMin(range);
}

}  // namespace

ImuModel::ImuModel(const ImuConfig& config, const Pose3& T_base_imu, std::uint64_t seed)
    : config_(config),
      T_base_imu_(T_base_imu),
      rng_(seed),
      gyro_bias_(Eigen::Vector3d::Zero()),
      accel_bias_(Eigen::Vector3d::Zero()) {
  if (config_.noise) {
    gyro_bias_ = gaussian(rng_, config_.gyro_bias_sigma);
    accel_bias_ = gaussian(rng_, config_.accel_bias_sigma);
  }
}

ImuSample ImuModel::ideal(const KinematicState& base) const {
  const Eigen::Matrix3d R_wb = base.T_world_base.rotation();
  const Eigen::Matrix3d R_bi = T_base_imu_.rotation();
  const Eigen::Vector3d& r = T_base_imu_.t;
  const Eigen::Vector3d& w = base.omega;
  // The IMU sits off the base origin: add the tangential and centripetal acceleration of the
  // lever arm r (body frame), then rotate into the world.
  const Eigen::Vector3d a_imu =
      base.acceleration + R_wb * (base.alpha.cross(r) + w.cross(w.cross(r)));
  const Eigen::Vector3d g_world(0.0, 0.0, -kGravity);
  ImuSample s;
  s.stamp = base.t;
  s.gyro = R_bi.transpose() * w;
  s.accel = (R_wb * R_bi).transpose() * (a_imu - g_world);
  return s;
}

ImuSample ImuModel::measure(const KinematicState& base) {
  ImuSample s = ideal(base);
  if (config_.noise) {
    // Continuous-time densities become per-sample sigmas: white noise grows with sqrt(rate)
    // (wider bandwidth), the bias random walk step shrinks with sqrt(period).
    const double sqrt_rate = std::sqrt(config_.rate);
    s.gyro += gyro_bias_ + gaussian(rng_, config_.gyro_noise_density * sqrt_rate);
    s.accel += accel_bias_ + gaussian(rng_, config_.accel_noise_density * sqrt_rate);
    gyro_bias_ += gaussian(rng_, config_.gyro_bias_random_walk / sqrt_rate);
    accel_bias_ += gaussian(rng_, config_.accel_bias_random_walk / sqrt_rate);
  }
  // A saturated axis reads the range exactly, as the part does; Point-LIO detects that.
  s.gyro = clip(s.gyro, config_.gyro_range);
  s.accel = clip(s.accel, config_.accel_range);
  if (config_.accel_in_g) s.accel /= kGravity;
  return s;
}

}  // namespace stepaside::sim
