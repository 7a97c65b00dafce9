#pragma once
// Chunk compression for MCAP: zstd (libzstd) or none. lz4 chunks, which other writers may
// produce, are reported as unsupported rather than misread.

#include <cstdint>
#include <string>
#include <string_view>

namespace stepaside::formats {

/// `data` compressed as one zstd frame at `level` (negative levels are faster, 1..19 smaller).
/// The result is a view into `buffer`, which is grown to the worst case once and then reused
/// (valid until the next call with the same buffer).
std::string_view zstd_compress(std::string_view data, int level, std::string& buffer);

/// The chunk records of a Chunk with `compression` ("" or "zstd"), which must decompress to
/// exactly `uncompressed_size` bytes. Sizes above `max_size` are refused before allocating, so
/// a lying size field cannot exhaust memory. Throws FormatError (message prefixed by `where`).
std::string decompress_chunk(std::string_view compression, std::string_view data, std::uint64_t uncompressed_size,
                             std::uint64_t max_size, std::string_view where);

}  // namespace stepaside::formats
