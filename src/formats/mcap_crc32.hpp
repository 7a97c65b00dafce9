#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), the checksum of every MCAP CRC field
// (chunk records, data section, summary). Incremental, so a writer can checksum as it writes.

#include <cstdint>
#include <string_view>

namespace stepaside::formats {

class Crc32 {
 public:
  /// Adds `bytes` to the running checksum.
  void update(std::string_view bytes);
  /// The CRC of everything added so far.
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

/// CRC-32 of one buffer.
inline std::uint32_t crc32(std::string_view bytes) {
  Crc32 c;
  c.update(bytes);
  return c.value();
}

}  // namespace stepaside::formats
