#include "formats/mcap_compression.hpp"

#include <fmt/format.h>
#include <zstd.h>

#include "formats/format_error.hpp"

namespace stepaside::formats {

std::string_view zstd_compress(std::string_view data, int level, std::string& buffer) {
  const std::size_t bound = ZSTD_compressBound(data.size());
  if (buffer.size() < bound) buffer.resize(bound);
  const std::size_t n = ZSTD_compress(buffer.data(), buffer.size(), data.data(), data.size(), level);
  if (ZSTD_isError(n)) throw std::runtime_error(fmt::format("zstd compression failed: {}", ZSTD_getErrorName(n)));
  return std::string_view(buffer).substr(0, n);
}

std::string decompress_chunk(std::string_view compression, std::string_view data, std::uint64_t uncompressed_size,
                             std::uint64_t max_size, std::string_view where) {
  if (uncompressed_size > max_size)
    throw FormatError(fmt::format("{}: chunk claims {} uncompressed bytes, more than the limit of {}", where,
                                  uncompressed_size, max_size));
  if (compression.empty()) {
    if (data.size() != uncompressed_size)
      throw FormatError(fmt::format("{}: uncompressed chunk holds {} bytes but says {}", where, data.size(),
                                    uncompressed_size));
    return std::string(data);
  }
  if (compression != "zstd")
    throw FormatError(fmt::format("{}: chunk compression '{}' is not supported (only zstd and none)", where,
                                  compression));
  // The frame header usually states its content size: check it before allocating anything.
  const unsigned long long declared = ZSTD_getFrameContentSize(data.data(), data.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR)
    throw FormatError(fmt::format("{}: chunk is not a zstd frame", where));
  if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != uncompressed_size)
    throw FormatError(fmt::format("{}: zstd frame holds {} bytes but the chunk says {}", where, declared,
                                  uncompressed_size));
  std::string out(static_cast<std::size_t>(uncompressed_size), '\0');
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
  if (ZSTD_isError(n))
    throw FormatError(fmt::format("{}: zstd chunk does not decompress: {}", where, ZSTD_getErrorName(n)));
  if (n != uncompressed_size)
    throw FormatError(fmt::format("{}: zstd chunk decompresses to {} bytes but says {}", where, n, uncompressed_size));
  return out;
}

}  // namespace stepaside::formats
