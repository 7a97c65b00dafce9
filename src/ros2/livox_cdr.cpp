#include "ros2/livox_cdr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "formats/cdr_reader.hpp"
#include "formats/cdr_writer.hpp"
#include "formats/ros2_msgs.hpp"

namespace stepaside::ros2 {

namespace {

// A CustomPoint in XCDR1: uint32 offset_time at 0, float32 x, y, z at 4, 8, 12, uint8
// reflectivity, tag, line at 16, 17, 18; the next point's uint32 aligns to 4, so points lie 20
// bytes apart (the sequence's elements start 4-aligned after its uint32 count) and the last one
// ends 19 bytes in.
constexpr std::size_t kPointStride = 20;
constexpr std::size_t kPointBytes = 19;

template <class T>
T load(const char* p, bool swap) {
  static_assert(sizeof(T) == 4);
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if (swap) u = __builtin_bswap32(u);
  return std::bit_cast<T>(u);
}

}  // namespace

PointFrame decode_livox_custom_msg(std::string_view cdr, std::size_t* dropped) {
  formats::CdrReader r(cdr, kCustomMsgSchemaName);
  r.get<std::int32_t>("header.stamp.sec");
  r.get<std::uint32_t>("header.stamp.nanosec");
  r.get_string("header.frame_id");
  PointFrame f;
  f.stamp = 1e-9 * static_cast<double>(r.get<std::uint64_t>("timebase"));
  r.get<std::uint32_t>("point_num");  // the sequence below is what arrived; point_num is not trusted
  r.get<std::uint8_t>("lidar_id");
  std::uint8_t rsvd[3];
  r.get_array(rsvd, 3, "rsvd");
  const std::uint32_t n = r.get_sequence_size("points", kPointBytes);
  // The points are read in one pass at their fixed offsets (per-field reads cost more than the
  // rest of a node cycle at 20k points); the bytes they need are checked first.
  if (n > 0 && r.remaining() < kPointStride * (n - 1) + kPointBytes)
    r.fail("points", fmt::format("{} points need {} bytes, {} left", n, kPointStride * (n - 1) + kPointBytes,
                                 r.remaining()));
  const char* at = cdr.data() + (cdr.size() - r.remaining());
  const bool swap = (cdr[1] == 0) != (std::endian::native == std::endian::big);  // byte 1: 0 big-, 1 little-endian
  f.points.resize(n);
  std::size_t kept = 0;
  for (std::uint32_t i = 0; i < n; ++i, at += kPointStride) {
    LidarPoint& p = f.points[kept];
    p.x = load<float>(at + 4, swap);
    p.y = load<float>(at + 8, swap);
    p.z = load<float>(at + 12, swap);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    p.dt = static_cast<float>(1e-9 * load<std::uint32_t>(at, swap));
    p.intensity = static_cast<std::uint8_t>(at[16]);
    p.line = static_cast<std::uint8_t>(at[18]);
    p.label = kLabelUnknown;
    ++kept;
  }
  f.points.resize(kept);
  if (dropped) *dropped = n - kept;
  return f;
}

std::string encode_livox_custom_msg(const PointFrame& frame, const std::string& frame_id) {
  formats::CdrWriter w;
  w.reserve(64 + 20 * frame.points.size());
  const formats::ros2::Time stamp = formats::ros2::Time::from_seconds(frame.stamp);
  w.put<std::int32_t>(stamp.sec);
  w.put<std::uint32_t>(stamp.nanosec);
  w.put_string(frame_id);
  w.put<std::uint64_t>(static_cast<std::uint64_t>(stamp.sec) * 1000000000ull + stamp.nanosec);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(frame.points.size()));
  w.put<std::uint8_t>(0);
  const std::uint8_t rsvd[3] = {0, 0, 0};
  w.put_array(rsvd, 3);
  w.put_sequence_size(frame.points.size());
  for (const LidarPoint& p : frame.points) {
    w.put<std::uint32_t>(static_cast<std::uint32_t>(std::clamp(std::round(1e9 * p.dt), 0.0, 4294967295.0)));
    w.put<float>(p.x);
    w.put<float>(p.y);
    w.put<float>(p.z);
    w.put<std::uint8_t>(static_cast<std::uint8_t>(std::clamp(p.intensity, 0.f, 255.f)));
    w.put<std::uint8_t>(0);
    w.put<std::uint8_t>(p.line);
  }
  return w.take();
}

}  // namespace stepaside::ros2
