#pragma once
// Rigid transforms in the plane and in space. Naming follows the usual robotics convention:
// `T_a_b` maps coordinates expressed in frame b into frame a, so T_a_c = T_a_b * T_b_c.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "core/time.hpp"

namespace stepaside {

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

/// SE(2): a position in the plane and a heading (yaw, radians, counter-clockwise from +x).
struct Pose2 {
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  double yaw = 0.0;

  Pose2() = default;
  Pose2(double x, double y, double yaw_rad) : t(x, y), yaw(yaw_rad) {}
  Pose2(const Eigen::Vector2d& translation, double yaw_rad) : t(translation), yaw(yaw_rad) {}

  double x() const { return t.x(); }
  double y() const { return t.y(); }
  Eigen::Matrix2d rotation() const { return Eigen::Rotation2Dd(yaw).toRotationMatrix(); }

  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const { return rotation() * p + t; }
  Pose2 operator*(const Pose2& o) const { return {rotation() * o.t + t, wrap_angle(yaw + o.yaw)}; }
  Pose2 inverse() const { return {-(rotation().transpose() * t), wrap_angle(-yaw)}; }
};

/// SE(3): rotation as a unit quaternion and a translation.
struct Pose3 {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Pose3() = default;
  Pose3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
      : q(rotation.normalized()), t(translation) {}
  Pose3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
      : q(Eigen::Quaterniond(rotation).normalized()), t(translation) {}

  /// The planar pose embedded in 3D (z = 0, rotation about +z).
  static Pose3 from_pose2(const Pose2& p, double z = 0.0) {
    return {Eigen::Quaterniond(Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ())),
            Eigen::Vector3d(p.x(), p.y(), z)};
  }

  Eigen::Matrix3d rotation() const { return q.toRotationMatrix(); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q * p + t; }
  Pose3 operator*(const Pose3& o) const { return {q * o.q, q * o.t + t}; }
  Pose3 inverse() const {
    const Eigen::Quaterniond qi = q.conjugate();
    return {qi, -(qi * t)};
  }
  /// Yaw of the body x axis projected on the ground plane.
  double yaw() const {
    const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
    return std::atan2(x.y(), x.x());
  }
  /// Drops roll, pitch and height.
  Pose2 to_pose2() const { return {t.head<2>(), yaw()}; }

  /// Interpolates between a (s = 0) and b (s = 1): slerp on rotation, linear on translation.
  static Pose3 interpolate(const Pose3& a, const Pose3& b, double s) {
    return {a.q.slerp(s, b.q), a.t + s * (b.t - a.t)};
  }
};

/// A pose at an instant (a trajectory sample).
struct StampedPose {
  Time t = 0.0;
  Pose3 pose;
};

/// Rotation from roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll), the REP-103 fixed-axis order).
inline Eigen::Quaterniond quaternion_from_rpy(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

/// Exponential map of so(3): rotation vector (axis * angle, radians) to a unit quaternion.
inline Eigen::Quaterniond so3_exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
}

/// Logarithm of SO(3): unit quaternion to rotation vector, angle in [0, pi].
inline Eigen::Vector3d so3_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return 2.0 * std::atan2(s, q.w()) * q.vec() / s;
}

}  // namespace stepaside
