#pragma once
// livox_ros_driver2/msg/CustomMsg in CDR (XCDR1, as in ROS 2 bags and on the wire), for bag
// replay: Header header, uint64 timebase, uint32 point_num, uint8 lidar_id, uint8[3] rsvd,
// CustomPoint[] points with CustomPoint = uint32 offset_time, float32 x, y, z, uint8
// reflectivity, tag, line (Livox-SDK/livox_ros_driver2 msg/*.msg).

#include <cstddef>
#include <string>
#include <string_view>

#include "core/point_frame.hpp"

namespace stepaside::ros2 {

inline constexpr std::string_view kCustomMsgSchemaName = "livox_ros_driver2/msg/CustomMsg";

/// The frame (stamp = timebase in s, dt = offset_time, intensity = reflectivity, line kept,
/// label unknown), from the bytes of a bag or of the wire (Reader::take_cdr), little- or
/// big-endian. Throws formats::FormatError for a truncated buffer or a point count the bytes
/// cannot hold; points with non-finite coordinates are dropped and counted in `dropped`;
/// `point_num` is not trusted (the sequence is what arrived).
PointFrame decode_livox_custom_msg(std::string_view cdr, std::size_t* dropped = nullptr);

/// The frame as the driver would publish it (intensity as reflectivity, label not carried).
std::string encode_livox_custom_msg(const PointFrame& frame, const std::string& frame_id);

}  // namespace stepaside::ros2
