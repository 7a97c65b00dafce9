#include "planning/teb_band.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "planning/teb_obstacle_term.hpp"
#include "planning/teb_people_term.hpp"

namespace stepaside::planning {
namespace {

// The shortest time step a band keeps (a zero one would be an infinite velocity).
constexpr double kMinTimeStep = 0.01;
// Pruning looks for the robot's new position among this many leading poses (TEB uses 10).
constexpr int kPruneLookahead = 10;
// fit_time_steps lengthens an offending step by this factor per pass, and gives up (leaving
// the rest to the solver) after this many passes.
constexpr double kSlowDown = 1.05;
constexpr int kMaxFitPasses = 2000;

teb::Limits limits(teb::Kinematics model, const double lo[3], const double hi[3], const double weight[3],
                   double eps) {
  teb::Limits l;
  l.model = model;
  for (int k = 0; k < 3; ++k) {
    l.lo[k] = lo[k];
    l.hi[k] = hi[k];
    l.scale[k] = teb::scale(weight[k]);
  }
  l.eps = eps;
  return l;
}

// True if v is outside the hinge-free interval of component k.
bool violates(const teb::Limits& l, int k, double v) { return v < l.lo[k] + l.eps || v > l.hi[k] - l.eps; }

}  // namespace

teb::Kinematics kinematics_of(const std::string& name) {
  if (name == "omnidirectional") return teb::Kinematics::kOmnidirectional;
  if (name == "differential") return teb::Kinematics::kDifferential;
  throw std::invalid_argument("TebConfig.kinematics: '" + name +
                              "' is neither \"omnidirectional\" nor \"differential\"");
}

TebBand::TebBand(const TebConfig& config, teb::Kinematics model)
    : config_(config),
      model_(model),
      footprint_(teb::footprint_of(config)) {
  const TebConfig& c = config_;
  const bool omni = model_ == teb::Kinematics::kOmnidirectional;
  // The differential model has no vy: its bound would only fight the non-holonomic term.
  const double vy = omni ? c.max_vel_y : 0.0;
  const double v_lo[3] = {-c.max_vel_x_backwards, -vy, -c.max_vel_theta};
  const double v_hi[3] = {c.max_vel_x, vy, c.max_vel_theta};
  const double v_w[3] = {c.weight_max_vel_x, omni ? c.weight_max_vel_y : 0.0, c.weight_max_vel_theta};
  velocity_limits_ = limits(model_, v_lo, v_hi, v_w, c.penalty_epsilon);
  const double ay = omni ? c.acc_lim_y : 0.0;
  const double a_lo[3] = {-c.acc_lim_x, -ay, -c.acc_lim_theta};
  const double a_hi[3] = {c.acc_lim_x, ay, c.acc_lim_theta};
  const double a_w[3] = {c.weight_acc_lim_x, omni ? c.weight_acc_lim_y : 0.0, c.weight_acc_lim_theta};
  acceleration_limits_ = limits(model_, a_lo, a_hi, a_w, c.penalty_epsilon);
  if (!omni) {  // the zero-width y interval must not count as violated at vy = 0
    velocity_limits_.lo[1] = acceleration_limits_.lo[1] = -c.penalty_epsilon;
    velocity_limits_.hi[1] = acceleration_limits_.hi[1] = c.penalty_epsilon;
  }
}

double TebBand::time_of(int i) const {
  double t = 0.0;
  for (int k = 0; k < i; ++k) t += dts_[k];
  return t;
}

double TebBand::total_time() const { return time_of(static_cast<int>(dts_.size())); }

Command TebBand::segment_velocity(int i) const {
  double v[3];
  teb::segment_velocity(model_, poses_[i].data(), poses_[i + 1].data(), dts_[i], v);
  return {v[0], v[1], v[2]};
}

Command TebBand::velocity_at(double t) const {
  const int segments = static_cast<int>(dts_.size());
  double start = 0.0;  // of segment i
  for (int i = 0; i < segments; ++i) {
    const double middle = start + 0.5 * dts_[i];
    if (t <= middle || i + 1 == segments) {
      if (i == 0 || t >= middle) return segment_velocity(i);
      const double previous_middle = start - 0.5 * dts_[i - 1];
      const double s = (t - previous_middle) / (middle - previous_middle);
      const Command a = segment_velocity(i - 1), b = segment_velocity(i);
      return {a.vx + s * (b.vx - a.vx), a.vy + s * (b.vy - a.vy), a.wz + s * (b.wz - a.wz)};
    }
    start += dts_[i];
  }
  return {};
}

void TebBand::initialise(const Pose2& start, const Command& velocity, const Pose2& goal,
                         std::span<const Eigen::Vector2d> corners) {
  poses_.clear();
  dts_.clear();
  std::vector<Eigen::Vector2d> points{start.t};
  for (const Eigen::Vector2d& c : corners) points.push_back(c);
  points.push_back(goal.t);
  double length = 0.0;
  for (size_t k = 1; k < points.size(); ++k) length += (points[k] - points[k - 1]).norm();

  // Positions about max_vel_x * dt_ref apart along the corners, fewer if that makes too many
  // (each corner adds at most one to length / spacing).
  const int corner_count = static_cast<int>(points.size());
  const double spacing = std::max(config_.max_vel_x * config_.dt_ref,
                                  length / std::max(1, config_.max_samples - 2 * corner_count));
  std::vector<Eigen::Vector2d> positions{start.t};
  std::vector<double> travel;  // direction of the piece ending at each position
  for (size_t k = 1; k < points.size(); ++k) {
    const Eigen::Vector2d d = points[k] - points[k - 1];
    if (d.norm() < 1e-9) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing)));
    for (int m = 1; m <= pieces; ++m) {
      positions.push_back(points[k - 1] + d * (static_cast<double>(m) / pieces));
      travel.push_back(std::atan2(d.y(), d.x()));
    }
  }
  if (positions.size() == 1) positions.push_back(goal.t);  // a turn on the spot

  if (model_ == teb::Kinematics::kDifferential && !travel.empty()) {
    // Face the way, drive, face the goal heading (TEB without allow_init_with_backwards_motion).
    poses_.push_back({start.x(), start.y(), start.yaw});
    poses_.push_back({start.x(), start.y(), travel.front()});
    for (size_t k = 1; k < positions.size(); ++k)
      poses_.push_back({positions[k].x(), positions[k].y(), travel[k - 1]});
    poses_.push_back({goal.x(), goal.y(), goal.yaw});
  } else {
    // Nothing says an omnidirectional robot should face where it goes: it turns evenly.
    const double yaw_span = wrap_angle(goal.yaw - start.yaw);
    double along = 0.0;
    for (size_t k = 0; k < positions.size(); ++k) {
      if (k > 0) along += (positions[k] - positions[k - 1]).norm();
      const double f = k + 1 == positions.size() ? 1.0 : (length > 1e-9 ? along / length : 0.0);
      poses_.push_back({positions[k].x(), positions[k].y(), wrap_angle(start.yaw + f * yaw_span)});
    }
    poses_.back() = {goal.x(), goal.y(), goal.yaw};
  }
  dts_.assign(poses_.size() - 1, kMinTimeStep);
  fit_time_steps(velocity);
}

