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
//   /stepaside/...         the controller's cycles when a Pipeline drives (pipeline/mcap_topics.hpp)
//
// Log times are the simulator's (ns from its epoch). Messages whose time is not finite and
// >= 0 are dropped and counted.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "pipeline/mcap_topics.hpp"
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
  /// The coloured cloud carries the points not on the static world (people, unknown); the
  /// static world is in the PointCloud2, which Foxglove draws as well. 0 keeps it out.
  int static_point_stride = 0;
  pipeline::McapTopicsConfig pipeline;
  /// A run writes ~6 MB of LiDAR per simulated second, so the fast end: zstd level -5 (about
  /// 0.79 of the raw size here, against 0.70 at level 1 for 2.6 times the CPU), no data
  /// section CRC (every chunk still has its own), and chunks compressed and written on a
  /// thread of their own, so the simulation waits only for the messages' encoding.
  formats::McapWriterConfig mcap = [] {
    formats::McapWriterConfig c;
    c.zstd_level = -5;
    c.data_section_crc = false;
    c.background = true;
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
      "coloured foxglove.PointCloud: every point not on the static world, and also every n-th static one (0 = none, 1 = all)");
    v("mcap", mcap, "MCAP writer settings");
    v("pipeline", pipeline, "the controller's topics (/stepaside/...)");
  }
};

class RunMcapWriter {
 public:
  /// Creates `path` (and its directory). Throws std::runtime_error if it cannot be written.
  explicit RunMcapWriter(const std::filesystem::path& path, RunMcapConfig config = {});

  /// One control period of `sim`; the first call also writes the map and the static transforms.
  /// With `pipeline` (the controller's, after its cycle on `data`), also what it saw and decided
  /// (pipeline::McapTopics).
  void add(const sim::Simulator& sim, const sim::SensorData& data, const pipeline::Pipeline* pipeline = nullptr);
  /// Writes the index and summary (see formats::McapWriter::close).
  void close();

  std::uint64_t messages() const { return writer_.statistics().message_count; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t bytes() const { return writer_.bytes_written(); }
  /// CPU time the caller spent in add() and close(), s: encoding the messages (and, without
  /// `mcap.background`, compressing and writing them).
  double cpu_seconds() const { return cpu_seconds_; }
  /// With `mcap.background`: CPU time of the chunk thread (compression, checksums, writes), s.
  /// Valid after close().
  double background_cpu_seconds() const { return config_.mcap.background ? writer_.chunk_cpu_seconds() : 0.0; }

 private:
  struct Channels {
    std::uint16_t lidar, imu, odom, tf, people, points, map;
  };
  void write_static(const sim::Simulator& sim, double t);
  void write(std::uint16_t channel, double t, const std::string& data);

  RunMcapConfig config_;
  formats::McapWriter writer_;
  std::optional<pipeline::McapTopics> pipeline_topics_;  ///< from the first cycle with a pipeline
  Channels ch_{};
  bool started_ = false;
  std::uint64_t dropped_ = 0;
  double cpu_seconds_ = 0.0;
};

}  // namespace stepaside::eval
