// PCD point clouds: any bytes give a cloud or a FormatError, never a crash or a huge allocation.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "formats/format_error.hpp"
#include "formats/pcd.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto c = stepaside::formats::parse_pcd(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.pcd");
    if (c.frame.points.size() != c.header.width * c.header.height) __builtin_trap();
    for (const auto& p : c.frame.points)
      if (!(p.dt >= 0.f)) __builtin_trap();  // the stamp is the earliest point time
  } catch (const stepaside::formats::FormatError&) {
  }
  return 0;
}
