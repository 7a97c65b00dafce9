#include "lio/pointwise_lio.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "lio/frame_points.hpp"
#include "lio/plane.hpp"
#include "lio/voxel_downsample.hpp"

namespace stepaside::lio {
namespace {

// Error-state layout.
constexpr int kRot = 0, kPos = 3, kVel = 6, kOmega = 9, kAcc = 12, kBg = 15, kBa = 18;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

PointwiseLio::PointwiseLio(const LioConfig& config)
    : config_(config),
      T_imu_lidar_(config.extrinsics.T_imu_lidar()),
      T_imu_base_(config.extrinsics.T_imu_base()),
      g_(0.0, 0.0, -config.gravity),
      gate_(config.imu),
      initializer_(config.init, config.gravity),
      map_(config.map) {
  if (!(config_.pointwise.group_duration > 0.0)) throw std::invalid_argument("group_duration must be positive");
  if (config_.pointwise.max_iterations < 1) throw std::invalid_argument("max_iterations must be at least 1");
  if (config_.pointwise.match.num_match_points < 3) throw std::invalid_argument("num_match_points must be at least 3");
  if (!(config_.lidar_meas_cov > 0.0 && config_.pointwise.gyro_meas_cov > 0.0 && config_.pointwise.accel_meas_cov > 0.0))
    throw std::invalid_argument("measurement variances must be positive");
  if (!(config_.gravity > 0.0)) throw std::invalid_argument("gravity must be positive");
  P_ = initial_covariance();
}

PointwiseLio::Cov PointwiseLio::initial_covariance() const {
  Vec d;
  const auto set = [&](int at, double std) { d.segment<3>(at).setConstant(std * std); };
  set(kRot, config_.initial.rotation);
  set(kPos, config_.initial.position);
  set(kVel, config_.initial.velocity);
  set(kOmega, 1.0);   // replaced by the first reading
  set(kAcc, 1.0);
  set(kBg, config_.initial.gyro_bias);
  set(kBa, config_.initial.accel_bias);
  return d.asDiagonal();
}

void PointwiseLio::start(const State& s, const Cov& P) {
  x_ = s;
  P_ = P;
  last_healthy_ = s;
  initialized_ = true;
  imu_seen_ = false;
  gate_.reset(s.t);
  while (!imu_buffer_.empty() && imu_buffer_.front().sample.stamp < s.t) imu_buffer_.pop_front();
}

void PointwiseLio::initialize(const Pose3& T_map_base, Time t, const Eigen::Vector3d& velocity) {
  const Pose3 T_map_imu = T_map_base * T_imu_base_.inverse();
  State s;
  s.t = t;
  s.q = T_map_imu.q;
  s.p = T_map_imu.t;
  s.v = velocity.allFinite() ? velocity : Eigen::Vector3d::Zero();
  s.a = -(s.q.conjugate() * g_);  // at rest until the first reading says otherwise
  start(s, initial_covariance());
}

void PointwiseLio::seed_map(const std::vector<Eigen::Vector3d>& points_map) { map_.insert(points_map); }

void PointwiseLio::push_imu(const ImuSample& sample) {
  const std::optional<ImuReading> r = gate_.accept(sample, counters_);
  if (!r) return;
  if (!initialized_) {
    if (const auto init = initializer_.add(*r)) {
      State s;
      s.t = init->t;
      s.q = init->q_map_imu;
      // The base origin at the map origin.
      s.p = -(s.q * T_imu_base_.t);
      s.bg = init->gyro_bias;
      s.ba = init->accel_bias;
      s.a = -(s.q.conjugate() * g_);
      start(s, initial_covariance());
    }
    return;
  }
  imu_buffer_.push_back(*r);
  // Without LiDAR frames the IMU must not pile up: past half a second it is applied at once.
  while (imu_buffer_.back().sample.stamp - imu_buffer_.front().sample.stamp > 0.5) {
    const ImuReading oldest = imu_buffer_.front();
    imu_buffer_.pop_front();
    if (oldest.sample.stamp < x_.t) continue;
    propagate(oldest.sample.stamp);
    update_imu(oldest);
  }
}

void PointwiseLio::propagate(Time t) {
  const double dt = t - x_.t;
  if (!(dt > 0.0)) return;
  const Eigen::Matrix3d R = x_.q.toRotationMatrix();
  // First-order error dynamics of the process model (the header's equations).
  Cov F = Cov::Identity();
  F.block<3, 3>(kRot, kRot) = so3_exp(-x_.w * dt).toRotationMatrix();
  F.block<3, 3>(kRot, kOmega) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(kPos, kVel) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(kVel, kRot) = -R * skew(x_.a) * dt;
  F.block<3, 3>(kVel, kAcc) = R * dt;
  P_ = F * P_ * F.transpose();
  for (int i = 0; i < 3; ++i) {
    P_(kOmega + i, kOmega + i) += config_.pointwise.gyro_process_noise * dt;
    P_(kAcc + i, kAcc + i) += config_.pointwise.accel_process_noise * dt;
    P_(kBg + i, kBg + i) += config_.gyro_bias_noise * dt;
    P_(kBa + i, kBa + i) += config_.accel_bias_noise * dt;
  }
  // The mean: w and a held, so a constant rate rotates exactly and a constant acceleration
  // (without rotation) integrates exactly.
  const Eigen::Vector3d acc = R * x_.a + g_;
  x_.p += x_.v * dt + 0.5 * acc * dt * dt;
  x_.v += acc * dt;
  x_.q = (x_.q * so3_exp(x_.w * dt)).normalized();
  x_.t = t;
}

void PointwiseLio::commit(const State& s, const Cov& P) {
  const bool finite = s.q.coeffs().allFinite() && s.p.allFinite() && s.v.allFinite() && s.w.allFinite() &&
                      s.a.allFinite() && s.bg.allFinite() && s.ba.allFinite() && P.allFinite();
  if (!finite) {
    ++counters_.rejected_updates;
    return;
  }
  x_ = s;
  P_ = 0.5 * (P + P.transpose());
}

void PointwiseLio::raise_variance(int index, double std) { P_(index, index) = std::max(P_(index, index), std * std); }

void PointwiseLio::update_imu(const ImuReading& r) {
  const Eigen::Vector3d w_m = r.sample.gyro, a_m = r.sample.accel;
  // A clipped axis says only that the truth is beyond the limit, by an unknown amount of the
  // order of the range itself (a foot impact clipped at 2 g may peak at 6 g). The random walk of
  // w and a (process noise tuned to follow a measured signal) would hold the state near the
  // limit and make the LiDAR fight it, so the axis's variance is raised to at least the range
  // squared: while it is clipped the LiDAR residuals alone carry it, as the model intends.
  for (int i = 0; i < 3; ++i) {
    if (!r.gyro_ok[i]) raise_variance(kOmega + i, config_.imu.gyro_saturation);
    if (!r.accel_ok[i]) raise_variance(kAcc + i, config_.imu.accel_saturation);
  }
  if (!imu_seen_) {
    // The output states start at the first reading (as Point-LIO starts them at the IMU mean).
    imu_seen_ = true;
    for (int i = 0; i < 3; ++i) {
      if (r.gyro_ok[i]) x_.w[i] = w_m[i] - x_.bg[i];
      if (r.accel_ok[i]) x_.a[i] = a_m[i] - x_.ba[i];
    }
  }
  // Rows for the unsaturated axes: w_m,i = w_i + b_g,i and a_m,i = a_i + b_a,i.
  int rows[6], m = 0;
  double y[6], var[6];
  for (int i = 0; i < 3; ++i)
    if (r.gyro_ok[i]) {
      rows[m] = i;
      y[m] = w_m[i] - x_.w[i] - x_.bg[i];
      var[m++] = config_.pointwise.gyro_meas_cov;
    }
  for (int i = 0; i < 3; ++i)
    if (r.accel_ok[i]) {
      rows[m] = 3 + i;
      y[m] = a_m[i] - x_.a[i] - x_.ba[i];
      var[m++] = config_.pointwise.accel_meas_cov;
    }
  if (m == 0) return;
  Eigen::Matrix<double, kDim, Eigen::Dynamic> PHt(kDim, m);
  for (int k = 0; k < m; ++k) {
    const int i = rows[k] % 3;
    const int s = rows[k] < 3 ? kOmega : kAcc, b = rows[k] < 3 ? kBg : kBa;
    PHt.col(k) = P_.col(s + i) + P_.col(b + i);
  }
  Eigen::MatrixXd S(m, m);
  for (int k = 0; k < m; ++k) {
    const int i = rows[k] % 3;
    const int s = rows[k] < 3 ? kOmega : kAcc, b = rows[k] < 3 ? kBg : kBa;
    S.row(k) = PHt.row(s + i) + PHt.row(b + i);
    S(k, k) += var[k];
  }
  const Eigen::Map<const Eigen::VectorXd> yv(y, m);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  const Eigen::MatrixXd K = PHt * ldlt.solve(Eigen::MatrixXd::Identity(m, m));
  const Vec dx = K * yv;
  State s = x_;
  s.q = (s.q * so3_exp(dx.segment<3>(kRot))).normalized();
  s.p += dx.segment<3>(kPos);
  s.v += dx.segment<3>(kVel);
  s.w += dx.segment<3>(kOmega);
  s.a += dx.segment<3>(kAcc);
  s.bg += dx.segment<3>(kBg);
  s.ba += dx.segment<3>(kBa);
  commit(s, P_ - K * PHt.transpose());
}

int PointwiseLio::update_points(const FramePoints& pts, const std::vector<std::size_t>& group,
                                double& abs_residual_sum) {
  const Time t_g = x_.t;
  const Eigen::Matrix3d R0 = x_.q.toRotationMatrix();
  // Association at the prior: each point placed with the state carried to its own time.
  matches_.clear();
  for (const std::size_t j : group) {
    const double dt = pts.time[j] - t_g;
    const Eigen::Vector3d p_imu = T_imu_lidar_ * pts.lidar[j];
    const Eigen::Vector3d p_at = so3_exp(x_.w * dt) * p_imu;  // in the IMU frame at t_g
    const Eigen::Vector3d q = R0 * p_at + x_.p + x_.v * dt;
    map_.knn(q, config_.pointwise.match.num_match_points, neighbors_);
    if (static_cast<int>(neighbors_.size()) < config_.pointwise.match.num_match_points) continue;
    const auto plane = fit_plane(neighbors_, config_.pointwise.match.plane_thr);
    if (!plane) continue;
    const double r = plane->distance(q);
    const double range = pts.lidar[j].norm();
    if (std::abs(r) > config_.pointwise.match.max_residual || !(range > config_.pointwise.match.match_s * r * r)) continue;
    matches_.push_back({p_imu, dt, range, plane->normal, plane->offset});
    abs_residual_sum += std::abs(r);
  }
  if (matches_.empty()) return 0;

  // Iterated update. With H nonzero only in the pose block (rotation, position), the update
  // lives in 6 dimensions: Lambda = H^T R^-1 H and b = H^T R^-1 r are 6x6 and 6x1, and by the
  // Woodbury identity P+ = P - A M A^T with A = P[:, pose], M = Lambda (I + P_pose Lambda)^-1.
  // Each iteration minimises |dx|^2_{P^-1} + |r + H (dx - dx_i)|^2_{R^-1} about the prior:
  //   dx = P+[:, pose] (Lambda dx_i,pose - b).
  const State x0 = x_;
  const Eigen::Matrix<double, kDim, 6> A = P_.leftCols<6>();
  const Eigen::Matrix<double, 6, 6> P66 = A.topRows<6>();
  const double inv_var = 1.0 / config_.lidar_meas_cov;
  State x = x0;
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> d6 = Eigen::Matrix<double, 6, 1>::Zero();  // x - x0, pose block
  for (int it = 0; it < config_.pointwise.max_iterations; ++it) {
    const Eigen::Matrix3d R = x.q.toRotationMatrix();
    Eigen::Matrix<double, 6, 6> L = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (const Match& mt : matches_) {
      const Eigen::Vector3d p_at = so3_exp(x.w * mt.dt) * mt.p_imu;
      const double r = mt.normal.dot(R * p_at + x.p + x.v * mt.dt) + mt.offset;
      // q(dtheta, dp) = R exp(dtheta) p_at + p + dp + v dt: dr/dtheta = (p_at x R^T n)^T, dr/dp = n^T.
      Eigen::Matrix<double, 6, 1> J;
      J << p_at.cross(R.transpose() * mt.normal), mt.normal;
      L.noalias() += inv_var * J * J.transpose();
      b.noalias() += inv_var * r * J;
    }
    M = L * (Eigen::Matrix<double, 6, 6>::Identity() + P66 * L).inverse();
    const Eigen::Matrix<double, kDim, 6> P_pose = A - A * (M * P66);
    const Vec dx = P_pose * (L * d6 - b);
    State next = x0;
    next.q = (x0.q * so3_exp(dx.segment<3>(kRot))).normalized();
    next.p += dx.segment<3>(kPos);
    next.v += dx.segment<3>(kVel);
    next.w += dx.segment<3>(kOmega);
    next.a += dx.segment<3>(kAcc);
    next.bg += dx.segment<3>(kBg);
    next.ba += dx.segment<3>(kBa);
    const Eigen::Matrix<double, 6, 1> change = dx.head<6>() - d6;
    d6 = dx.head<6>();
    x = next;
    if (change.head<3>().norm() < 1e-6 && change.tail<3>().norm() < 1e-5) break;
  }
  commit(x, P_ - A * M * A.transpose());
  return static_cast<int>(matches_.size());
}

OdometryFrame PointwiseLio::push_frame(const PointFrame& frame) {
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

  // The points that update the filter: one per leaf, spread over the frame, taken in time order.
  selector_.select(pts.lidar, pts.time, config_.scan_leaf_size, selected_);
  std::stable_sort(selected_.begin(), selected_.end(),
                   [&](std::size_t a, std::size_t b) { return pts.time[a] < pts.time[b]; });

  snapshots_.clear();
  snapshots_.push_back(x_);
  const bool map_was_empty = map_.empty();
  int matched = 0;
  double abs_residual_sum = 0.0;
  std::size_t next = 0;
  while (true) {
    const bool imu_due = !imu_buffer_.empty() && imu_buffer_.front().sample.stamp <= t_end;
    const bool points_due = next < selected_.size();
    if (!imu_due && !points_due) break;
    if (imu_due && (!points_due || imu_buffer_.front().sample.stamp <= pts.time[selected_[next]])) {
      const ImuReading r = imu_buffer_.front();
      imu_buffer_.pop_front();
      if (r.sample.stamp < x_.t) {
        ++counters_.imu_out_of_order;
        continue;
      }
      propagate(r.sample.stamp);
      update_imu(r);
    } else {
      const Time t0 = pts.time[selected_[next]];
      group_.clear();
      // A group ends at the duration or at the next IMU sample, whichever comes first.
      const Time limit = imu_buffer_.empty() ? t0 + config_.pointwise.group_duration
                                             : std::min(t0 + config_.pointwise.group_duration, imu_buffer_.front().sample.stamp);
      while (next < selected_.size() && (group_.empty() || pts.time[selected_[next]] < limit))
        group_.push_back(selected_[next++]);
      propagate(t0);
      if (!map_was_empty) matched += update_points(pts, group_, abs_residual_sum);
    }
    snapshots_.push_back(x_);
  }
  propagate(t_end);
  snapshots_.push_back(x_);

  const double mean_residual = matched > 0 ? abs_residual_sum / matched : 0.0;
  const bool finite = x_.q.coeffs().allFinite() && x_.p.allFinite() && x_.v.allFinite() && P_.allFinite();
  if (const auto problem = health_problem(config_.health, finite, x_.v, P_.diagonal().segment<3>(kRot),
                                          P_.diagonal().segment<3>(kPos), matched, mean_residual)) {
    ++counters_.divergences;
    out.health = OdometryHealth::kDiverged;
    out.health_message = *problem + "; re-initialised at the last healthy pose";
    State s = last_healthy_;
    s.t = x_.t;
    s.v.setZero();
    start(s, initial_covariance());
    snapshots_.assign(1, x_);
  } else {
    out.health = OdometryHealth::kTracking;
    last_healthy_ = x_;
  }

  // Every kept point deskewed with the state at its own time: the last snapshot before it,
  // carried on at constant w and v. Within a millisecond w dt is a few milliradians, so the
  // first-order rotation I + [w dt]x is exact to well below a millimetre.
  rotations_.resize(snapshots_.size());
  for (std::size_t k = 0; k < snapshots_.size(); ++k) rotations_[k] = snapshots_[k].q.toRotationMatrix();
  std::size_t cursor = 0;
  const auto snapshot_before = [&](Time t) {
    // Points come nearly in time order: step the cursor, search only when it jumps.
    if (!(snapshots_[cursor].t <= t && (cursor + 1 == snapshots_.size() || t < snapshots_[cursor + 1].t))) {
      const auto it = std::upper_bound(snapshots_.begin(), snapshots_.end(), t,
                                       [](Time v, const State& s) { return v < s.t; });
      cursor = it == snapshots_.begin() ? 0 : static_cast<std::size_t>(it - snapshots_.begin()) - 1;
    }
    return cursor;
  };
  const auto deskew = [&](std::size_t j, Eigen::Vector3d* origin) {
    const std::size_t k = snapshot_before(pts.time[j]);
    const State& s = snapshots_[k];
    const double dt = pts.time[j] - s.t;
    const Eigen::Vector3d w_dt = s.w * dt, p_imu = T_imu_lidar_ * pts.lidar[j];
    const Eigen::Vector3d shift = s.p + s.v * dt;
    if (origin) *origin = rotations_[k] * (T_imu_lidar_.t + w_dt.cross(T_imu_lidar_.t)) + shift;
    return Eigen::Vector3d(rotations_[k] * (p_imu + w_dt.cross(p_imu)) + shift);
  };
  out.points.resize(pts.size());
  out.origins.resize(pts.size());
  out.source_index = pts.index;
  out.labels = pts.label;
  for (std::size_t j = 0; j < pts.size(); ++j) {
    Eigen::Vector3d origin;
    out.points[j] = deskew(j, &origin).cast<float>();
    out.origins[j] = origin.cast<float>();
  }

  // Map update with the deskewed update points, then the radius trim (only every few metres:
  // it walks the whole map).
  if (out.health == OdometryHealth::kTracking) {
    for (const std::size_t j : selected_) map_.insert(deskew(j, nullptr));
    if ((x_.p - last_trim_center_).norm() > 0.1 * config_.map_radius) {
      map_.remove_far(x_.p, config_.map_radius);
      last_trim_center_ = x_.p;
    }
  }

  out.trajectory.reserve(snapshots_.size());
  for (const State& s : snapshots_)
    if (out.trajectory.empty() || s.t > out.trajectory.back().t)
      out.trajectory.push_back({s.t, Pose3(s.q, s.p) * T_imu_base_});
  out.stamp = x_.t;
  out.T_map_base = Pose3(x_.q, x_.p) * T_imu_base_;
  out.velocity = x_.v;
  out.angular_velocity = x_.w;
  out.gyro_bias = x_.bg;
  out.accel_bias = x_.ba;
  out.pose_covariance = P_.topLeftCorner<6, 6>();
  out.matched_points = matched;
  out.mean_abs_residual_m = mean_residual;
  out.counters = counters_;
  return out;
}

}  // namespace stepaside::lio
