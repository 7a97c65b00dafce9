#pragma once

#include <Eigen/Core>

#include "core/time.hpp"

namespace stepaside {

/// One IMU reading in the IMU frame: angular rate (rad/s) and specific force (m/s^2, the
/// accelerometer reading: acceleration minus gravity, so +9.81 on z at rest, z up).
struct ImuSample {
  Time stamp = 0.0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
};

}  // namespace stepaside
