#include "planning/escape_velocity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "planning/teb_obstacle_term.hpp"

namespace stepaside::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double approach(double from, double to, double step) { return std::clamp(to, from - step, from + step); }

struct Rollout {
  bool valid = true;
  double clearance = kInf;
  Command first;  ///< the velocity after the first control period
};

// Holds `target` (body frame) from the last command under the acceleration limits for the
// horizon, the yaw rate braking to zero, and measures the nearest person's distance at the end
// of each control period. A step that would come too close to a static obstacle is not taken:
// the robot stands there from then on (in a corridor, the escape sideways ends at the wall).
// Only a first step that does so rules the velocity out. `static_floor`: the least footprint
// distance to static obstacles a step may keep.
Rollout roll_out(const EscapeRequest& request, const TebConfig& c, const teb::Footprint& footprint, double static_floor,
                 const Command& target) {
  Rollout r;
  const double h = c.control_period;
  const int steps = std::max(1, static_cast<int>(std::ceil(c.escape_horizon / h - 1e-9)));
  Command v = request.previous;
  Eigen::Vector3d pose(request.start.t.x(), request.start.t.y(), request.start.yaw);
  for (int k = 1; k <= steps; ++k) {
    v = {approach(v.vx, target.vx, c.acc_lim_x * h), approach(v.vy, target.vy, c.acc_lim_y * h),
         approach(v.wz, 0.0, c.acc_lim_theta * h)};
    if (k == 1) r.first = v;
    const double cy = std::cos(pose.z()), sy = std::sin(pose.z());
    const Eigen::Vector3d next =
        pose + Eigen::Vector3d((cy * v.vx - sy * v.vy) * h, (sy * v.vx + cy * v.vy) * h, v.wz * h);
    if (request.field && teb::footprint_distance(*request.field, next, footprint) < static_floor) {
      if (k == 1) {
        r.valid = false;
        return r;
      }
      v = Command{};
    } else {
      pose = next;
    }
    const Time t = request.now + k * h;
    for (const PredictedPerson& person : request.people)
      if (predicted_until(person, t, c.person_prediction_extension))
        r.clearance = std::min(r.clearance, (pose.head<2>() - predicted_at(person, t).mean).norm());
  }
  return r;
}

}  // namespace

Escape escape_velocity(const EscapeRequest& request, const TebConfig& c, teb::Kinematics model) {
  Escape out;
  const teb::Footprint footprint = teb::footprint_of(c);
  // Already closer to a wall than feasibility_min_obstacle_dist: any step that comes no closer.
  const double start_static =
      request.field ? teb::footprint_distance(*request.field, Eigen::Vector3d(request.start.x(), request.start.y(),
                                                                              request.start.yaw),
                                              footprint)
                    : kInf;
  const double static_floor = std::min(c.feasibility_min_obstacle_dist, start_static - 1e-3);
  const Rollout braking = roll_out(request, c, footprint, static_floor, Command{});
  out.command = braking.first;
  out.clearance = out.braking_clearance = braking.clearance;
  if (c.escape_horizon <= 0.0 || !(braking.clearance < c.min_person_dist)) return out;
  // Farther than person_inflation_dist counts as far enough: among escapes that reach it, the
  // slowest (the first tried) wins, not a dash across the room.
  const auto score = [&](const Rollout& r) { return std::min(r.clearance, c.person_inflation_dist); };

  const bool omni = model == teb::Kinematics::kOmnidirectional;
  const int directions = omni ? std::max(1, c.escape_directions) : 2;  // differential: ahead or back
  Rollout best = braking;
  for (int d = 0; d < directions; ++d) {
    const double angle = 2.0 * M_PI * d / directions;
    const double ca = std::cos(angle), sa = std::sin(angle);
    // The speed limit in that direction: the ellipse of the forward (or backward) and
    // sideways limits.
    const double vx_limit = ca >= 0.0 ? c.max_vel_x : c.max_vel_x_backwards;
    const double vy_limit = omni ? c.max_vel_y : 0.0;
    const double limit = 1.0 / std::sqrt(std::pow(ca / std::max(vx_limit, 1e-9), 2) +
                                         std::pow(sa / std::max(vy_limit, 1e-9), 2));
    for (const double fraction : {0.5, 1.0}) {
      const Command target{fraction * limit * ca, omni ? fraction * limit * sa : 0.0, 0.0};
      const Rollout r = roll_out(request, c, footprint, static_floor, target);
      if (r.valid && score(r) > score(best) + 1e-6) best = r;
    }
  }
  if (score(best) < score(braking) + c.escape_min_gain) return out;
  out.escaping = true;
  out.command = best.first;
  out.clearance = best.clearance;
  return out;
}

}  // namespace stepaside::planning
