#include "perception/posed_cloud.hpp"

#include <algorithm>
#include <stdexcept>

namespace stepaside::perception {

PosedCloud place_in_world(const PointFrame& frame, const PoseAt& T_world_lidar_at) {
  PosedCloud cloud;
  cloud.points.reserve(frame.points.size());
  cloud.origins.reserve(frame.points.size());
  for (const LidarPoint& p : frame.points) {
    const Pose3 T = T_world_lidar_at(frame.stamp + p.dt);
    cloud.points.push_back((T * Eigen::Vector3d(p.x, p.y, p.z)).cast<float>());
    cloud.origins.push_back(T.t.cast<float>());
  }
  return cloud;
}

Pose3 pose_at(std::span<const StampedPose> trajectory, Time t) {
  if (trajectory.empty()) throw std::invalid_argument("pose_at: empty trajectory");
  if (t <= trajectory.front().t) return trajectory.front().pose;
  if (t >= trajectory.back().t) return trajectory.back().pose;
  const auto after = std::upper_bound(trajectory.begin(), trajectory.end(), t,
                                      [](Time time, const StampedPose& s) { return time < s.t; });
  const StampedPose& a = *(after - 1);
  const StampedPose& b = *after;
  return Pose3::interpolate(a.pose, b.pose, (t - a.t) / (b.t - a.t));
}

}  // namespace stepaside::perception
