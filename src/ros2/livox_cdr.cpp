#include "ros2/livox_cdr.hpp"

#include <algorithm>
#include <cmath>

#include "formats/cdr_reader.hpp"
#include "formats/cdr_writer.hpp"
#include "formats/ros2_msgs.hpp"

namespace stepaside::ros2 {

namespace {
// offset_time + x, y, z + reflectivity, tag, line: the fewest bytes one point can take.
constexpr std::size_t kMinPointBytes = 4 + 3 * 4 + 3;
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
  const std::uint32_t n = r.get_sequence_size("points", kMinPointBytes);
  f.points.reserve(n);
  std::size_t bad = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    LidarPoint p;
    const std::uint32_t offset = r.get<std::uint32_t>("points.offset_time");
    p.x = r.get<float>("points.x");
    p.y = r.get<float>("points.y");
    p.z = r.get<float>("points.z");
    p.intensity = r.get<std::uint8_t>("points.reflectivity");
    r.get<std::uint8_t>("points.tag");
    p.line = r.get<std::uint8_t>("points.line");
    p.dt = static_cast<float>(1e-9 * offset);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++bad;
      continue;
    }
    f.points.push_back(p);
  }
  if (dropped) *dropped = bad;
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
