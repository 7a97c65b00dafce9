#pragma once
// IMU model: angular rate and specific force in the IMU frame, computed from the exact base
// state (lever arm included), plus white noise, bias random walk, and clipping at the
// configured range as a real MEMS part does. Defaults are documented in docs/simulator.md.

#include <Eigen/Core>
#include <cstdint>

#include "core/imu_sample.hpp"
#include "core/random.hpp"
#include "sim/kinematic_state.hpp"

namespace stepaside::sim {

inline constexpr double kGravity = 9.80665;  ///< m/s^2, standard gravity

struct ImuConfig {
  double rate = 200.0;                     ///< Hz
  double gyro_noise_density = 1.5e-4;      ///< rad/s/sqrt(Hz), white noise
  double accel_noise_density = 1.5e-3;     ///< m/s^2/sqrt(Hz), white noise
  double gyro_bias_random_walk = 1.0e-5;   ///< rad/s^2/sqrt(Hz)
  double accel_bias_random_walk = 1.0e-4;  ///< m/s^3/sqrt(Hz)
  double gyro_bias_sigma = 0.005;          ///< rad/s, spread of the initial bias per axis
  double accel_bias_sigma = 0.05;          ///< m/s^2, spread of the initial bias per axis
  double gyro_range = 34.9;                ///< rad/s (2000 deg/s); readings clip here
  double accel_range = 4.0 * kGravity;     ///< m/s^2; readings clip here
  bool accel_in_g = false;                 ///< report acceleration in g (the Livox driver's unit)
  bool noise = true;                       ///< false: exact readings (tests, upper bounds)
  /// IMU position in the LiDAR frame (MID360: 11.0, 23.29, -44.12 mm); axes aligned.
  Eigen::Vector3d lidar_to_imu = Eigen::Vector3d(0.011, 0.02329, -0.04412);

  template <class V>
  void visit(V& v) {
    v("rate", rate, "samples per second");
    v("gyro_noise_density", gyro_noise_density, "gyro white noise, rad/s/sqrt(Hz)");
    v("accel_noise_density", accel_noise_density, "accelerometer white noise, m/s^2/sqrt(Hz)");
    v("gyro_bias_random_walk", gyro_bias_random_walk, "gyro bias random walk, rad/s^2/sqrt(Hz)");
    v("accel_bias_random_walk", accel_bias_random_walk, "accel bias random walk, m/s^3/sqrt(Hz)");
    v("gyro_bias_sigma", gyro_bias_sigma, "initial gyro bias spread per axis, rad/s");
    v("accel_bias_sigma", accel_bias_sigma, "initial accelerometer bias spread per axis, m/s^2");
    v("gyro_range", gyro_range, "gyro saturation, rad/s");
    v("accel_range", accel_range, "accelerometer saturation, m/s^2");
    v("accel_in_g", accel_in_g, "report acceleration in g, as the Livox driver does");
    v("noise", noise, "add noise and bias (false: exact readings)");
    v("lidar_to_imu", lidar_to_imu, "IMU position in the LiDAR frame [x, y, z], m");
  }
};

class ImuModel {
 public:
  /// `T_base_imu`: the IMU frame on the base (mount pose composed with lidar_to_imu).
  ImuModel(const ImuConfig& config, const Pose3& T_base_imu, std::uint64_t seed = 1);

  /// The exact reading for a base state (no noise, no bias, no clipping).
  ImuSample ideal(const KinematicState& base) const;
  /// A realistic reading: ideal + bias + white noise, clipped to the range, in the configured
  /// unit. Advances the bias random walk by one sample period.
  ImuSample measure(const KinematicState& base);

  const Pose3& T_base_imu() const { return T_base_imu_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }

 private:
  ImuConfig config_;
  Pose3 T_base_imu_;
  Rng rng_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
};

}  // namespace stepaside::sim
