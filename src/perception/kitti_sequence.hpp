#pragma once
// A real scan sequence with poses in the KITTI odometry layout, for running the perception
// step on recorded data: velodyne .bin scans (float32 x y z reflectance per point, sensor
// frame, no header) and a pose file with one 3x4 row-major matrix T_world_sensor per line.

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "core/pose.hpp"

namespace stepaside::perception {

struct PosedScan {
  std::vector<Eigen::Vector3f> points;  ///< sensor frame, m
  Pose3 T_world_sensor;
};

/// Reads `dir`'s *.bin scans in name order and their poses (one line per scan, in the same
/// order). Throws std::runtime_error naming the file (and line) on a malformed file, a pose
/// whose 3x3 part is not a rotation, or a count mismatch.
std::vector<PosedScan> read_kitti_sequence(const std::filesystem::path& dir, const std::filesystem::path& poses);

}  // namespace stepaside::perception
