// CDR decoding of the ROS 2 messages we read: the first byte picks the type, the rest is the
// serialised message. Any bytes give a message or a FormatError; a decoded message must survive
// encode -> decode -> encode unchanged (the encoder and decoder agree on the layout).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "formats/format_error.hpp"
#include "formats/ros2_msgs.hpp"
#include "formats/ros2_point_cloud.hpp"

namespace {

template <class Decode>
void round_trip(std::string_view bytes, Decode decode) {
  const std::string once = stepaside::formats::ros2::encode(decode(bytes));
  if (stepaside::formats::ros2::encode(decode(once)) != once) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ros2 = stepaside::formats::ros2;
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 6) {
      case 0: {
        round_trip(bytes, ros2::decode_point_cloud2);
        const ros2::PointCloud2 cloud = ros2::decode_point_cloud2(bytes);
        std::size_t dropped = 0;
        const auto frame = ros2::from_point_cloud2(cloud, &dropped);
        if (frame.points.size() + dropped != static_cast<std::size_t>(cloud.width) * cloud.height) __builtin_trap();
        break;
      }
      case 1: round_trip(bytes, ros2::decode_imu); break;
      case 2: round_trip(bytes, ros2::decode_twist); break;
      case 3: round_trip(bytes, ros2::decode_odometry); break;
      case 4: round_trip(bytes, ros2::decode_string); break;
      default: round_trip(bytes, ros2::decode_tf_message); break;
    }
  } catch (const stepaside::formats::FormatError&) {
  }
  return 0;
}
