#include "lio/frame_lio.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <stdexcept>

#include "lio/voxel_downsample.hpp"

namespace stepaside::lio {
namespace {

constexpr int kRot = 0, kPos = 3, kVel = 6, kBg = 9, kBa = 12;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

FrameLio::FrameLio(const LioConfig& config)
    : config_(config),
      T_imu_lidar_(config.extrinsics.T_imu_lidar()),
      T_imu_base_(config.extrinsics.T_imu_base()),
      g_(0.0, 0.0, -config.gravity),
      gate_(config.imu),
      initializer_(config.init, config.gravity),
      map_(config.map) {
  if (!(config_.lidar_meas_cov > 0.0)) throw std::invalid_argument("lidar_meas_cov must be positive");
  if (!(config_.gravity > 0.0)) throw std::invalid_argument("gravity must be positive");
  P_ = initial_covariance();
}

FrameLio::Cov FrameLio::initial_covariance() const {
  Eigen::Matrix<double, kDim, 1> d;
  const auto set = [&](int at, double std) { d.segment<3>(at).setConstant(std * std); };
  set(kRot, config_.initial.rotation);
  set(kPos, config_.initial.position);
  set(kVel, config_.initial.velocity);
  set(kBg, config_.initial.gyro_bias);
  set(kBa, config_.initial.accel_bias);
  return d.asDiagonal();
}

void FrameLio::start(const State& s) {
  x_ = s;
  last_healthy_ = s;
  P_ = initial_covariance();
  initialized_ = true;
  have_reading_ = false;
  gate_.reset(s.t);
  while (!imu_buffer_.empty() && imu_buffer_.front().sample.stamp < s.t) imu_buffer_.pop_front();
}

void FrameLio::initialize(const Pose3& T_map_base, Time t, const Eigen::Vector3d& velocity) {
  const Pose3 T_map_imu = T_map_base * T_imu_base_.inverse();
  State s;
  s.t = t;
  s.q = T_map_imu.q;
  s.p = T_map_imu.t;
  s.v = velocity.allFinite() ? velocity : Eigen::Vector3d::Zero();
  start(s);
}

void FrameLio::push_imu(const ImuSample& sample) {
  const std::optional<ImuReading> r = gate_.accept(sample, counters_);
  if (!r) return;
  if (!initialized_) {
    if (const auto init = initializer_.add(*r)) {
      State s;
      s.t = init->t;
      s.q = init->q_map_imu;
      s.p = -(s.q * T_imu_base_.t);
      s.bg = init->gyro_bias;
      s.ba = init->accel_bias;
      start(s);
    }
    return;
  }
  imu_buffer_.push_back(*r);
  while (imu_buffer_.back().sample.stamp - imu_buffer_.front().sample.stamp > 0.5) {
    propagate(imu_buffer_.front().sample.stamp);
    reading_ = imu_buffer_.front();
    have_reading_ = true;
    imu_buffer_.pop_front();
  }
}

void FrameLio::propagate(Time t) {
  const double dt = t - x_.t;
  if (!(dt > 0.0)) return;
  // Before the first reading the robot is taken to be at rest.
  const Eigen::Vector3d w = have_reading_ ? Eigen::Vector3d(reading_.sample.gyro - x_.bg) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d a = have_reading_ ? Eigen::Vector3d(reading_.sample.accel - x_.ba)
                                          : Eigen::Vector3d(-(x_.q.conjugate() * g_));
  const Eigen::Matrix3d R = x_.q.toRotationMatrix();
  Cov F = Cov::Identity();
  F.block<3, 3>(kRot, kRot) = so3_exp(-w * dt).toRotationMatrix();
  F.block<3, 3>(kRot, kBg) = -Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(kPos, kVel) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(kVel, kRot) = -R * skew(a) * dt;
  F.block<3, 3>(kVel, kBa) = -R * dt;
  P_ = F * P_ * F.transpose();
  for (int i = 0; i < 3; ++i) {
    P_(kRot + i, kRot + i) += config_.frame.gyro_input_cov * dt * dt;
    P_(kVel + i, kVel + i) += config_.frame.accel_input_cov * dt * dt;
    P_(kBg + i, kBg + i) += config_.gyro_bias_noise * dt;
    P_(kBa + i, kBa + i) += config_.accel_bias_noise * dt;
  }
  const Eigen::Vector3d acc = R * a + g_;
  x_.p += x_.v * dt + 0.5 * acc * dt * dt;
  x_.v += acc * dt;
  x_.q = (x_.q * so3_exp(w * dt)).normalized();
  x_.t = t;
  trajectory_.push_back({t, Pose3(x_.q, x_.p) * T_imu_base_});
}

void FrameLio::update_pose(const Pose3& T_map_imu, const Eigen::Matrix<double, 6, 6>& C) {
  Eigen::Matrix<double, 6, 1> y;
  y << so3_log(x_.q.conjugate() * T_map_imu.q), T_map_imu.t - x_.p;
  // H = [I_6 0]: S = P_pose + C, K = P[:, pose] S^-1.
  const Eigen::Matrix<double, kDim, 6> A = P_.leftCols<6>();
  const Eigen::Matrix<double, 6, 6> S = A.topRows<6>() + C;
  const Eigen::Matrix<double, kDim, 6> K = A * S.inverse();
  const Eigen::Matrix<double, kDim, 1> dx = K * y;
  State s = x_;
  s.q = (s.q * so3_exp(dx.segment<3>(kRot))).normalized();
  s.p += dx.segment<3>(kPos);
  s.v += dx.segment<3>(kVel);
  s.bg += dx.segment<3>(kBg);
  s.ba += dx.segment<3>(kBa);
  const Cov P = P_ - K * A.transpose();
  if (!(s.q.coeffs().allFinite() && s.p.allFinite() && s.v.allFinite() && s.bg.allFinite() && s.ba.allFinite() &&
        P.allFinite())) {
    ++counters_.rejected_updates;
    return;
  }
  x_ = s;
  P_ = 0.5 * (P + P.transpose());
}

OdometryFrame FrameLio::push_frame(const PointFrame& frame) {
  OdometryFrame out;
  if (!initialized_) {
    ++counters_.frames_before_init;
    out.health = OdometryHealth::kInitializing;
    out.health_message = "waiting for a static period to initialise";
    out.stamp = frame.stamp;
    out.counters = counters_;
    return out;
  }
  frame_points(frame, config_.blind, x_.t, counters_, pts_);
  const FramePoints& pts = pts_;
  Time t_end = std::max(frame.stamp, x_.t);
  for (const Time t : pts.time) t_end = std::max(t_end, t);

  // IMU as input, up to the scan end.
  trajectory_.assign(1, {x_.t, Pose3(x_.q, x_.p) * T_imu_base_});
  while (!imu_buffer_.empty() && imu_buffer_.front().sample.stamp <= t_end) {
    propagate(imu_buffer_.front().sample.stamp);
    reading_ = imu_buffer_.front();
    have_reading_ = true;
    imu_buffer_.pop_front();
  }
  propagate(t_end);

  // The whole scan at once, every point taken at the scan end.
  const std::vector<Eigen::Vector3d> scan = voxel_downsample(pts.lidar, config_.scan_leaf_size);
  int matched = 0;
  double residual = 0.0;
  if (!map_.empty() && !scan.empty()) {
    const Pose3 predicted = Pose3(x_.q, x_.p) * T_imu_lidar_;
    const RegistrationResult reg = register_scan(map_, scan, predicted, config_.frame.registration);
    if (reg.valid) {
      matched = reg.correspondences;
      residual = reg.rms_residual;
      // The registration's information is about a left perturbation (phi, rho) of T_map_lidar;
      // the state's error is (R_imu^T phi, rho - [R_lidar t_IL]x phi) in the same pose.
      const Pose3 T_map_imu = reg.T_map_scan * T_imu_lidar_.inverse();
      Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Zero();
      G.topLeftCorner<3, 3>() = T_map_imu.rotation().transpose();
      G.bottomLeftCorner<3, 3>() = -skew(reg.T_map_scan.q * T_imu_lidar_.inverse().t);
      G.bottomRightCorner<3, 3>().setIdentity();
      const Eigen::Matrix<double, 6, 6> info =
          reg.information / config_.lidar_meas_cov + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity();
      const Eigen::Matrix<double, 6, 6> C = G * info.inverse() * G.transpose();
      update_pose(T_map_imu, 0.5 * (C + C.transpose()));
    }
  }
  trajectory_.push_back({x_.t, Pose3(x_.q, x_.p) * T_imu_base_});

  const bool finite = x_.q.coeffs().allFinite() && x_.p.allFinite() && x_.v.allFinite() && P_.allFinite();
  if (const auto problem = health_problem(config_.health, finite, x_.v, P_.diagonal().segment<3>(kRot),
                                          P_.diagonal().segment<3>(kPos), matched, residual)) {
    ++counters_.divergences;
    out.health = OdometryHealth::kDiverged;
    out.health_message = *problem + "; re-initialised at the last healthy pose";
    State s = last_healthy_;
    s.t = x_.t;
    s.v.setZero();
    start(s);
    trajectory_.assign(1, {x_.t, Pose3(x_.q, x_.p) * T_imu_base_});
  } else {
    out.health = OdometryHealth::kTracking;
    last_healthy_ = x_;
  }

  const Pose3 T_map_lidar = Pose3(x_.q, x_.p) * T_imu_lidar_;
  place_points(pts, [&](Time) { return T_map_lidar; }, out);
  if (out.health == OdometryHealth::kTracking) {
    std::vector<Eigen::Vector3d> add;
    add.reserve(scan.size());
    for (const auto& p : scan) add.push_back(T_map_lidar * p);
    map_.insert(add);
    if ((x_.p - last_trim_center_).norm() > 0.1 * config_.map_radius) {
      map_.remove_far(x_.p, config_.map_radius);
      last_trim_center_ = x_.p;
    }
  }

  std::vector<StampedPose> trajectory;
  for (const auto& s : trajectory_)
    if (trajectory.empty() || s.t > trajectory.back().t) trajectory.push_back(s);
    else if (s.t == trajectory.back().t) trajectory.back() = s;  // the corrected pose replaces the predicted
  out.trajectory = std::move(trajectory);
  out.stamp = x_.t;
  out.T_map_base = Pose3(x_.q, x_.p) * T_imu_base_;
  out.velocity = x_.v;
  out.angular_velocity = have_reading_ ? Eigen::Vector3d(reading_.sample.gyro - x_.bg) : Eigen::Vector3d::Zero();
  out.gyro_bias = x_.bg;
  out.accel_bias = x_.ba;
  out.pose_covariance = P_.topLeftCorner<6, 6>();
  out.matched_points = matched;
  out.mean_abs_residual_m = residual;
  out.counters = counters_;
  return out;
}

}  // namespace stepaside::lio
