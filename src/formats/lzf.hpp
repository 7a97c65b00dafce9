#pragma once
// LZF decompression (the compressor of PCD's binary_compressed data, liblzf's format).
//
// The stream is a sequence of chunks, each introduced by a control byte c:
//   c < 32:  a literal run; the next c + 1 bytes are copied to the output.
//   c >= 32: a back reference; length L = c >> 5 (if L == 7, L += next byte), offset
//            O = ((c & 31) << 8) + next byte + 1; copy L + 2 bytes starting O bytes back in the
//            output (the ranges may overlap, which repeats a pattern).

#include <cstddef>
#include <string>
#include <string_view>

namespace stepaside::formats {

/// Decompresses `in`, which must expand to exactly `expected_size` bytes. A corrupt stream
/// (a run past the end of the input or of `expected_size`, a reference before the start of the
/// output, a size mismatch) throws FormatError saying what and where, without a file name.
/// Never writes more than `expected_size` bytes.
std::string lzf_decompress(std::string_view in, std::size_t expected_size);

}  // namespace stepaside::formats
