#pragma once
// A LiDAR frame's points as both odometries take them in: finite, outside the blind range, not
// older than the filter (time going backwards), each with its absolute time, in input order. And
// the output both produce: every kept point placed in the map with the sensor pose at its own
// time, together with that sensor origin (OdometryFrame::points/origins).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/point_frame.hpp"
#include "core/pose.hpp"
#include "lio/odometry.hpp"

namespace stepaside::lio {

struct FramePoints {
  std::vector<Eigen::Vector3d> lidar;   ///< LiDAR frame, m
  std::vector<Time> time;               ///< absolute, s
  std::vector<std::uint32_t> index;     ///< into PointFrame::points
  std::vector<std::int32_t> label;

  std::size_t size() const { return lidar.size(); }
};

/// The usable points of `frame` into `out` (cleared first; an odometry keeps one and reuses it, so
/// that a frame's buffers are not allocated and page-faulted afresh every frame); the dropped
/// ones are counted in `counters`.
void frame_points(const PointFrame& frame, double blind, Time not_before, OdometryCounters& counters,
                  FramePoints& out);

/// T_map_lidar at an instant.
using LidarPoseAt = std::function<Pose3(Time)>;

/// Fills out.points/origins/source_index/labels from `points` placed with `T_map_lidar_at`.
void place_points(const FramePoints& points, const LidarPoseAt& T_map_lidar_at, OdometryFrame& out);

}  // namespace stepaside::lio
