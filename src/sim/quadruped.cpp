#include "sim/quadruped.hpp"

#include <algorithm>
#include <cmath>

namespace stepaside::sim {
namespace {

// Longest RK4 substep: well inside the stability region of the fastest lag (tau_accel), so a
// caller may step by any dt and still get an accurate, stable result.
constexpr double kMaxSubstep = 0.002;  // s

// Three equal first-order lags reach 95% of a step when rate * t = 6.2958 (solves
// e^-x (1 + x + x^2 / 2) = 0.05), so this is rate * fade_time.
constexpr double kEnvelopeRise = 6.2958;

// Below these the base counts as standing (command and actual motion alike): the gait fades
// out once the base has stopped, not the moment the command drops to zero.
constexpr double kStillSpeed = 0.01;    // m/s
constexpr double kStillYawRate = 0.02;  // rad/s

// Footfalls farther than this many widths from t contribute below 1e-13 of the jolt peak.
constexpr double kJoltReach = 8.0;

bool moving(const Command& c) {
  return std::hypot(c.vx, c.vy) > kStillSpeed || std::abs(c.wz) > kStillYawRate;
}

double radians(double deg) {
  return deg * M_PI / 180.0;
}

// A scalar signal with its first two time derivatives. The product follows the product rule,
// which gives the gait terms (envelope times oscillation) exact derivatives.
struct Jet {
  double f = 0.0, df = 0.0, ddf = 0.0;
};

Jet operator+(const Jet& a, const Jet& b) {
  return {a.f + b.f, a.df + b.df, a.ddf + b.ddf};
}

Jet operator*(const Jet& a, const Jet& b) {
  return {a.f * b.f, a.df * b.f + a.f * b.df, a.ddf * b.f + 2.0 * a.df * b.df + a.f * b.ddf};
}

// amplitude * sin(omega t + phase).
Jet sinusoid(double amplitude, double omega, double t, double phase) {
  const double s = std::sin(omega * t + phase), c = std::cos(omega * t + phase);
  return {amplitude * s, amplitude * omega * c, -amplitude * omega * omega * s};
}

// Foot-impact jolts. At each footfall t_k = k / (2 f) the trunk dips by the Gaussian
// -J w^2 exp(-u^2 / 2), u = (t - t_k) / w, whose second derivative J (1 - u^2) exp(-u^2 / 2)
// peaks at +J: the stance legs catching the trunk. A Gaussian displacement starts and ends at
// rest, so a jolt changes neither the vertical velocity nor the height trend.
Jet jolts(const GaitConfig& g, double t) {
  const double w = g.impact_width, J = g.impact_accel;
  Jet z;
  if (w <= 0.0 || J == 0.0) return z;
  const double footfalls_per_s = 2.0 * g.frequency;
  const double k_first = std::ceil((t - kJoltReach * w) * footfalls_per_s);
  const double k_last = std::floor((t + kJoltReach * w) * footfalls_per_s);
  for (double k = k_first; k <= k_last; k += 1.0) {
    const double tau = t - k / footfalls_per_s;
    const double u = tau / w;
    const double gauss = std::exp(-0.5 * u * u);
    z.f -= J * w * w * gauss;
    z.df += J * tau * gauss;
    z.ddf += J * (1.0 - u * u) * gauss;
  }
  return z;
}

struct BodyRates {
  Eigen::Vector3d omega, alpha;
};

// Body-frame angular velocity of R = Rz(yaw) Ry(pitch) Rx(roll) from the Euler angle rates,
// and its time derivative, differentiated term by term.
BodyRates body_rates(const Jet& roll, const Jet& pitch, const Jet& yaw) {
  const double sr = std::sin(roll.f), cr = std::cos(roll.f);
  const double sp = std::sin(pitch.f), cp = std::cos(pitch.f);
  const double dr = roll.df, dp = pitch.df, dy = yaw.df;
  BodyRates b;
  b.omega = {dr - dy * sp, dp * cr + dy * cp * sr, -dp * sr + dy * cp * cr};
  b.alpha = {
      roll.ddf - yaw.ddf * sp - dy * dp * cp,
      pitch.ddf * cr - dp * dr * sr + yaw.ddf * cp * sr - dy * dp * sp * sr + dy * dr * cp * cr,
      -pitch.ddf * sr - dp * dr * cr + yaw.ddf * cp * cr - dy * dp * sp * cr - dy * dr * cp * sr};
  return b;
}

}  // namespace

QuadrupedBase::QuadrupedBase(const BaseLimits& limits, const GaitConfig& gait, const Pose2& start,
                             Time t0)
    : limits_(limits), gait_(gait), t_(t0) {
  s_.x = start.x();
  s_.y = start.y();
  s_.yaw = start.yaw;
}

void QuadrupedBase::set_command(const Command& cmd) {
  cmd_.vx = std::clamp(cmd.vx, limits_.vx_min, limits_.vx_max);
  cmd_.vy = std::clamp(cmd.vy, -limits_.vy_max, limits_.vy_max);
  cmd_.wz = std::clamp(cmd.wz, -limits_.wz_max, limits_.wz_max);
}

QuadrupedBase::State QuadrupedBase::rate(const State& s, double target) const {
  const BaseLimits& l = limits_;
  State d;
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  d.x = c * s.v.x() - sn * s.v.y();
  d.y = sn * s.v.x() + c * s.v.y();
  d.yaw = s.w;
  // The first-order velocity lag asks for an acceleration; the limits clip it, and the actual
  // acceleration follows it with the short lag tau_accel, so it never jumps.
  const Eigen::Vector2d a_wanted(std::clamp((cmd_.vx - s.v.x()) / l.tau, -l.ax_max, l.ax_max),
                                 std::clamp((cmd_.vy - s.v.y()) / l.tau, -l.ay_max, l.ay_max));
  const double dw_wanted = std::clamp((cmd_.wz - s.w) / l.tau, -l.alpha_max, l.alpha_max);
  d.v = s.a;
  d.a = (a_wanted - s.a) / l.tau_accel;
  d.w = s.dw;
  d.dw = (dw_wanted - s.dw) / l.tau_accel;
  const double p = kEnvelopeRise / gait_.fade_time;
  d.lag = p * (Eigen::Vector3d(target, s.lag.x(), s.lag.y()) - s.lag);
  return d;
}

QuadrupedBase::State QuadrupedBase::advanced(const State& s, const State& ds, double h) {
  State r;
  r.x = s.x + h * ds.x;
  r.y = s.y + h * ds.y;
  r.yaw = s.yaw + h * ds.yaw;
  r.v = s.v + h * ds.v;
  r.a = s.a + h * ds.a;
  r.w = s.w + h * ds.w;
  r.dw = s.dw + h * ds.dw;
  r.lag = s.lag + h * ds.lag;
  return r;
}

void QuadrupedBase::step(double dt) {
  if (dt <= 0.0) return;
  const bool trotting = gait_.trot_in_place || moving(cmd_) || moving(velocity());
  const double target = trotting ? 1.0 : 0.0;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / kMaxSubstep)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const State k1 = rate(s_, target);
    const State k2 = rate(advanced(s_, k1, h / 2), target);
    const State k3 = rate(advanced(s_, k2, h / 2), target);
    const State k4 = rate(advanced(s_, k3, h), target);
    s_ = advanced(s_, k1, h / 6);
    s_ = advanced(s_, k2, h / 3);
    s_ = advanced(s_, k3, h / 3);
    s_ = advanced(s_, k4, h / 6);
  }
  s_.yaw = wrap_angle(s_.yaw);
  t_ += dt;
}

