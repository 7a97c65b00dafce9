// Recorded LiDAR frames (lidar.bin): corrupt counts and truncation are FormatErrors, and no
// announced size allocates more than the bytes that back it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "formats/format_error.hpp"
#include "formats/sensor_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    stepaside::formats::parse_lidar_log(std::string(reinterpret_cast<const char*>(data), size), "fuzz.bin");
  } catch (const stepaside::formats::FormatError&) {
  }
  return 0;
}
