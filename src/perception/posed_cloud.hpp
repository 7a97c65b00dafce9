#pragma once
// A LiDAR frame placed in the world, point by point. Each point carries the sensor origin it
// was measured from, so a frame taken while the robot moves (or trots) is integrated with the
// pose at each point's own instant: the LIO's deskewed points drop in unchanged, and so does a
// frame posed from ground truth.

#include <Eigen/Core>
#include <functional>
#include <span>
#include <vector>

#include "core/point_frame.hpp"
#include "core/pose.hpp"

namespace stepaside::perception {

struct PosedCloud {
  std::vector<Eigen::Vector3f> points;   ///< world frame, m
  std::vector<Eigen::Vector3f> origins;  ///< sensor origin at each point's time, world frame, m

  std::size_t size() const { return points.size(); }
};

/// T_world_lidar at an instant.
using PoseAt = std::function<Pose3(Time)>;

/// Places every point of `frame` (same order) with the sensor pose at its own time stamp + dt.
PosedCloud place_in_world(const PointFrame& frame, const PoseAt& T_world_lidar_at);

/// The pose at `t` on a time-ordered trajectory: interpolated between the samples around it
/// (slerp on rotation, linear on translation), held constant beyond the ends.
Pose3 pose_at(std::span<const StampedPose> trajectory, Time t);

}  // namespace stepaside::perception
