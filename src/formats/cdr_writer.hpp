#pragma once
// CdrWriter: XCDR1 (PLAIN_CDR), little-endian, with the 4-byte RTPS encapsulation header
// {0x00, 0x01, 0x00, 0x00}: the bytes rmw_cyclonedds puts on the wire and that MCAP `cdr`
// messages hold (docs/mcap.md). Primitives are aligned to their size (8 at most), measured from
// the first byte after the header; strings are a u32 length that counts the terminating NUL,
// then the bytes and the NUL; sequences are a u32 count then the elements; fixed arrays are the
// elements only.

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace stepaside::formats {

static_assert(std::endian::native == std::endian::little, "CdrWriter emits the host's byte order as CDR_LE");

class CdrWriter {
 public:
  CdrWriter() { out_.assign("\x00\x01\x00\x00", 4); }

  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void put_bool(bool v) { put<std::uint8_t>(v ? 1 : 0); }
  void put_string(std::string_view s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    out_.append(s);
    out_.push_back('\0');
  }
  /// The u32 element count that starts a sequence<T>.
  void put_sequence_size(std::size_t n) { put<std::uint32_t>(static_cast<std::uint32_t>(n)); }
  /// A uint8[] sequence: count, then the bytes.
  void put_byte_sequence(std::string_view bytes) {
    put_sequence_size(bytes.size());
    out_.append(bytes);
  }
  /// A fixed array T[N] of a primitive: aligned once, then the elements back to back.
  template <class T>
  void put_array(const T* values, std::size_t n) {
    align(sizeof(T));
    out_.append(reinterpret_cast<const char*>(values), n * sizeof(T));
  }
  void reserve(std::size_t n) { out_.reserve(n); }

  /// The serialised message, header included.
  std::string take() { return std::move(out_); }

 private:
  void align(std::size_t n) {
    const std::size_t pad = (n - (out_.size() - 4) % n) % n;
    out_.append(pad, '\0');
  }
  std::string out_;
};

}  // namespace stepaside::formats
