#include "formats/cdr_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <type_traits>

namespace stepaside::formats {

CdrReader::CdrReader(std::string_view data, std::string_view what) : data_(data), what_(what) {
  if (data.size() < 4)
    throw FormatError(fmt::format("{}: {} bytes, too short for the 4-byte CDR encapsulation header", what, data.size()));
  // {0x00, 0x01} is CDR_LE, {0x00, 0x00} CDR_BE; anything else (XCDR2, PL_CDR) is not ROS 2's.
  if (data[0] != 0 || (data[1] != 0 && data[1] != 1))
    throw FormatError(fmt::format("{}: encapsulation {:02x} {:02x} is not plain CDR (XCDR1)", what,
                                  static_cast<unsigned char>(data[0]), static_cast<unsigned char>(data[1])));
  big_endian_ = data[1] == 0;
}

void CdrReader::fail(std::string_view field, std::string_view problem) const {
  throw FormatError(fmt::format("{}: byte {}: {}: {}", what_, pos_, field, problem));
}

void CdrReader::need(std::size_t n, std::string_view field) const {
  if (n > remaining()) fail(field, fmt::format("needs {} bytes, only {} left (truncated?)", n, remaining()));
}

void CdrReader::align(std::size_t n) {
  const std::size_t pad = (n - (pos_ - 4) % n) % n;
  pos_ = std::min(data_.size(), pos_ + pad);
}

template <class T>
T CdrReader::get(std::string_view field) {
  align(sizeof(T));
  need(sizeof(T), field);
  unsigned char b[sizeof(T)];
  std::memcpy(b, data_.data() + pos_, sizeof(T));
  if (big_endian_) std::reverse(b, b + sizeof(T));
  pos_ += sizeof(T);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

std::string CdrReader::get_string(std::string_view field) {
  const std::uint32_t n = get<std::uint32_t>(field);
  need(n, field);
  if (n == 0) return {};  // not what ROS writes (it counts the NUL), but harmless to accept
  if (data_[pos_ + n - 1] != '\0') fail(field, "string does not end with NUL");
  std::string s(data_.substr(pos_, n - 1));
  pos_ += n;
  return s;
}

std::uint32_t CdrReader::get_sequence_size(std::string_view field, std::size_t min_element_size) {
  const std::uint32_t n = get<std::uint32_t>(field);
  if (min_element_size > 0 && n > remaining() / min_element_size)
    fail(field, fmt::format("sequence of {} elements cannot fit in the {} bytes left", n, remaining()));
  return n;
}

std::string_view CdrReader::get_byte_sequence(std::string_view field) {
  const std::uint32_t n = get_sequence_size(field, 1);
  std::string_view v = data_.substr(pos_, n);
  pos_ += n;
  return v;
}

template float CdrReader::get<float>(std::string_view);
template double CdrReader::get<double>(std::string_view);
template std::int8_t CdrReader::get<std::int8_t>(std::string_view);
template std::uint8_t CdrReader::get<std::uint8_t>(std::string_view);
template std::int16_t CdrReader::get<std::int16_t>(std::string_view);
template std::uint16_t CdrReader::get<std::uint16_t>(std::string_view);
template std::int32_t CdrReader::get<std::int32_t>(std::string_view);
template std::uint32_t CdrReader::get<std::uint32_t>(std::string_view);
template std::int64_t CdrReader::get<std::int64_t>(std::string_view);
template std::uint64_t CdrReader::get<std::uint64_t>(std::string_view);

}  // namespace stepaside::formats
