#pragma once
// The cost terms of the TimedElasticBand as Ceres cost functors, in teb_local_planner's form:
// every bound is a linear hinge (penalties.h) with a margin penalty_epsilon, and a term of
// weight w enters Ceres' 0.5 sum r^2 as r = sqrt(2 w) e, so that the objective equals TEB's
// sum w e^2. A band pose is a parameter block (x, y, theta); a time step dt is a block of one
// holding log(dt): positive by construction, and a Levenberg-Marquardt step scales it by a
// factor instead of moving it by an amount that can cross zero (with dt itself, a step that
// shrinks a 0.2 s step to nearly nothing explodes the velocities, and LM rejects step after step).

#include <ceres/ceres.h>

#include <cmath>

namespace stepaside::planning::teb {

enum class Kinematics { kOmnidirectional, kDifferential };

/// Residual scale of a term of TEB weight w.
inline double scale(double weight) { return std::sqrt(2.0 * weight); }

/// Distance of v outside [lo + eps, hi - eps] (TEB penaltyBoundToInterval).
template <class T>
T outside(const T& v, double lo, double hi, double eps) {
  if (v < T(lo + eps)) return T(lo + eps) - v;
  if (v > T(hi - eps)) return v - T(hi - eps);
  return T(0.0);
}

/// Yaw change from a to b, wrapped to (-pi, pi].
template <class T>
T yaw_change(const T& a, const T& b) {
  using std::atan2, std::cos, std::sin;
  const T d = b - a;
  return atan2(sin(d), cos(d));
}

/// Velocity over one band segment, in the frame of its first pose. Omnidirectional: (vx, vy, wz).
/// Differential: (v, 0, wz), v the travelled distance per time, negative when it goes backward
/// (TEB's smooth sign: fast_sigmoid(100 * forward displacement)).
template <class T>
void segment_velocity(Kinematics model, const T* p1, const T* p2, const T& dt, T* v) {
  using std::abs, std::cos, std::sin, std::sqrt;
  const T dx = p2[0] - p1[0], dy = p2[1] - p1[1];
  const T c = cos(p1[2]), s = sin(p1[2]);
  const T forward = c * dx + s * dy;
  if (model == Kinematics::kOmnidirectional) {
    v[0] = forward / dt;
    v[1] = (c * dy - s * dx) / dt;
  } else {
    const T k = T(100.0) * forward;
    v[0] = sqrt(dx * dx + dy * dy + T(1e-12)) / dt * (k / (T(1.0) + abs(k)));
    v[1] = T(0.0);
  }
  v[2] = yaw_change(p1[2], p2[2]) / dt;
}

/// The limits and their residual scales, shared by the velocity and acceleration terms.
struct Limits {
  Kinematics model = Kinematics::kOmnidirectional;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  ///< per component (x, y, theta)
  double scale[3] = {0, 0, 0};
  double eps = 0.0;
};

/// Velocity bounds of one segment (TEB EdgeVelocity / EdgeVelocityHolonomic). Walking backward
/// is limited by its own bound and costs nothing more: that is all the relaxed model asks.
struct VelocityTerm {
  Limits limits;
  template <class T>
  bool operator()(const T* p1, const T* p2, const T* log_dt, T* r) const {
    using std::exp;
    T v[3];
    segment_velocity(limits.model, p1, p2, exp(log_dt[0]), v);
    for (int k = 0; k < 3; ++k) r[k] = T(limits.scale[k]) * outside(v[k], limits.lo[k], limits.hi[k], limits.eps);
    return true;
  }
};

/// Acceleration between two consecutive segments (TEB EdgeAcceleration*).
struct AccelerationTerm {
  Limits limits;
  template <class T>
  bool operator()(const T* p1, const T* p2, const T* p3, const T* log_dt1, const T* log_dt2, T* r) const {
    using std::exp;
    T v1[3], v2[3];
    const T dt1 = exp(log_dt1[0]), dt2 = exp(log_dt2[0]);
    segment_velocity(limits.model, p1, p2, dt1, v1);
    segment_velocity(limits.model, p2, p3, dt2, v2);
    const T span = dt1 + dt2;
    for (int k = 0; k < 3; ++k)
      r[k] = T(limits.scale[k]) * outside(T(2.0) * (v2[k] - v1[k]) / span, limits.lo[k], limits.hi[k], limits.eps);
    return true;
  }
};

/// Acceleration from the robot's current velocity into the first segment (EdgeAccelerationStart),
/// or from the last segment to a stop at the goal (EdgeAccelerationGoal).
struct EndAccelerationTerm {
  Limits limits;
  double velocity[3] = {0, 0, 0};  ///< the given velocity at the start (or the goal)
  bool at_goal = false;
  template <class T>
  bool operator()(const T* p1, const T* p2, const T* log_dt, T* r) const {
    using std::exp;
    T v[3];
    const T dt = exp(log_dt[0]);
    segment_velocity(limits.model, p1, p2, dt, v);
    for (int k = 0; k < 3; ++k) {
      const T change = at_goal ? T(velocity[k]) - v[k] : v[k] - T(velocity[k]);
      r[k] = T(limits.scale[k]) * outside(change / dt, limits.lo[k], limits.hi[k], limits.eps);
    }
    return true;
  }
};

/// The differential drive's non-holonomic condition (both poses tangent to one arc) and its
/// forward-drive penalty (TEB EdgeKinematicsDiffDrive).
struct DifferentialKinematicsTerm {
  double scale_nh = 0.0, scale_forward = 0.0;
  template <class T>
  bool operator()(const T* p1, const T* p2, T* r) const {
    using std::cos, std::sin;
    const T dx = p2[0] - p1[0], dy = p2[1] - p1[1];
    r[0] = T(scale_nh) * ((cos(p1[2]) + cos(p2[2])) * dy - (sin(p1[2]) + sin(p2[2])) * dx);
    const T forward = cos(p1[2]) * dx + sin(p1[2]) * dy;
    r[1] = T(scale_forward) * (forward < T(0.0) ? -forward : T(0.0));
    return true;
  }
};

/// Turning: each segment costs weight wz^2 dt, the integral of the squared yaw rate. With the
/// omnidirectional model nothing else ties a pose's heading to the motion (every bound is a
/// hinge, zero inside), so without it the headings between start and goal are whatever the last
/// solver step left: the command's yaw rate is noise, and a robot 1 cm off a corridor's centre
/// line rocked and stalled. The term says "do not turn unless the goal asks for it", which is
/// what the relaxed front-back constraint wants: walk backward or sideways instead.
struct TurningTerm {
  double scale = 0.0;
  template <class T>
  bool operator()(const T* p1, const T* p2, const T* log_dt, T* r) const {
    using std::exp;
    r[0] = T(scale) * yaw_change(p1[2], p2[2]) * exp(T(-0.5) * log_dt[0]);
    return true;
  }
};

/// Time optimality: each dt costs weight dt^2 (TEB EdgeTimeOptimal).
struct TimeTerm {
  double scale = 0.0;
  template <class T>
  bool operator()(const T* log_dt, T* r) const {
    using std::exp;
    r[0] = T(scale) * exp(log_dt[0]);
    return true;
  }
};

/// Pull of the band pose nearest a via-point of the global path toward it (TEB EdgeViaPoint).
struct ViaPointTerm {
  double point[2] = {0, 0};
  double scale = 0.0;

  template <class T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(scale) * (p[0] - T(point[0]));
    r[1] = T(scale) * (p[1] - T(point[1]));
    return true;
  }
};

}  // namespace stepaside::planning::teb
