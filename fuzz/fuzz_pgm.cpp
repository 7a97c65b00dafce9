// PGM images of map_server maps: any bytes give an image or a FormatError, never a crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "formats/format_error.hpp"
#include "formats/map_server.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto img = stepaside::formats::parse_pgm(std::string(reinterpret_cast<const char*>(data), size), "fuzz.pgm");
    if (img.pixels.size() != static_cast<std::size_t>(img.width) * img.height) __builtin_trap();
  } catch (const stepaside::formats::FormatError&) {
  }
  return 0;
}