void TebBand::fit_time_steps(const Command& velocity) {
  const teb::Limits& vl = velocity_limits_;
  const teb::Limits& al = acceleration_limits_;
  const int segments = static_cast<int>(dts_.size());
  // Velocities are displacement / dt: start from the fastest step each velocity bound allows.
  std::vector<std::array<double, 3>> unit(segments);  // segment velocity at dt = 1
  for (int i = 0; i < segments; ++i) {
    teb::segment_velocity(model_, poses_[i].data(), poses_[i + 1].data(), 1.0, unit[i].data());
    double dt = kMinTimeStep;
    for (int k = 0; k < 3; ++k) {
      const double bound = unit[i][k] >= 0.0 ? vl.hi[k] - vl.eps : -(vl.lo[k] + vl.eps);
      if (bound > 0.0) dt = std::max(dt, std::abs(unit[i][k]) / bound);
    }
    dts_[i] = dt;
  }
  const double v0[3] = {velocity.vx, model_ == teb::Kinematics::kDifferential ? 0.0 : velocity.vy, velocity.wz};
  const auto v = [&](int i, int k) { return unit[i][k] / dts_[i]; };
  // Then slow down whichever side of each acceleration is faster until none is too large: a
  // trapezoidal profile, built by local repairs.
  for (int pass = 0; pass < kMaxFitPasses; ++pass) {
    bool changed = false;
    for (int k = 0; k < 3; ++k) {
      if (violates(al, k, (v(0, k) - v0[k]) / dts_[0])) {
        dts_[0] *= kSlowDown;
        changed = true;
      }
      for (int i = 0; i + 1 < segments; ++i) {
        if (violates(al, k, 2.0 * (v(i + 1, k) - v(i, k)) / (dts_[i] + dts_[i + 1]))) {
          dts_[std::abs(v(i + 1, k)) > std::abs(v(i, k)) ? i + 1 : i] *= kSlowDown;
          changed = true;
        }
      }
      if (violates(al, k, -v(segments - 1, k) / dts_[segments - 1])) {
        dts_[segments - 1] *= kSlowDown;
        changed = true;
      }
    }
    if (!changed) break;
  }
}

