#pragma once
// eval::RunMcapWriter: a simulated run as an MCAP file (`run.mcap` next to report.html) that
// Foxglove opens on its indexed path and shows in the 3D panel without configuration:
//
//   topic                  encoding / schema                     what
//   /livox/lidar           cdr  sensor_msgs/msg/PointCloud2      each LiDAR frame, Livox layout with
//                                                                per-point time and the true label
//   /livox/imu             cdr  sensor_msgs/msg/Imu              each IMU sample, as the sensor reports
//                                                                it (in g if the scenario says so)
//   /ground_truth/odom     cdr  nav_msgs/msg/Odometry            true base pose and body velocity
//   /tf                    json foxglove.FrameTransform          world -> base_link at IMU rate, and
//                                                                base_link -> LiDAR / IMU once
//   /people                json foxglove.SceneUpdate             true people: body, id, velocity
//   /lidar/points          json foxglove.PointCloud              the LiDAR frame coloured by label
//                                                                (static points thinned, see config)
//   /map                   json foxglove.Grid                    the static footprint, once
//
// Log times are the simulator's (ns from its epoch). Messages whose time is not finite and
// >= 0 are dropped and counted.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "formats/mcap_writer.hpp"
#include "sim/controller.hpp"
#include "sim/simulator.hpp"

namespace stepaside::eval {

struct RunMcapConfig {
  std::string lidar_topic = "/livox/lidar";
  std::string imu_topic = "/livox/imu";
  std::string world_frame = "world";
  std::string base_frame = "base_link";
  std::string lidar_frame = "livox_frame";
  std::string imu_frame = "livox_imu";
  int static_point_stride = 4;
  /// A run writes ~7 MB per simulated second (two copies of every LiDAR point), so the fast end:
  /// zstd level -3 (about 0.75 of the raw size here, against 0.66 at level 1 for twice the CPU)
  /// and no data section CRC (every chunk still has its own).
  formats::McapWriterConfig mcap = [] {
    formats::McapWriterConfig c;
    c.zstd_level = -3;
    c.data_section_crc = false;
    return c;
  }();

  template <class V>
  void visit(V& v) {
    v("lidar_topic", lidar_topic, "PointCloud2 topic (the Livox driver's default name)");
    v("imu_topic", imu_topic, "Imu topic");
    v("world_frame", world_frame, "fixed frame of poses, people and the map");
    v("base_frame", base_frame, "robot base frame");
    v("lidar_frame", lidar_frame, "LiDAR frame (the Livox driver's frame_id)");
    v("imu_frame", imu_frame, "IMU frame");
    v("static_point_stride", static_point_stride,
      "coloured foxglove.PointCloud: every point not on the static world, and every n-th static one (1 = all)");
    v("mcap", mcap, "MCAP writer settings");
  }
};

class RunMcapWriter {
 public:
  /// Creates `path` (and its directory). Throws std::runtime_error if it cannot be written.
  explicit RunMcapWriter(const std::filesystem::path& path, RunMcapConfig config = {});

  /// One control period of `sim`; the first call also writes the map and the static transforms.
  void add(const sim::Simulator& sim, const sim::SensorData& data);
  /// Writes the index and summary (see formats::McapWriter::close).
  void close();

  std::uint64_t messages() const { return writer_.statistics().message_count; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t bytes() const { return writer_.bytes_written(); }
  /// CPU time spent in add() and close() so far, s (encoding, compression, checksums, writes).
  double cpu_seconds() const { return cpu_seconds_; }

 private:
  struct Channels {
    std::uint16_t lidar, imu, odom, tf, people, points, map;
  };
  void write_static(const sim::Simulator& sim, double t);
  void write(std::uint16_t channel, double t, const std::string& data);

  RunMcapConfig config_;
  formats::McapWriter writer_;
  Channels ch_{};
  bool started_ = false;
  std::uint64_t dropped_ = 0;
  double cpu_seconds_ = 0.0;
};

}  // namespace stepaside::eval
