#include "sim/controller.hpp"

#include <algorithm>
#include <cmath>

namespace stepaside::sim {

WaypointsController::WaypointsController(std::vector<Eigen::Vector2d> path, bool loop,
                                         const WaypointsConfig& config)
    : path_(std::move(path)), loop_(loop), config_(config) {}

Command WaypointsController::step(const SensorData& data) {
  const Pose2& pose = data.truth.base;
  while (next_ < path_.size() && (path_[next_] - pose.t).norm() < config_.tolerance) {
    ++next_;
    if (loop_ && next_ == path_.size()) next_ = 0;
  }
  if (next_ >= path_.size()) return {};
  // Carrot: along the segment toward the next waypoint, at most `lookahead` ahead.
  const Eigen::Vector2d to_next = path_[next_] - pose.t;
  const double dist = to_next.norm();
  const Eigen::Vector2d carrot = pose.t + to_next * std::min(1.0, config_.lookahead / dist);
  const Eigen::Vector2d local = pose.inverse() * carrot;
  const double heading_error = std::atan2(local.y(), local.x());
  Command cmd;
  cmd.wz = config_.heading_gain * heading_error;
  // Slow down while the carrot is far off the nose, and near the final waypoint.
  const double align = std::max(0.0, std::cos(heading_error));
  const bool last = !loop_ && next_ + 1 == path_.size();
  const double speed = last ? std::min(config_.speed, dist) : config_.speed;
  cmd.vx = speed * align * align;
  return cmd;
}

}  // namespace stepaside::sim
