#pragma once
// The MCAP records stepaside writes and reads (MCAP spec, foxglove/mcap `website/docs/spec`):
// every record is `opcode:u8, length:u64, content`, all integers little-endian, times in ns.
// File layout: Magic, Header, data section (Schema, Channel, Chunk + MessageIndex..., DataEnd),
// summary (Schema, Channel, Statistics, ChunkIndex groups), SummaryOffset group, Footer, Magic.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace stepaside::formats {

/// `\x89MCAP0\r\n`, at the start and at the end of the file.
inline constexpr std::string_view kMcapMagic{"\x89MCAP0\r\n", 8};

enum class McapOpcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Opcode (1) + length (8): the record header.
inline constexpr std::size_t kMcapRecordHeaderSize = 9;
/// The Footer record (header + summary_start, summary_offset_start, summary_crc) and the magic.
inline constexpr std::size_t kMcapFooterRecordSize = kMcapRecordHeaderSize + 8 + 8 + 4;

/// How message payloads are encoded (schema `encoding` / channel `message_encoding`).
struct McapSchema {
  std::uint16_t id = 0;   ///< > 0
  std::string name;       ///< e.g. "sensor_msgs/msg/PointCloud2", "foxglove.SceneUpdate"
  std::string encoding;   ///< "ros2msg", "jsonschema"
  std::string data;       ///< the schema text
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  ///< 0: no schema
  std::string topic;
  std::string message_encoding;  ///< "cdr", "json"
  std::map<std::string, std::string> metadata;
};

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;  ///< ns; 0 when there are no messages
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

/// Where a chunk is and which MessageIndex records follow it (summary section).
struct McapChunkIndex {
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;  ///< file offset of the Chunk record's opcode
  std::uint64_t chunk_length = 0;        ///< whole record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  ///< channel -> MessageIndex offset
  std::uint64_t message_index_length = 0;  ///< bytes of all MessageIndex records after the chunk
  std::string compression;                 ///< "", "zstd" (or "lz4", which we do not write)
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};

}  // namespace stepaside::formats
