#include "ros2/initial_pose.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stepaside::ros2 {

std::optional<Pose3> initial_pose_from(const std::vector<double>& p, std::string_view field) {
  if (p.empty()) return std::nullopt;
  if (p.size() != 4 || !std::all_of(p.begin(), p.end(), [](double x) { return std::isfinite(x); }))
    throw std::invalid_argument(fmt::format("{}: must be [x, y, z, yaw], finite, or empty", field));
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(p[3], Eigen::Vector3d::UnitZ())), Eigen::Vector3d(p[0], p[1], p[2]));
}

}  // namespace stepaside::ros2
