#include "planning/orca.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/random.hpp"

namespace stepaside::planning {

namespace {

Eigen::Vector2d rotated(const Eigen::Vector2d& v, double cos_a, double sin_a) {
  return {cos_a * v.x() - sin_a * v.y(), sin_a * v.x() + cos_a * v.y()};
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(fmt::format("orca: {}", what));
}

// Fisher-Yates over [first, last) with the core Rng, so the order is the same on every
// standard library.
void shuffle(std::vector<HalfPlane>& v, std::size_t first, std::size_t last, Rng& rng) {
  for (std::size_t i = last; i > first + 1; --i) {
    const auto j = first + static_cast<std::size_t>(rng.uniform() * static_cast<double>(i - first));
    std::swap(v[i - 1], v[std::min(j, i - 1)]);
  }
}

}  // namespace

std::string_view to_string(OrcaResult::Status status) {
  switch (status) {
    case OrcaResult::Status::kOk: return "ok";
    case OrcaResult::Status::kLeastViolating: return "least_violating";
    case OrcaResult::Status::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

HalfPlane orca_half_plane(const Eigen::Vector2d& relative_position, const Eigen::Vector2d& relative_velocity,
                          double combined_radius, double time_horizon, double time_step, double share,
                          const Eigen::Vector2d& own_velocity) {
  const Eigen::Vector2d& p = relative_position;
  const Eigen::Vector2d& w = relative_velocity;
  const double r = combined_radius;
  const double distance = p.norm();
  // Eq. 4: u, the change of w to the nearest boundary point of VO, and n, the outward normal there.
  Eigen::Vector2d u = Eigen::Vector2d::Zero(), n = Eigen::Vector2d::UnitX();
  if (distance > r) {
    // The cut-off disc D(p / tau, r / tau) and the two legs tangent to it from the origin.
    const Eigen::Vector2d centre = p / time_horizon;
    const double cutoff_radius = r / time_horizon;
    const double sin_half = r / distance, cos_half = std::sqrt(1.0 - sin_half * sin_half);
    const Eigen::Vector2d axis = p / distance;
    const Eigen::Vector2d left = rotated(axis, cos_half, sin_half), right = rotated(axis, cos_half, -sin_half);
    const double leg_start = cos_half * distance / time_horizon;  // where each leg touches the disc

    // The boundary point nearest w among: the near arc of the disc (between the tangent
    // points, i.e. within 90 deg - half-angle of -axis seen from the centre) and each leg ray.
    const Eigen::Vector2d from_centre = w - centre;
    const double from_centre_norm = from_centre.norm();
    const Eigen::Vector2d radial = from_centre_norm > 1e-12 ? Eigen::Vector2d(from_centre / from_centre_norm)
                                                            : Eigen::Vector2d(-axis);
    double best = std::numeric_limits<double>::infinity();
    if (-radial.dot(axis) >= sin_half) {
      best = std::abs(from_centre_norm - cutoff_radius);
      u = centre + cutoff_radius * radial - w;
      n = radial;  // the disc lies inside VO, so its outward normal is VO's
    }
    const auto consider_leg = [&](const Eigen::Vector2d& leg, const Eigen::Vector2d& outward) {
      const Eigen::Vector2d foot = std::max(w.dot(leg), leg_start) * leg;
      const double d = (foot - w).norm();
      if (d < best) best = d, u = foot - w, n = outward;
    };
    // VO lies clockwise of the left leg and counter-clockwise of the right one.
    consider_leg(left, Eigen::Vector2d(-left.y(), left.x()));
    consider_leg(right, Eigen::Vector2d(right.y(), -right.x()));
  } else {
    // Overlapping: every velocity is in the velocity obstacle at t = 0, so leave the cut-off
    // disc of one time step, D(p / dt, r / dt), as the paper does.
    const Eigen::Vector2d centre = p / time_step;
    const Eigen::Vector2d from_centre = w - centre;
    const double norm = from_centre.norm();
    if (norm > 1e-12) n = from_centre / norm;
    else if (distance > 1e-12) n = -p / distance;  // straight away from the neighbour
    else n = -Eigen::Vector2d::UnitX();            // coincident: any fixed direction
    u = (r / time_step - norm) * n;
  }
  return {own_velocity + share * u, n};
}

Orca::Orca(const OrcaConfig& config) : config_(config) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  const auto non_negative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  require(positive(config.time_horizon) && positive(config.time_horizon_obstacles),
          "time_horizon and time_horizon_obstacles must be finite and > 0");
  require(non_negative(config.robot_radius) && non_negative(config.person_radius) &&
              non_negative(config.safety_margin),
          "robot_radius, person_radius and safety_margin must be finite and >= 0");
  require(std::isfinite(config.responsibility) && config.responsibility > 0.0 && config.responsibility <= 1.0,
          "responsibility must be in (0, 1]");
  require(positive(config.neighbour_distance) && config.max_neighbours > 0,
          "neighbour_distance must be finite and > 0 and max_neighbours > 0");
  require(positive(config.max_speed), "max_speed must be finite and > 0");
}

double Orca::obstacle_range(double obstacle_radius) const {
  return config_.time_horizon_obstacles * config_.max_speed + config_.robot_radius + obstacle_radius +
         config_.safety_margin;
}

OrcaResult Orca::select(const OrcaQuery& q) const {
  OrcaResult result;
  if (!q.position.allFinite() || !q.velocity.allFinite() || !q.preferred_velocity.allFinite() ||
      !std::isfinite(q.time_step) || q.time_step <= 0.0 || !std::isfinite(q.obstacle_radius) ||
      q.obstacle_radius < 0.0) {
    result.message =
        "non-finite robot position, velocity or preferred velocity, or a time step or obstacle radius that is not "
        "finite and positive: zero velocity";
    return result;
  }
  const OrcaConfig& c = config_;
  std::vector<HalfPlane>& h = result.constraints;

  // Hard: the limits, then the static obstacles with all of the responsibility (section 5.2).
  for (const HalfPlane& limit : q.limits) {
    if (!limit.point.allFinite() || !limit.normal.allFinite() || limit.normal.norm() < 1e-9) {
      result.message = "a limit half-plane is not finite: zero velocity";
      result.constraints.clear();
      return result;
    }
    h.push_back({limit.point, limit.normal.normalized()});
  }
  result.limit_constraints = static_cast<int>(h.size());
  const double obstacle_radius = c.robot_radius + q.obstacle_radius + c.safety_margin;
  const double range = obstacle_range(q.obstacle_radius);
  for (const Eigen::Vector2d& o : q.obstacles) {
    if (!o.allFinite()) {
      ++result.skipped_obstacles;
      continue;
    }
    const Eigen::Vector2d p = o - q.position;
    if (p.norm() > range) continue;
    h.push_back(orca_half_plane(p, q.velocity, obstacle_radius, c.time_horizon_obstacles, q.time_step, 1.0,
                                q.velocity));
  }
  const std::size_t hard_count = h.size();
  result.obstacle_constraints = static_cast<int>(hard_count) - result.limit_constraints;

  // Soft: the nearest max_neighbours people within neighbour_distance, each taking half.
  std::vector<std::pair<double, const OrcaNeighbour*>> near;
  for (const OrcaNeighbour& person : q.people) {
    if (!person.position.allFinite() || !person.velocity.allFinite() || !std::isfinite(person.radius) ||
        person.radius < 0.0) {
      ++result.skipped_people;
      continue;
    }
    const double d = (person.position - q.position).norm();
    if (d <= c.neighbour_distance) near.emplace_back(d, &person);
  }
  std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (near.size() > static_cast<std::size_t>(c.max_neighbours)) near.resize(static_cast<std::size_t>(c.max_neighbours));
  for (const auto& [d, person] : near)
    h.push_back(orca_half_plane(person->position - q.position, q.velocity - person->velocity,
                                c.robot_radius + person->radius + c.safety_margin, c.time_horizon, q.time_step,
                                c.responsibility, q.velocity));
  result.people_constraints = static_cast<int>(near.size());

  // The randomised incremental program: a random order within each group (the hard ones must
  // come first for the fallback), the same order for the same seed.
  Rng rng(derive_seed(static_cast<std::uint64_t>(c.seed), "orca"));
  shuffle(h, static_cast<std::size_t>(result.limit_constraints), hard_count, rng);
  shuffle(h, hard_count, h.size(), rng);

  const std::optional<std::size_t> failed =
      solve_linear_program_2d(h, c.max_speed, q.preferred_velocity, false, result.velocity);
  result.status = OrcaResult::Status::kOk;
  if (failed) {
    result.fallback = true;
    result.status = OrcaResult::Status::kLeastViolating;
    // The obstacles and limits may exclude each other (the robot already overlaps obstacles on
    // opposite sides): then everything is relaxed together.
    result.hard_relaxed = *failed < hard_count;
    const std::size_t hard = result.hard_relaxed ? 0 : hard_count;
    result.velocity = solve_linear_program_3d(h, hard, *failed, c.max_speed, result.velocity);
    result.message = fmt::format("the {} constraints have no common velocity within {} m/s: least-violating{}",
                                 h.size(), c.max_speed, result.hard_relaxed ? " (obstacles relaxed too)" : "");
  }
  result.max_violation = max_violation(h, result.velocity);
  return result;
}

}  // namespace stepaside::planning
