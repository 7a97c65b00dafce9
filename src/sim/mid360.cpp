#include "sim/mid360.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "sim/octants.hpp"

namespace stepaside::sim {
namespace {

// Scan pattern (docs/simulator.md, "MID360 pattern"). Point k belongs to line k mod 4 and is
// emitted at t = k / points_per_second. Each line turns in azimuth at kTurnsPerSecond, the four
// lines a quarter turn apart; elevation follows a triangle wave between the limits with
// kElevationCyclesPerTurn cycles per azimuth turn. That ratio is 6 + golden ratio: at a fixed
// azimuth the elevation phase advances by frac(ratio) = 1/phi cycles per turn, the most
// irrational rotation, so the pattern never repeats and its gaps close as evenly as possible.
// The per-line elevation phases put the four lines 1/8 cycle apart at any azimuth, so that in
// each turn they sample four evenly spaced elevations there. The turn rate is an irrational
// multiple of the point rate (35 sqrt 2, about 49.5 turns/s), so azimuths never repeat either:
// with a rational one, every point would fall on a fixed set of azimuth columns.
constexpr int kLines = 4;
constexpr double kTurnsPerSecond = 35.0 * 1.4142135623730951;
constexpr double kGoldenRatio = 1.6180339887498949;
constexpr double kElevationCyclesPerTurn = 6.0 + kGoldenRatio;
constexpr double kLinePhaseStep = kElevationCyclesPerTurn / kLines + 1.0 / (2 * kLines);

// Livox reflectivity: 0..150 maps diffuse targets of 0..100 % albedo (151..255: retroreflectors).
constexpr double kDiffuseFullScale = 150.0;
// Near range_max the return weakens beyond what the driver's range compensation recovers.
constexpr double kFarFade = 0.3;

constexpr double kDegToRad = M_PI / 180.0;

double frac(double x) { return x - std::floor(x); }

// Pattern phases of point k, unwrapped: azimuth in turns, elevation in triangle-wave cycles.
struct Phases {
  double azimuth;
  double elevation;
};

Phases phases_at(std::uint64_t k, double points_per_second) {
  const int line = static_cast<int>(k % kLines);
  const double turns = kTurnsPerSecond * (static_cast<double>(k) / points_per_second);
  return {turns + line / double(kLines), kElevationCyclesPerTurn * turns + line * kLinePhaseStep};
}

struct Beam {
  double azimuth;    ///< rad, in [0, 2 pi)
  double elevation;  ///< rad
};

Beam beam_at(std::uint64_t k, const Mid360Config& config) {
  const Phases phases = phases_at(k, config.points_per_second);
  const double triangle = 1.0 - std::abs(2.0 * frac(phases.elevation) - 1.0);  // 0 -> 1 -> 0
  const double span = config.elevation_max_deg - config.elevation_min_deg;
  return {2.0 * M_PI * frac(phases.azimuth),
          (config.elevation_min_deg + span * triangle) * kDegToRad};
}

// The beams of one line, point after point (k, k + 4, ...). Between two reversals of the
// elevation sweep both beam angles grow by fixed steps, so their cosines and sines are carried
// forward by a rotation instead of trigonometric calls for every point; at each reversal they
// are recomputed from the pattern, which also keeps rounding from accumulating.
class LineWalker {
 public:
  LineWalker(const Mid360Config& config, std::uint64_t k) : config_(config) {
    const double turns_per_step = kTurnsPerSecond * kLines / config.points_per_second;
    const double az_step = 2.0 * M_PI * turns_per_step;
    const double el_step = 2.0 * (config.elevation_max_deg - config.elevation_min_deg) * kDegToRad *
                           kElevationCyclesPerTurn * turns_per_step;  // on a rising half-cycle
    az_step_ = {std::cos(az_step), std::sin(az_step)};
    el_step_ = {std::cos(el_step), std::sin(el_step)};
    k_ = k;
    sync();
  }

  /// Unit beam direction and the unit tangents along increasing azimuth and elevation.
  Eigen::Vector3d direction() const { return {ce_ * ca_, ce_ * sa_, se_}; }
  Eigen::Vector3d azimuth_tangent() const { return {-sa_, ca_, 0.0}; }
  Eigen::Vector3d elevation_tangent() const { return {-se_ * ca_, -se_ * sa_, ce_}; }

  void advance() {
    k_ += kLines;
    if (half_cycle() != half_) return sync();
    rotate(ca_, sa_, az_step_.x(), az_step_.y());
    rotate(ce_, se_, el_step_.x(), half_ % 2 == 0 ? el_step_.y() : -el_step_.y());
  }