KinematicState QuadrupedBase::state() const {
  const GaitConfig& g = gait_;
  const double p = kEnvelopeRise / g.fade_time;
  const Eigen::Vector3d& l = s_.lag;
  const Jet env{l.z(), p * (l.y() - l.z()), p * p * (l.x() - 2.0 * l.y() + l.z())};

  const double omega = 2.0 * M_PI * g.frequency;
  const Jet roll = env * sinusoid(radians(g.roll_amp_deg), omega, t_, 0.0);
  const Jet pitch = env * sinusoid(radians(g.pitch_amp_deg), omega, t_, radians(g.pitch_phase_deg));
  // The bounce is lowest a quarter step after each footfall: mid-stance, legs most compressed.
  const Jet z = env * (sinusoid(-g.bounce, 2.0 * omega, t_, 0.0) + jolts(g, t_));
  const Jet yaw{s_.yaw, s_.w, s_.dw};

  KinematicState k;
  k.t = t_;
  k.T_world_base = Pose3(quaternion_from_rpy(roll.f, pitch.f, yaw.f),
                         Eigen::Vector3d(s_.x, s_.y, g.body_height + z.f));
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(s_.yaw).toRotationMatrix();
  // d/dt (R v) = R (a + w x v): the body-frame change plus the turning of the body frame.
  const Eigen::Vector2d a_world = R * (s_.a + s_.w * Eigen::Vector2d(-s_.v.y(), s_.v.x()));
  k.velocity << R * s_.v, z.df;
  k.acceleration << a_world, z.ddf;
  const BodyRates b = body_rates(roll, pitch, yaw);
  k.omega = b.omega;
  k.alpha = b.alpha;
  return k;
}

}  // namespace stepaside::sim
