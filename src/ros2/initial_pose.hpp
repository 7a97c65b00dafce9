#pragma once
// The `initial_pose: [x, y, z, yaw]` of the node's and the replay's configs: where the base
// stands in the map frame when the first LiDAR frame arrives. Full perception's odometry starts
// there (Pipeline::set_initial_pose) instead of initialising itself from a static period with
// the map frame at wherever the robot stood, so a robot with a known map may start anywhere in it.

#include <optional>
#include <string_view>
#include <vector>

#include "core/pose.hpp"

namespace stepaside::ros2 {

/// The pose of [x, y, z, yaw] (m, rad); nullopt for an empty list. Throws std::invalid_argument
/// naming `field` for another length or a non-finite value.
std::optional<Pose3> initial_pose_from(const std::vector<double>& xyz_yaw, std::string_view field);

}  // namespace stepaside::ros2
