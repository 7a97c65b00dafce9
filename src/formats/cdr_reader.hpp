#pragma once
// CdrReader: the bounds-checked counterpart of CdrWriter. Reads XCDR1 with the encapsulation
// header (little- or big-endian, from byte 1 as the rmw deserialiser does). Every read checks
// the remaining bytes; a string or sequence length is checked against what is left before
// anything is allocated, so a truncated buffer or an absurd length throws FormatError
// ("<what>: byte N: <field>: ...") and never over-reads or over-allocates.

#include <cstdint>
#include <string>
#include <string_view>

#include "formats/format_error.hpp"

namespace stepaside::formats {

class CdrReader {
 public:
  /// Checks the encapsulation header; `what` names the message in errors (e.g. the type).
  CdrReader(std::string_view data, std::string_view what);

  template <class T>
  T get(std::string_view field);
  bool get_bool(std::string_view field) { return get<std::uint8_t>(field) != 0; }
  std::string get_string(std::string_view field);
  /// A sequence's element count, checked against the bytes left at `min_element_size` each.
  std::uint32_t get_sequence_size(std::string_view field, std::size_t min_element_size);
  /// A uint8[] sequence, as a view into the input.
  std::string_view get_byte_sequence(std::string_view field);
  /// A fixed array of a primitive.
  template <class T>
  void get_array(T* out, std::size_t n, std::string_view field) {
    for (std::size_t i = 0; i < n; ++i) out[i] = get<T>(field);
  }

  std::size_t remaining() const { return data_.size() - pos_; }
  [[noreturn]] void fail(std::string_view field, std::string_view problem) const;

 private:
  void align(std::size_t n);
  void need(std::size_t n, std::string_view field) const;
  std::string_view data_;
  std::string_view what_;
  std::size_t pos_ = 4;
  bool big_endian_ = false;
};

extern template float CdrReader::get<float>(std::string_view);
extern template double CdrReader::get<double>(std::string_view);
extern template std::int8_t CdrReader::get<std::int8_t>(std::string_view);
extern template std::uint8_t CdrReader::get<std::uint8_t>(std::string_view);
extern template std::int16_t CdrReader::get<std::int16_t>(std::string_view);
extern template std::uint16_t CdrReader::get<std::uint16_t>(std::string_view);
extern template std::int32_t CdrReader::get<std::int32_t>(std::string_view);
extern template std::uint32_t CdrReader::get<std::uint32_t>(std::string_view);
extern template std::int64_t CdrReader::get<std::int64_t>(std::string_view);
extern template std::uint64_t CdrReader::get<std::uint64_t>(std::string_view);

}  // namespace stepaside::formats
