#pragma once

#include <Eigen/Core>

#include "core/pose.hpp"
#include "core/time.hpp"

namespace stepaside::sim {

/// The full rigid-body state of the robot base at an instant: what the IMU senses and the LiDAR
/// is cast from. Angular quantities are in the body frame, linear ones in the world frame.
struct KinematicState {
  Time t = 0.0;
  Pose3 T_world_base;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< world frame, m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< world frame, m/s^2
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();         ///< body frame, rad/s
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();         ///< body frame, d(omega)/dt, rad/s^2
};

}  // namespace stepaside::sim
