#pragma once
// Little-endian primitives of the MCAP format: a `ByteWriter` that appends to a string and a
// bounds-checked `ByteReader` over a view. Every read checks that the bytes are there and throws
// FormatError naming the field and the absolute file offset otherwise, so a truncated or lying
// record can never read out of bounds or make the reader allocate what the file does not hold.

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "formats/format_error.hpp"

namespace stepaside::formats {

static_assert(std::endian::native == std::endian::little, "MCAP and CDR here assume a little-endian host");

class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}
  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void u8(std::uint8_t v) { put(v); }
  void u16(std::uint16_t v) { put(v); }
  void u32(std::uint32_t v) { put(v); }
  void u64(std::uint64_t v) { put(v); }
  /// MCAP String: u32 byte length, then the bytes.
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.append(s);
  }
  void bytes(std::string_view s) { out_.append(s); }
  std::size_t size() const { return out_.size(); }
  /// Overwrites a u64 written earlier at `at` (record lengths are known only after the content).
  void patch_u64(std::size_t at, std::uint64_t v) { std::memcpy(out_.data() + at, &v, 8); }

 private:
  std::string& out_;
};

class ByteReader {
 public:
  /// `base` is the file offset of bytes[0] and `what` names the input, both for error messages.
  ByteReader(std::string_view bytes, std::uint64_t base, std::string_view what)
      : bytes_(bytes), base_(base), what_(what) {}

  template <class T>
  T get(std::string_view field) {
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::uint8_t u8(std::string_view field) { return get<std::uint8_t>(field); }
  std::uint16_t u16(std::string_view field) { return get<std::uint16_t>(field); }
  std::uint32_t u32(std::string_view field) { return get<std::uint32_t>(field); }
  std::uint64_t u64(std::string_view field) { return get<std::uint64_t>(field); }
  /// `n` raw bytes, as a view into the input (no copy, no allocation).
  std::string_view bytes(std::uint64_t n, std::string_view field) {
    need(n, field);
    std::string_view v = bytes_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  /// MCAP String (u32 length + bytes).
  std::string_view string(std::string_view field) { return bytes(u32(field), field); }
  /// A u32-length-prefixed Array or Map, as a reader over its bytes.
  ByteReader prefixed32(std::string_view field) {
    const std::uint64_t at = offset();
    return ByteReader(bytes(u32(field), field), at + 4, what_);
  }
  std::string_view rest() { return bytes(remaining(), "rest"); }

  std::size_t remaining() const { return bytes_.size() - pos_; }
  bool done() const { return pos_ == bytes_.size(); }
  std::uint64_t offset() const { return base_ + pos_; }
  [[noreturn]] void fail(std::string_view problem) const {
    throw FormatError(fmt::format("{}: byte {}: {}", what_, offset(), problem));
  }

 private:
  void need(std::uint64_t n, std::string_view field) const {
    if (n > remaining())
      fail(fmt::format("{} needs {} bytes, only {} left", field, n, remaining()));
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
  std::uint64_t base_;
  std::string_view what_;
};

}  // namespace stepaside::formats
