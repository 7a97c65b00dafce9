#include "ros2/node_stats.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/statistics.hpp"

namespace stepaside::ros2 {

std::string stop_kind(std::string_view reason) {
  return std::string(reason.substr(0, std::min(reason.find(" ("), reason.find(':'))));
}

double overhead_percentile(const NodeStats& stats, double q) {
  return stats.overhead_ms.empty() ? 0.0 : percentile(stats.overhead_ms, q);
}

std::string describe(const NodeStats& s) {
  std::string reasons;
  for (const auto& [kind, n] : s.stop_reasons) reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", kind, n);
  return fmt::format(
      "node: {} cycles, {} LiDAR frames ({} points dropped), {} IMU samples, {} odometry, {} goals, {} messages "
      "rejected\n"
      "node: stopped {} cycles on the Pipeline's safety stop{}, held {} control periods on the wall-clock watchdog "
      "(sensors silent)\n"
      "node: its own time per cycle (DDS, conversion, publishing; Pipeline excluded): {}\n",
      s.cycles, s.lidar_frames, s.dropped_points, s.imu_samples, s.odometry, s.goals, s.rejected, s.stopped_cycles,
      reasons.empty() ? "" : fmt::format(" ({})", reasons), s.silence_stops,
      s.overhead_ms.empty() ? std::string("no cycle ran")
                            : fmt::format("median {:.3f} ms, p99 {:.3f} ms", overhead_percentile(s, 0.5),
                                          overhead_percentile(s, 0.99)));
}

nlohmann::json to_json(const NodeStats& s) {
  return {{"cycles", s.cycles},
          {"lidar_frames", s.lidar_frames},
          {"imu_samples", s.imu_samples},
          {"odometry", s.odometry},
          {"goals", s.goals},
          {"rejected", s.rejected},
          {"dropped_points", s.dropped_points},
          {"stopped_cycles", s.stopped_cycles},
          {"stop_reasons", s.stop_reasons},
          {"silence_stops", s.silence_stops},
          {"overhead_ms_median", overhead_percentile(s, 0.5)},
          {"overhead_ms_p99", overhead_percentile(s, 0.99)}};
}

}  // namespace stepaside::ros2