 private:
  // Index of the half-cycle of the elevation sweep point k_ is in (even: rising).
  std::int64_t half_cycle() const {
    return static_cast<std::int64_t>(
        std::floor(2.0 * phases_at(k_, config_.points_per_second).elevation));
  }
  void sync() {
    const Beam beam = beam_at(k_, config_);
    ca_ = std::cos(beam.azimuth);
    sa_ = std::sin(beam.azimuth);
    ce_ = std::cos(beam.elevation);
    se_ = std::sin(beam.elevation);
    half_ = half_cycle();
  }
  static void rotate(double& c, double& s, double c_step, double s_step) {
    const double c_next = c * c_step - s * s_step;
    s = s * c_step + c * s_step;
    c = c_next;
  }

  const Mid360Config& config_;
  std::uint64_t k_;
  std::int64_t half_;
  double ca_, sa_, ce_, se_;  // cos and sin of azimuth and elevation
  Eigen::Vector2d az_step_, el_step_;
};

double emission_time(std::uint64_t k, double points_per_second) {
  return static_cast<double>(k) / points_per_second;
}

// The first k emitted at or after t, where a point within a thousandth of the point period
// before t counts as at t: callers' frame boundaries carry rounding (0.2 + 0.1 > 0.3), and a
// point must not move to the neighbouring frame because of it.
std::uint64_t first_index_at(Time t, double points_per_second) {
  const double t_snapped = t - 1e-3 / points_per_second;
  if (t_snapped <= 0.0) return 0;
  auto k = static_cast<std::uint64_t>(std::ceil(t_snapped * points_per_second));
  while (k > 0 && emission_time(k - 1, points_per_second) >= t_snapped) --k;
  while (emission_time(k, points_per_second) < t_snapped) ++k;
  return k;
}

float intensity(const RayHit& hit, const Eigen::Vector3d& dir, double range, double range_max) {
  const double cos_incidence = std::abs(hit.normal.dot(dir));  // Lambertian
  const double fade = 1.0 - kFarFade * std::min(range / range_max, 1.0);
  return static_cast<float>(
      std::clamp(kDiffuseFullScale * hit.reflectivity * cos_incidence * fade, 0.0, 255.0));
}

// Pose3::interpolate, walked point by point: T(s) = (q0 exp(s w), t0 + s (t1 - t0)) with
// w = log(q0^-1 q1), the slerp's geodesic. Points are evenly spaced in s, so each orientation
// is the previous one times a fixed step rotation: one quaternion product instead of a slerp.
class PoseSweep {
 public:
  PoseSweep(const Pose3& a, const Pose3& b, double s_first, double s_step)
      : t0_(a.t), motion_(b.t - a.t) {
    const Eigen::Vector3d w = so3_log(a.q.conjugate() * b.q);
    q_ = a.q * so3_exp(s_first * w);
    step_ = so3_exp(s_step * w);
  }
  const Eigen::Quaterniond& rotation() const { return q_; }
  Eigen::Vector3d translation(double s) const { return t0_ + s * motion_; }
  void advance() { q_ = q_ * step_; }

 private:
  Eigen::Vector3d t0_, motion_;
  Eigen::Quaterniond q_, step_;
};

// A person over the scan interval, for the pre-test: at the fraction s of the interval the body
// lies in a vertical cylinder around the linearly moving centre, as wide as the wider end (the
// bounding radius is convex in the stride, which is interpolated linearly) and as tall as the
// taller one, so most beams skip the person without interpolating it.
struct PersonSweep {
  const PersonBody* at_t0;
  const PersonBody* at_t1;
  Eigen::Vector2d motion;
  double radius;
  double top;

