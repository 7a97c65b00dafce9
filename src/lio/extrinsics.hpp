#pragma once
// Where the IMU and the LiDAR sit: IMU -> LiDAR and LiDAR -> base, from config. Defaults are
// the Livox MID360's (the IMU at 11.0, 23.29, -44.12 mm in the LiDAR frame, axes aligned, so
// the LiDAR at -11.0, -23.29, 44.12 mm in the IMU frame: Point-LIO's and FAST-LIO's
// mid360.yaml extrinsic_T) and the simulator's mount of the sensor on the base.

#include <Eigen/Core>

#include "core/pose.hpp"

namespace stepaside::lio {

struct ExtrinsicsConfig {
  Eigen::Vector3d lidar_in_imu = Eigen::Vector3d(-0.011, -0.02329, 0.04412);
  Eigen::Vector3d lidar_in_imu_rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d lidar_mount = Eigen::Vector3d(0.2, 0.0, 0.15);
  Eigen::Vector3d lidar_mount_rpy = Eigen::Vector3d::Zero();

  template <class V>
  void visit(V& v) {
    v("lidar_in_imu", lidar_in_imu,
      "LiDAR origin in the IMU frame [x, y, z], m (Point-LIO extrinsic_T; MID360 default)");
    v("lidar_in_imu_rpy", lidar_in_imu_rpy, "LiDAR orientation in the IMU frame [roll, pitch, yaw], rad");
    v("lidar_mount", lidar_mount, "LiDAR origin on the robot base [x, y, z], m");
    v("lidar_mount_rpy", lidar_mount_rpy, "LiDAR orientation on the base [roll, pitch, yaw], rad");
  }

  /// T_imu_lidar: LiDAR coordinates to IMU coordinates.
  Pose3 T_imu_lidar() const {
    return {quaternion_from_rpy(lidar_in_imu_rpy.x(), lidar_in_imu_rpy.y(), lidar_in_imu_rpy.z()), lidar_in_imu};
  }
  /// T_base_lidar: LiDAR coordinates to base coordinates.
  Pose3 T_base_lidar() const {
    return {quaternion_from_rpy(lidar_mount_rpy.x(), lidar_mount_rpy.y(), lidar_mount_rpy.z()), lidar_mount};
  }
  /// T_imu_base = T_imu_lidar * T_lidar_base.
  Pose3 T_imu_base() const { return T_imu_lidar() * T_base_lidar().inverse(); }
};

}  // namespace stepaside::lio
