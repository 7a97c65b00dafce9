#include "lio/frame_points.hpp"

#include <cmath>

namespace stepaside::lio {

void frame_points(const PointFrame& frame, double blind, Time not_before, OdometryCounters& counters,
                  FramePoints& out) {
  out.lidar.clear();
  out.time.clear();
  out.index.clear();
  out.label.clear();
  out.lidar.reserve(frame.points.size());
  out.time.reserve(frame.points.size());
  out.index.reserve(frame.points.size());
  out.label.reserve(frame.points.size());
  const double blind2 = blind * blind;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const LidarPoint& p = frame.points[i];
    const Eigen::Vector3d x(p.x, p.y, p.z);
    const Time t = frame.stamp + static_cast<double>(p.dt);
    if (!x.allFinite() || !std::isfinite(t)) {
      ++counters.points_nonfinite;
      continue;
    }
    if (x.squaredNorm() < blind2) {
      ++counters.points_blind;
      continue;
    }
    if (t < not_before) {
      ++counters.points_late;
      continue;
    }
    out.lidar.push_back(x);
    out.time.push_back(t);
    out.index.push_back(static_cast<std::uint32_t>(i));
    out.label.push_back(p.label);
  }
}

void place_points(const FramePoints& points, const LidarPoseAt& T_map_lidar_at, OdometryFrame& out) {
  out.points.resize(points.size());
  out.origins.resize(points.size());
  out.source_index = points.index;
  out.labels = points.label;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Pose3 T = T_map_lidar_at(points.time[i]);
    out.points[i] = (T * points.lidar[i]).cast<float>();
    out.origins[i] = T.t.cast<float>();
  }
}

}  // namespace stepaside::lio