  Eigen::Vector2d center(double s) const { return at_t0->position + s * motion; }
};

std::vector<PersonSweep> sweeps_of(const LidarScene& scene) {
  std::vector<PersonSweep> sweeps;
  if (!scene.people_t0 || !scene.people_t1) return sweeps;
  const std::size_t n = std::min(scene.people_t0->size(), scene.people_t1->size());
  for (std::size_t i = 0; i < n; ++i) {
    const PersonBody& a = (*scene.people_t0)[i];
    const PersonBody& b = (*scene.people_t1)[i];
    if (!a.present || !b.present) continue;  // interpolate() would not be present
    sweeps.push_back({&a, &b, b.position - a.position,
                      std::max(a.bounding_radius(), b.bounding_radius()), std::max(a.height, b.height)});
  }
  return sweeps;
}

// For each octant, the people a beam in it can reach. From anywhere on the sensor's path
// (midpoint m, half length l), a person sweep (midpoint c, radius r, half motion h) lies in the
// cone around c - m of half-angle asin((r + h + l) / |c - m|).
std::array<std::vector<const PersonSweep*>, 8> people_by_octant(
    const std::vector<PersonSweep>& sweeps, const Eigen::Vector3d& sensor_t0,
    const Eigen::Vector3d& sensor_t1) {
  std::array<std::vector<const PersonSweep*>, 8> lists;
  const Eigen::Vector2d m = 0.5 * (sensor_t0 + sensor_t1).head<2>();
  const double l = 0.5 * (sensor_t1 - sensor_t0).head<2>().norm();
  for (const PersonSweep& sweep : sweeps) {
    const Eigen::Vector2d to_person = sweep.center(0.5) - m;
    const double reach = sweep.radius + 0.5 * sweep.motion.norm() + l, distance = to_person.norm();
    std::array<bool, 8> in{};
    if (distance <= reach)
      in.fill(true);  // around the sensor: every direction
    else
      in = octants_of_cone(std::atan2(to_person.y(), to_person.x()), std::asin(reach / distance));
    for (int o = 0; o < 8; ++o)
      if (in[o]) lists[o].push_back(&sweep);
  }
  return lists;
}

}  // namespace

Mid360::Mid360(const Mid360Config& config, std::uint64_t seed) : config_(config), rng_(seed) {}

Pose3 Mid360::T_base_lidar() const {
  return {quaternion_from_rpy(config_.mount_rpy.x(), config_.mount_rpy.y(), config_.mount_rpy.z()),
          config_.mount_xyz};
}

Eigen::Vector3d Mid360::beam_direction(std::uint64_t k, std::uint8_t* line) const {
  const Beam beam = beam_at(k, config_);
  if (line) *line = static_cast<std::uint8_t>(k % kLines);
  const double ce = std::cos(beam.elevation);
  return {ce * std::cos(beam.azimuth), ce * std::sin(beam.azimuth), std::sin(beam.elevation)};
}

void Mid360::scan(const LidarScene& scene, const Pose3& T_world_lidar_t0,
                  const Pose3& T_world_lidar_t1, PointFrame& frame) {
  const double pps = config_.points_per_second;
  const double duration = scene.t1 - scene.t0;
  const double angular_sigma = config_.angular_noise_sigma_deg * kDegToRad;
  const std::vector<PersonSweep> sweeps = sweeps_of(scene);
  const auto people = people_by_octant(sweeps, T_world_lidar_t0.t, T_world_lidar_t1.t);
  const ShapeCulling shapes = scene.world ? scene.world->cull(T_world_lidar_t0.t, T_world_lidar_t1.t) : ShapeCulling{};

  const std::uint64_t k_end = first_index_at(scene.t1, pps);
  const std::uint64_t k_first = std::max(next_index_, first_index_at(scene.t0, pps));
  std::uint64_t k = k_first;
  auto fraction = [&](double t) { return duration > 0.0 ? (t - scene.t0) / duration : 0.0; };
  const double s_first = fraction(emission_time(k, pps));
  PoseSweep sensor(T_world_lidar_t0, T_world_lidar_t1, s_first,
                   fraction(emission_time(k + 1, pps)) - s_first);
  std::vector<LineWalker> lines;
  for (std::uint64_t i = 0; i < kLines; ++i) lines.emplace_back(config_, k + i);
  for (; k < k_end; ++k, sensor.advance()) {
    const double t = emission_time(k, pps);
    const double s = fraction(t);

    // The beam, with isotropic pointing noise: a Gaussian step in its tangent plane.
    LineWalker& beam = lines[(k - k_first) % kLines];
    Eigen::Vector3d dir_lidar = beam.direction();
    if (angular_sigma > 0.0) {
      dir_lidar += angular_sigma * (rng_.normal() * beam.azimuth_tangent() +
                                    rng_.normal() * beam.elevation_tangent());
      dir_lidar.normalize();
    }
    beam.advance();
    const Eigen::Vector3d origin = sensor.translation(s);
    const Eigen::Vector3d dir = sensor.rotation() * dir_lidar;

    std::optional<RayHit> hit;
    if (scene.world) hit = scene.world->cast(origin, dir, config_.range_max, shapes);
    double reach = hit ? hit->range : config_.range_max;
    for (const PersonSweep* sweep : people[octant(dir)]) {
      if (!ray_meets_cylinder(sweep->center(s), sweep->radius, 0.0, sweep->top, origin, dir, reach))
        continue;
      if (auto person = intersect(interpolate(*sweep->at_t0, *sweep->at_t1, s), origin, dir, reach)) {
        hit = person;
        reach = person->range;
      }
    }
    // Casting stops at range_max, so only the blind zone and dropouts remain to be removed.
    if (!hit || hit->range < config_.range_min) continue;
    if (config_.dropout_probability > 0.0 && rng_.uniform() < config_.dropout_probability) continue;
    double range = hit->range;
    if (config_.range_noise_sigma > 0.0) range += config_.range_noise_sigma * rng_.normal();

    LidarPoint& point = frame.points.emplace_back();
    const Eigen::Vector3f xyz = (range * dir_lidar).cast<float>();
    point.x = xyz.x();
    point.y = xyz.y();
    point.z = xyz.z();
    point.intensity = intensity(*hit, dir, hit->range, config_.range_max);
    point.dt = static_cast<float>(std::max(0.0, t - frame.stamp));  // >= 0 despite the snapping
    point.label = hit->label;
    point.line = static_cast<std::uint8_t>(k % kLines);
  }
  next_index_ = std::max(next_index_, k_end);
}

}  // namespace stepaside::sim
