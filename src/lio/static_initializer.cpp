#include "lio/static_initializer.hpp"

#include <cmath>

namespace stepaside::lio {

std::optional<StaticInit> StaticInitializer::add(const ImuReading& reading) {
  window_.push_back(reading.sample);
  if (window_.back().stamp - window_.front().stamp < config_.duration) return std::nullopt;

  const double n = static_cast<double>(window_.size());
  Eigen::Vector3d mean_gyro = Eigen::Vector3d::Zero(), mean_accel = Eigen::Vector3d::Zero();
  for (const auto& s : window_) {
    mean_gyro += s.gyro;
    mean_accel += s.accel;
  }
  mean_gyro /= n;
  mean_accel /= n;
  double var_gyro = 0.0, var_accel = 0.0;  // summed over the axes
  for (const auto& s : window_) {
    var_gyro += (s.gyro - mean_gyro).squaredNorm();
    var_accel += (s.accel - mean_accel).squaredNorm();
  }
  var_gyro /= n;
  var_accel /= n;
  const bool is_static = var_gyro <= 3.0 * config_.max_gyro_std * config_.max_gyro_std &&
                         var_accel <= 3.0 * config_.max_accel_std * config_.max_accel_std &&
                         mean_accel.norm() > 0.5 * gravity_;
  if (!is_static) {
    window_.clear();
    return std::nullopt;
  }
  StaticInit init;
  init.t = window_.back().stamp;
  init.gyro_bias = mean_gyro;
  // At rest the accelerometer reads -g in the IMU frame, i.e. R_map_imu^T (0, 0, +g): the
  // rotation taking the measured direction to +z, with no yaw about z.
  const Eigen::Vector3d up_imu = mean_accel.normalized();
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(up_imu, Eigen::Vector3d::UnitZ());
  const double yaw = Pose3(q, Eigen::Vector3d::Zero()).yaw();
  init.q_map_imu = (Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * q).normalized();
  init.accel_bias = (mean_accel.norm() - gravity_) * up_imu;
  window_.clear();
  return init;
}

}  // namespace stepaside::lio