void TebBand::prune(const Pose2& start, const Pose2& goal) {
  // The pose nearest the robot among the first few: everything before it has been passed.
  // Nearest in time at the limits, heading included: TEB compares positions only, and then a
  // turn on the spot (every pose at one position) is never pruned; a lagged base that has
  // turned past the band's first poses is sent turning back to them, and the differential
  // band rocks in place (the V-turn oscillation of reference 1.3, #338).
  const int look = std::min<int>(kPruneLookahead, size() - 1);
  const double v = std::max(config_.max_vel_x, 1e-6), w = std::max(config_.max_vel_theta, 1e-6);
  int nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < look; ++i) {
    const double d = std::max(std::hypot(poses_[i][0] - start.x(), poses_[i][1] - start.y()) / v,
                              std::abs(wrap_angle(poses_[i][2] - start.yaw)) / w);
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  nearest = std::min(nearest, std::max(0, size() - config_.min_samples));
  poses_.erase(poses_.begin(), poses_.begin() + nearest);
  dts_.erase(dts_.begin(), dts_.begin() + nearest);
  poses_.front() = {start.x(), start.y(), start.yaw};
  poses_.back() = {goal.x(), goal.y(), goal.yaw};
}

void TebBand::resize() {
  const double upper = config_.dt_ref + config_.dt_hysteresis, lower = config_.dt_ref - config_.dt_hysteresis;
  for (int pass = 0; pass < 100; ++pass) {
    bool changed = false;
    for (size_t i = 0; i < dts_.size(); ++i) {
      if (dts_[i] > upper && size() < config_.max_samples) {
        const auto& a = poses_[i];
        const auto& b = poses_[i + 1];
        const std::array<double, 3> mid = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]),
                                           wrap_angle(a[2] + 0.5 * wrap_angle(b[2] - a[2]))};
        dts_[i] *= 0.5;
        poses_.insert(poses_.begin() + static_cast<long>(i) + 1, mid);
        dts_.insert(dts_.begin() + static_cast<long>(i) + 1, dts_[i]);
        ++i;  // both halves are at most the old step: no need to look at them again this pass
        changed = true;
      } else if (dts_[i] < lower && size() > config_.min_samples && dts_.size() >= 2) {
        // Merge with the next step by dropping the pose between them; the last step merges
        // backward, since the goal pose stays.
        const size_t j = i + 1 < dts_.size() ? i : i - 1;
        dts_[j] += dts_[j + 1];
        dts_.erase(dts_.begin() + static_cast<long>(j) + 1);
        poses_.erase(poses_.begin() + static_cast<long>(j) + 1);
        changed = true;
      }
    }
    if (!changed) break;
  }
}

