#include "pipeline/resume_courses.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace stepaside::pipeline {

void validate(const ResumeCourseConfig& c) {
  const auto positive = [](double value, const char* name) {
    if (!std::isfinite(value) || value <= 0.0)
      throw std::invalid_argument(fmt::format("resume: {} must be finite and > 0 (got {})", name, value));
  };
  positive(c.detour_ahead, "detour_ahead");
  positive(c.detour_check_length, "detour_check_length");
  positive(c.via_passed_distance, "via_passed_distance");
  const auto non_negative = [](double value, const char* name) {
    if (!std::isfinite(value) || value < 0.0)
      throw std::invalid_argument(fmt::format("resume: {} must be finite and >= 0 (got {})", name, value));
  };
  non_negative(c.merge_taper, "merge_taper");
  non_negative(c.ample_clearance, "ample_clearance");
  non_negative(c.static_clearance, "static_clearance");
  for (double offset : c.detour_offsets)
    if (!std::isfinite(offset) || offset == 0.0)
      throw std::invalid_argument(fmt::format(
          "resume: detour_offsets must be finite and non-zero (got {}; 0 is the interrupted course)", offset));
}

namespace {

// Whether the polyline keeps static_clearance from obstacles over its first `length` metres,
// sampled every 0.1 m (the local map's cells are 0.1 m).
bool statically_free(std::span<const Eigen::Vector2d> route, const DistanceField& field, double clearance,
                     double length) {
  double walked = 0.0;
  for (std::size_t i = 0; i + 1 < route.size() && walked < length; ++i) {
    const Eigen::Vector2d d = route[i + 1] - route[i];
    const double n = d.norm();
    for (double s = 0.0; s < n && walked + s < length; s += 0.1)
      if (field.distance(route[i] + (s / n) * d) < clearance) return false;
    walked += n;
  }
  return true;
}

}  // namespace

std::vector<Eigen::Vector2d> Detour::route(const Eigen::Vector2d& robot, const Eigen::Vector2d& goal,
                                           const ResumeCourseConfig& config) const {
  std::vector<Eigen::Vector2d> out{robot};
  const double along = (robot - via).dot(forward);
  const double lane_length = (lane_end - via).dot(forward);
  if (along < -config.via_passed_distance)
    out.push_back(via);
  else if (along + config.detour_ahead < lane_length)  // keep to the lane, not straight at its end
    out.push_back(via + (along + config.detour_ahead) * forward);
  if (along < lane_length - config.via_passed_distance) out.push_back(lane_end);
  out.push_back(goal);
  return out;
}

std::vector<Detour> detours(const Eigen::Vector2d& robot, const Eigen::Vector2d& heading_to,
                            const Eigen::Vector2d& goal, const DistanceField* static_field,
                            const ResumeCourseConfig& config) {
  std::vector<Detour> out;
  const Eigen::Vector2d ahead = heading_to - robot;
  if (ahead.norm() < 1e-6) return out;
  const Eigen::Vector2d forward = ahead.normalized();
  const Eigen::Vector2d left(-forward.y(), forward.x());
  for (double offset : config.detour_offsets) {
    Detour d{robot + config.detour_ahead * forward + offset * left, forward, offset, {}};
    // Abreast of the goal, less the taper back to it.
    const double across = (d.via - goal).dot(left);
    d.lane_end = goal + across * left - config.merge_taper * std::abs(across) * forward;
    if ((d.lane_end - d.via).dot(forward) < 0.0) continue;  // too near the goal for a lane
    if (static_field && !statically_free(d.route(robot, goal, config), *static_field, config.static_clearance,
                                         config.detour_check_length))
      continue;
    out.push_back(d);
  }
  return out;
}

Eigen::Vector2d point_along(std::span<const Eigen::Vector2d> route, double distance) {
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const double n = (route[i + 1] - route[i]).norm();
    if (n > 0.0 && n >= distance) return route[i] + (distance / n) * (route[i + 1] - route[i]);
    distance -= n;
  }
  return route.back();
}

std::vector<StampedPose> lay_along(std::span<const Eigen::Vector2d> route, Time t, double yaw, double speed,
                                   double step, double horizon) {
  std::vector<StampedPose> future;
  if (route.empty()) return future;
  Eigen::Vector2d p = route.front();
  future.push_back({t, Pose3::from_pose2(Pose2(p, yaw))});
  std::size_t next = 1;
  for (double tau = step; tau <= horizon + 1e-9 && next < route.size(); tau += step) {
    double remaining = speed * step;
    while (remaining > 0.0 && next < route.size()) {
      const Eigen::Vector2d to_next = route[next] - p;
      if (to_next.norm() > remaining) {
        p += remaining * to_next.normalized();
        remaining = 0.0;
      } else {
        p = route[next++];
        remaining -= to_next.norm();
      }
    }
    future.push_back({t + tau, Pose3::from_pose2(Pose2(p, yaw))});
  }
  return future;
}

}  // namespace stepaside::pipeline
