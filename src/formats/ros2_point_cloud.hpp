#pragma once
// LiDAR frames as sensor_msgs/PointCloud2 with a per-point time field.
//
// We write the layout of the Livox ROS 2 driver (livox_ros_driver2, xfer_format 0), packed,
// so a consumer of real MID360 clouds reads ours unchanged, plus the simulator's label:
//   x, y, z, intensity  FLOAT32 @ 0, 4, 8, 12
//   tag                 UINT8   @ 16   (always 0 here)
//   line                UINT8   @ 17
//   timestamp           FLOAT64 @ 18   (the point's absolute time in ns, as the driver writes it)
//   label               INT32   @ 26   (ground truth: -1 unknown, 0 static, >= 1 person id)
// point_step 30; header.stamp is the frame stamp (the first point's time), like the driver's.
//
// Reading accepts other drivers' time fields too: `timestamp` (FLOAT64 ns absolute, Livox),
// `t` (UINT32 ns since the stamp, Ouster) and `time` (FLOAT32 s since the stamp, Velodyne).

#include <string>

#include "core/point_frame.hpp"
#include "formats/ros2_msgs.hpp"

namespace stepaside::formats::ros2 {

inline constexpr std::uint32_t kLivoxLabelledPointStep = 30;

/// `frame` (points in the sensor frame) as a PointCloud2 in `frame_id`.
PointCloud2 to_point_cloud2(const PointFrame& frame, const std::string& frame_id);

/// The CDR bytes of `encode(to_point_cloud2(frame, frame_id))`, written in place without
/// building the message: `size()` bytes at `write_to(out)`. A LiDAR frame is most of what a log
/// holds, and this puts it straight into the MCAP chunk (one copy instead of three).
class PointCloud2Cdr {
 public:
  /// Keeps a reference to `frame`, which must outlive this object.
  PointCloud2Cdr(const PointFrame& frame, const std::string& frame_id);
  std::size_t size() const;
  void write_to(char* out) const;

 private:
  const PointFrame& frame_;
  std::string head_;  ///< everything before the point data's length
};

/// Back to a frame. Needs FLOAT32 x, y, z and a time field (above); intensity, line and label
/// are used when present. Throws FormatError when the layout lies: point_step smaller than its
/// fields, data size not width * height * point_step, big-endian data, a field past the point.
/// Points with non-finite coordinates or time are dropped and counted in `dropped` (if given).
PointFrame from_point_cloud2(const PointCloud2& cloud, std::size_t* dropped = nullptr);

}  // namespace stepaside::formats::ros2