bool TebBand::solve(const Command& velocity, const TebScene& scene, double obstacle_multiplier) {
  const TebConfig& c = config_;
  ceres::Problem problem;
  const int n = size();
  for (int i = 0; i < n; ++i) problem.AddParameterBlock(poses_[i].data(), 3);
  problem.SetParameterBlockConstant(poses_.front().data());
  problem.SetParameterBlockConstant(poses_.back().data());
  // The solver sees log(dt) (teb_terms.hpp), which needs no bounds.
  std::vector<double> log_dts(dts_.size());
  for (size_t i = 0; i < dts_.size(); ++i) {
    log_dts[i] = std::log(dts_[i]);
    problem.AddParameterBlock(&log_dts[i], 1);
  }

  for (int i = 0; i + 1 < n; ++i) {
    double* p1 = poses_[i].data();
    double* p2 = poses_[i + 1].data();
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<teb::VelocityTerm, 3, 3, 3, 1>(new teb::VelocityTerm{velocity_limits_}),
        nullptr, p1, p2, &log_dts[i]);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<teb::TimeTerm, 1, 1>(new teb::TimeTerm{teb::scale(c.weight_optimaltime)}),
        nullptr, &log_dts[i]);
    if (model_ == teb::Kinematics::kOmnidirectional && c.weight_turning > 0.0) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<teb::TurningTerm, 1, 3, 3, 1>(
                                   new teb::TurningTerm{teb::scale(c.weight_turning)}),
                               nullptr, p1, p2, &log_dts[i]);
    }
    if (model_ == teb::Kinematics::kDifferential) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<teb::DifferentialKinematicsTerm, 2, 3, 3>(
                                   new teb::DifferentialKinematicsTerm{teb::scale(c.weight_kinematics_nh),
                                                                       teb::scale(c.weight_kinematics_forward_drive)}),
                               nullptr, p1, p2);
    }
    if (i + 2 < n) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<teb::AccelerationTerm, 3, 3, 3, 3, 1, 1>(
                                   new teb::AccelerationTerm{acceleration_limits_}),
                               nullptr, p1, p2, poses_[i + 2].data(), &log_dts[i], &log_dts[i + 1]);
    }
  }
  auto* start = new teb::EndAccelerationTerm{acceleration_limits_, {velocity.vx, velocity.vy, velocity.wz}, false};
  if (model_ == teb::Kinematics::kDifferential) start->velocity[1] = 0.0;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<teb::EndAccelerationTerm, 3, 3, 3, 1>(start), nullptr,
                           poses_[0].data(), poses_[1].data(), &log_dts[0]);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<teb::EndAccelerationTerm, 3, 3, 3, 1>(
                               new teb::EndAccelerationTerm{acceleration_limits_, {0, 0, 0}, true}),
                           nullptr, poses_[n - 2].data(), poses_[n - 1].data(), &log_dts[n - 2]);

  if (scene.field) {
    for (int i = 1; i + 1 < n; ++i) {
      problem.AddResidualBlock(
          new teb::ObstacleTerm(*scene.field, footprint_, c.min_obstacle_dist + c.penalty_epsilon,
                                c.inflation_dist,
                                teb::scale(c.weight_obstacle * obstacle_multiplier),
                                teb::scale(c.weight_inflation * obstacle_multiplier)),
          nullptr, poses_[i].data());
    }
  }
  // Each person where it is predicted to be when the band reaches the pose, the time fixed for
  // this round (as TEB's dynamic obstacle edge does); all of a pose's people in one block.
  const teb::PersonHinges hinges{c.person_uncertainty_sigmas, c.min_person_dist + c.penalty_epsilon,
                                 c.person_inflation_dist, teb::scale(c.weight_dynamic_obstacle * obstacle_multiplier),
                                 teb::scale(c.weight_dynamic_obstacle_inflation * obstacle_multiplier)};
  double t = scene.now;
  for (int i = 1; i + 1 < n; ++i) {
    t += dts_[i - 1];
    const Eigen::Vector2d p(poses_[i][0], poses_[i][1]);
    std::vector<teb::PersonAtPose> near;
    for (const PredictedPerson& person : scene.people) {
      if (!predicted_until(person, t, c.person_prediction_extension)) continue;
      const perception::PositionPrediction at = predicted_at(person, t);
      if ((p - at.mean).norm() > c.person_cutoff_dist) continue;
      near.push_back({{at.mean.x(), at.mean.y()},
                      {at.covariance(0, 0), at.covariance(0, 1), at.covariance(1, 1)}});
    }
    if (!near.empty()) problem.AddResidualBlock(new teb::PeopleTerm(std::move(near), hinges), nullptr, poses_[i].data());
  }
  // Each via-point pulls the interior pose nearest to it, searched forward from the previous
  // via-point's pose so that the band follows the path in order (TEB's association).
  int from = 1;
  for (const Eigen::Vector2d& via : scene.via_points) {
    if (n < 3) break;
    int best = from;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = from; i + 1 < n; ++i) {
      const double d = std::hypot(poses_[i][0] - via.x(), poses_[i][1] - via.y());
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    from = best;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<teb::ViaPointTerm, 2, 3>(
                                 new teb::ViaPointTerm{{via.x(), via.y()}, teb::scale(c.weight_viapoint)}),
                             nullptr, poses_[best].data());
  }

  ceres::Solver::Options options;
  options.max_num_iterations = c.no_inner_iterations;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  options.initial_trust_region_radius = c.initial_trust_region_radius;
  options.min_lm_diagonal = c.min_lm_diagonal;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (summary.termination_type == ceres::CONVERGENCE || summary.final_cost < summary.initial_cost) stalled_ = false;
  bool finite = true;
  for (auto& p : poses_) {
    finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    p[2] = wrap_angle(p[2]);
  }
  for (size_t i = 0; i < dts_.size(); ++i) {
    dts_[i] = std::exp(log_dts[i]);
    finite = finite && std::isfinite(dts_[i]);
    dts_[i] = std::max(dts_[i], kMinTimeStep);
  }
  return finite && summary.IsSolutionUsable();
}

bool TebBand::optimise(const Command& velocity, const TebScene& scene) {
  if (size() < 2) return false;
  double multiplier = 1.0;
  bool ok = true;
  stalled_ = true;
  for (int outer = 0; outer < config_.no_outer_iterations && ok; ++outer) {
    resize();
    ok = solve(velocity, scene, multiplier);
    multiplier *= config_.weight_adapt_factor;
  }
  return ok;
}

}  // namespace stepaside::planning
