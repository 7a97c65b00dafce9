// MCAP files: any bytes give messages or a FormatError, never a crash, an over-read or an
// allocation the input cannot justify (chunks are capped at 16 MiB here).
#include <cstddef>
#include <cstdint>
#include <string>

#include "formats/format_error.hpp"
#include "formats/mcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stepaside::formats;
  McapReaderConfig config;
  config.max_chunk_mib = 16.0;
  try {
    McapReader reader(std::string(reinterpret_cast<const char*>(data), size), "fuzz.mcap", config);
    // Touch every byte of every message so ASan sees any view past its buffer.
    unsigned sum = 0;
    auto touch = [&](const McapMessageView& m) {
      for (char c : m.data) sum += static_cast<unsigned char>(c);
      sum += static_cast<unsigned>(m.channel.topic.size());
    };
    if (reader.indexed()) {
      try {
        reader.read_indexed(touch);
      } catch (const FormatError&) {
      }
    }
    reader.read_linear(touch);
    static volatile unsigned sink;  // keeps the loop from being optimised away
    sink = sum;
  } catch (const FormatError&) {
  }
  return 0;
}
