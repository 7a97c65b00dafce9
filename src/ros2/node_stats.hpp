#pragma once
// What `stepaside node` counts while it runs (ros2::Ros2Node::stats()): the messages it took and
// refused, the Pipeline cycles, both kinds of stop, and its own time per cycle. The node prints
// them on exit (describe) and writes them with --stats (to_json).

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace stepaside::ros2 {

struct NodeStats {
  std::size_t lidar_frames = 0, imu_samples = 0, odometry = 0, goals = 0;
  std::size_t rejected = 0;       ///< messages that could not be used (each logged once per kind)
  std::size_t dropped_points = 0; ///< non-finite points removed from usable frames
  std::size_t cycles = 0;
  /// Cycles whose command was the Pipeline's safety stop: a stream stale against the others'
  /// stamps, or no pose yet (odometry initialising, no odometry data).
  std::size_t stopped_cycles = 0;
  std::map<std::string, std::size_t> stop_reasons;  ///< those cycles by stop_kind of their reason
  std::size_t silence_stops = 0;  ///< control periods held still by the wall-clock watchdog
  /// Wall ms per cycle spent in the node itself (taking, converting, publishing), without the
  /// time inside the Pipeline's push_* and step: what the node adds over the in-process Pipeline.
  std::vector<double> overhead_ms;
};

/// The kind of a stop reason, without its figures: "lidar stale (0.40 s since ...)" -> "lidar
/// stale", "odometry initialising: no LiDAR frame yet" -> "odometry initialising".
std::string stop_kind(std::string_view reason);

/// The q-quantile (0..1) of overhead_ms; 0 when there is none.
double overhead_percentile(const NodeStats& stats, double q);

/// The counters as the lines the node prints on exit, e.g.
///   node: 812 cycles, 812 LiDAR frames (0 points dropped), 16240 IMU samples, 0 odometry, 1 goals, 0 messages rejected
///   node: stopped 14 cycles on the Pipeline's safety stop (lidar stale 9, odometry initialising 5), held 6 control periods on the wall-clock watchdog (sensors silent)
///   node: its own time per cycle (DDS, conversion, publishing; Pipeline excluded): median 0.141 ms, p99 0.402 ms
std::string describe(const NodeStats& stats);

/// The counters for --stats (overhead as median and p99, not every cycle).
nlohmann::json to_json(const NodeStats& stats);

}  // namespace stepaside::ros2
