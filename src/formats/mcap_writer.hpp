#pragma once
// formats::McapWriter: writes an MCAP file that Foxglove (and @mcap/core's McapIndexedReader)
// opens on the fast, seekable path: messages in zstd-compressed chunks, a MessageIndex per
// channel after every chunk, and a summary section with the Schema, Channel, Statistics and
// ChunkIndex records, SummaryOffsets and CRCs (chunk, data section, summary).
//
//   formats::McapWriter w("run.mcap");
//   const auto s = w.add_schema("sensor_msgs/msg/Imu", "ros2msg", ros2::imu_schema());
//   const auto c = w.add_channel(s, "/livox/imu", "cdr");
//   w.write(c, t_ns, t_ns, ros2::encode(imu));
//   w.close();  // writes the summary; without it the file has no index
//
// Schema and Channel records go into the data section as they are added (outside chunks), so a
// streaming reader has them before the first message that uses them.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "formats/mcap_crc32.hpp"
#include "formats/mcap_records.hpp"

namespace stepaside::formats {

struct McapWriterConfig {
  std::string compression = "zstd";
  int zstd_level = 1;
  int chunk_size = 4 << 20;
  bool data_section_crc = true;
  std::string profile;

  template <class V>
  void visit(V& v) {
    v("compression", compression, "chunk compression: 'zstd' or '' (none)");
    v("zstd_level", zstd_level, "zstd level: negative = faster and larger (down to -7 is useful), 1 .. 19 = smaller");
    v("chunk_size", chunk_size, "uncompressed bytes of messages after which a chunk is closed");
    v("data_section_crc", data_section_crc,
      "also checksum the whole data section in DataEnd (one more pass over every byte; each chunk has its own CRC)");
    v("profile", profile, "MCAP profile in the Header ('' when JSON and CDR channels are mixed; 'ros2' needs all CDR)");
  }
};

class McapWriter {
 public:
  /// Creates (truncates) `path` and writes the magic and Header. Throws std::runtime_error if
  /// the file cannot be opened and std::invalid_argument for a bad config.
  explicit McapWriter(const std::filesystem::path& path, McapWriterConfig config = {},
                      std::string_view library = "stepaside");
  /// Closes the file if close() was not called (errors are then swallowed: call close()).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema; returns its id (> 0).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// Registers a channel on `schema_id` (0 = no schema); returns its id. Throws
  /// std::invalid_argument for an unknown schema id.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// Appends one message. Times are ns; they may go backwards (MCAP allows it: chunk and
  /// statistics times are the min and max). Throws std::invalid_argument for an unknown channel
  /// and std::logic_error after close().
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time, std::string_view data);
  /// Flushes the open chunk, writes DataEnd, the summary, the SummaryOffsets and the Footer.
  /// Throws std::runtime_error if the file could not be written.
  void close();

  const McapStatistics& statistics() const { return stats_; }
  /// Bytes written to the file so far (the open chunk is not yet among them).
  std::uint64_t bytes_written() const { return offset_; }

 private:
  void write_out(std::string_view bytes);  ///< to the file, through the data section CRC
  void flush_chunk();

  McapWriterConfig config_;
  std::ofstream file_;
  std::filesystem::path path_;
  std::uint64_t offset_ = 0;  ///< bytes written so far
  Crc32 data_crc_;
  bool closed_ = false;

  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  std::map<std::uint16_t, std::uint32_t> next_sequence_;
  McapStatistics stats_;
  std::vector<McapChunkIndex> chunk_indexes_;

  // The open chunk: its records uncompressed, and per channel (log_time, offset) of each message.
  std::string chunk_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_message_index_;
  std::string scratch_;
  std::string compressed_;  ///< reused across chunks
};

}  // namespace stepaside::formats
