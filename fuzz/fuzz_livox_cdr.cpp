// livox_ros_driver2/CustomMsg in CDR (src/ros2/livox_cdr.hpp), as `stepaside replay` reads it
// from bags: any bytes give a frame or a FormatError, never a crash, an over-read or an
// allocation the bytes cannot hold. A decoded frame must survive encode -> decode: the same
// points (coordinates, reflectivity and line exactly, offset_time to the nanosecond it is
// stored in) and the same stamp to within what a double holds of an absolute time in ns.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "formats/format_error.hpp"
#include "ros2/livox_cdr.hpp"

namespace {

using stepaside::PointFrame;

void expect_same(const PointFrame& a, const PointFrame& b) {
  if (a.points.size() != b.points.size()) __builtin_trap();
  // 1e-9 * timebase carries ~2 ulp of rounding each way at 2^31 s: a few hundred ns.
  if (std::abs(a.stamp - b.stamp) > 1e-6) __builtin_trap();
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto& p = a.points[i];
    const auto& q = b.points[i];
    if (p.x != q.x || p.y != q.y || p.z != q.z || p.intensity != q.intensity || p.line != q.line) __builtin_trap();
    if (std::abs(static_cast<double>(p.dt) - static_cast<double>(q.dt)) > 1e-9) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ros2 = stepaside::ros2;
  PointFrame first;
  try {
    first = ros2::decode_livox_custom_msg(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const stepaside::formats::FormatError&) {
    return 0;
  }
  std::string once;
  try {
    once = ros2::encode_livox_custom_msg(first, "livox_frame");
  } catch (const std::invalid_argument&) {
    return 0;  // a timebase past 2038 (int32 seconds) has no ROS header stamp: refused, not wrapped
  }
  std::size_t dropped = 0;
  const PointFrame second = ros2::decode_livox_custom_msg(once, &dropped);  // a FormatError here escapes: a bug
  if (dropped != 0) __builtin_trap();  // only finite points were encoded
  expect_same(first, second);
  return 0;
}
