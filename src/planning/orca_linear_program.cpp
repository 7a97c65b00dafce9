#include "planning/orca_linear_program.hpp"

#include <algorithm>
#include <cmath>

namespace stepaside::planning {

namespace {

// Below this a half-plane counts as met and two lines as parallel: velocities are O(1 m/s),
// so this is far below anything the base could follow and far above rounding.
constexpr double kEpsilon = 1e-9;

Eigen::Vector2d along_boundary(const HalfPlane& h) { return {-h.normal.y(), h.normal.x()}; }

// The 1D program on the boundary line of half_planes[index]: v = point + t * d for t in the
// chord inside the disc, cut by every earlier half-plane. False if that segment is empty.
bool solve_on_line(std::span<const HalfPlane> half_planes, std::size_t index, double max_speed,
                   const Eigen::Vector2d& target, bool direction, Eigen::Vector2d& result) {
  const HalfPlane& h = half_planes[index];
  const Eigen::Vector2d d = along_boundary(h);
  // |point + t d|^2 <= max_speed^2: a quadratic in t with unit leading coefficient.
  const double b = h.point.dot(d);
  const double discriminant = b * b - (h.point.squaredNorm() - max_speed * max_speed);
  if (discriminant < 0.0) return false;  // the line misses the speed disc
  const double half_chord = std::sqrt(discriminant);
  double lo = -b - half_chord, hi = -b + half_chord;
  for (std::size_t j = 0; j < index; ++j) {
    // normal_j . (point + t d - point_j) >= 0  <=>  t (normal_j . d) >= normal_j . (point_j - point)
    const double rate = half_planes[j].normal.dot(d);
    const double needed = half_planes[j].normal.dot(half_planes[j].point - h.point);
    if (std::abs(rate) < kEpsilon) {
      if (needed > kEpsilon) return false;  // parallel and on the wrong side everywhere
      continue;
    }
    if (rate > 0.0) lo = std::max(lo, needed / rate);
    else hi = std::min(hi, needed / rate);
    if (lo > hi) return false;
  }
  const double t = direction ? (target.dot(d) > 0.0 ? hi : lo) : std::clamp(d.dot(target - h.point), lo, hi);
  result = h.point + t * d;
  return true;
}

}  // namespace

std::optional<std::size_t> solve_linear_program_2d(std::span<const HalfPlane> half_planes, double max_speed,
                                                   const Eigen::Vector2d& target, bool direction,
                                                   Eigen::Vector2d& result) {
  // The optimum over the disc alone.
  if (direction) result = max_speed * target;
  else if (target.norm() > max_speed) result = max_speed * target.normalized();
  else result = target;
  for (std::size_t i = 0; i < half_planes.size(); ++i) {
    if (half_planes[i].violation(result) <= kEpsilon) continue;
    const Eigen::Vector2d before = result;
    if (!solve_on_line(half_planes, i, max_speed, target, direction, result)) {
      result = before;
      return i;
    }
  }
  return std::nullopt;
}

Eigen::Vector2d solve_linear_program_3d(std::span<const HalfPlane> half_planes, std::size_t hard_count,
                                        std::size_t first_failed, double max_speed, Eigen::Vector2d result) {
  double worst = 0.0;  // the current optimum's d: the largest violation so far
  std::vector<HalfPlane> projected;
  for (std::size_t i = first_failed; i < half_planes.size(); ++i) {
    const HalfPlane& h = half_planes[i];
    if (h.violation(result) <= worst + kEpsilon) continue;
    projected.assign(half_planes.begin(), half_planes.begin() + static_cast<std::ptrdiff_t>(hard_count));
    for (std::size_t j = hard_count; j < i; ++j) {
      // d_j(v) <= d_i(v)  <=>  (n_j - n_i) . v >= n_j . p_j - n_i . p_i
      const HalfPlane& g = half_planes[j];
      const Eigen::Vector2d m = g.normal - h.normal;
      const double length = m.norm();
      // Same normal: one of the two is everywhere the more violated; since h is violated by
      // more than any earlier one at the current optimum, g is never the larger. Nothing to add.
      if (length < kEpsilon) continue;
      HalfPlane bisector;
      bisector.normal = m / length;
      bisector.point = bisector.normal * ((g.normal.dot(g.point) - h.normal.dot(h.point)) / length);
      projected.push_back(bisector);
    }
    // Minimise d_i(v): go as far as possible along h's normal.
    const Eigen::Vector2d before = result;
    if (solve_linear_program_2d(projected, max_speed, h.normal, true, result)) {
      // Only rounding can make this fail (the previous optimum is admissible in exact
      // arithmetic): keep the previous optimum rather than a worse point.
      result = before;
    }
    worst = h.violation(result);
  }
  return result;
}

double max_violation(std::span<const HalfPlane> half_planes, const Eigen::Vector2d& v) {
  double worst = 0.0;
  for (const HalfPlane& h : half_planes) worst = std::max(worst, h.violation(v));
  return worst;
}

}  // namespace stepaside::planning
