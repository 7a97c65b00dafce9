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

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "formats/mcap_crc32.hpp"
#include "formats/mcap_records.hpp"

namespace stepaside::formats {

/// A time in seconds as an MCAP log or publish time: nanoseconds, rounded. The caller keeps
/// `seconds` a valid time (finite, >= 0; ROS 2 stamps end before 2^31 s).
inline std::uint64_t mcap_time_ns(double seconds) { return static_cast<std::uint64_t>(std::llround(seconds * 1e9)); }

struct McapWriterConfig {
  std::string compression = "zstd";
  int zstd_level = 1;
  int chunk_size = 4 << 20;
  bool data_section_crc = true;
  std::string profile;
  /// Compress, checksum and write each full chunk on a thread of its own while the next one
  /// fills: a logging loop then pays only for encoding its messages (at most two chunks in memory).
  bool background = false;

  template <class V>
  void visit(V& v) {
    v("compression", compression, "chunk compression: 'zstd' or '' (none)");
    v("zstd_level", zstd_level, "zstd level: negative = faster and larger (down to -7 is useful), 1 .. 19 = smaller");
    v("chunk_size", chunk_size, "uncompressed bytes of messages after which a chunk is closed");
    v("data_section_crc", data_section_crc,
      "also checksum the whole data section in DataEnd (one more pass over every byte; each chunk has its own CRC)");
    v("profile", profile, "MCAP profile in the Header ('' when JSON and CDR channels are mixed; 'ros2' needs all CDR)");
    v("background", background, "compress and write full chunks on a second thread (the caller does not wait for them)");
  }
};

class McapWriter {
 public:
  /// Creates (truncates) `path` and writes the magic and Header. Throws std::runtime_error if
  /// the file cannot be opened and std::invalid_argument for a bad config.
  explicit McapWriter(const std::filesystem::path& path, McapWriterConfig config = {},
                      std::string_view library = "stepaside");
  /// Closes the file if close() was not called (errors are then swallowed: call close()).
  /// With `background`, a write error on the chunk thread is thrown by the next call that
  /// waits for it (write, add_schema, add_channel or close).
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
  /// The same for a message of `size` bytes that `fill(char* out)` writes in place, straight
  /// into the open chunk (a LiDAR frame encoded there is not copied twice on the way).
  template <class Fill>
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time, std::size_t size,
             Fill&& fill) {
    fill(begin_message(channel_id, log_time, publish_time, size));
    end_message();
  }
  /// Flushes the open chunk, writes DataEnd, the summary, the SummaryOffsets and the Footer.
  /// Throws std::runtime_error if the file could not be written.
  void close();

  const McapStatistics& statistics() const { return stats_; }
  /// CPU time spent compressing, checksumming and writing chunks, s (with `background`, on the
  /// chunk thread: read it after close()).
  double chunk_cpu_seconds() const { return chunk_cpu_seconds_; }
  /// Bytes written to the file so far (the open chunk, and with `background` the one in flight,
  /// are not yet among them).
  std::uint64_t bytes_written() const { return offset_; }

 private:
  /// A full chunk on its way to the file: its records uncompressed, and per channel (log_time,
  /// offset) of each message.
  struct ChunkJob {
    std::string records;
    std::uint64_t start_time = 0, end_time = 0;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> message_index;
  };
  void write_chunk(ChunkJob& job);  ///< compresses and writes it with its MessageIndex records
  void chunk_thread();
  void wait_for_chunk_thread();     ///< until the job in flight is written; rethrows its error
  void write_out(std::string_view bytes);  ///< to the file, through the data section CRC
  /// Appends a Message record's header to the chunk and returns where its `size` bytes go.
  char* begin_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time, std::size_t size);
  void end_message();  ///< closes the chunk once it is full
  void flush_chunk();

  McapWriterConfig config_;
  std::ofstream file_;
  std::filesystem::path path_;
  std::atomic<std::uint64_t> offset_ = 0;  ///< bytes written so far (atomic: see bytes_written)
  Crc32 data_crc_;
  bool closed_ = false;

  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  std::map<std::uint16_t, std::uint32_t> next_sequence_;
  McapStatistics stats_;
  std::vector<McapChunkIndex> chunk_indexes_;

  ChunkJob chunk_;  ///< the open chunk
  double chunk_cpu_seconds_ = 0.0;
  std::string scratch_;
  std::string compressed_;  ///< reused across chunks

  // With `background`: the chunk thread and the one job it may hold. Everything the job
  // writes (file_, offset_, data_crc_, chunk_indexes_, compressed_) is the thread's while
  // job_pending_; the caller's side touches it only after wait_for_chunk_thread().
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  ChunkJob job_;
  bool job_pending_ = false, stopping_ = false;
  std::exception_ptr thread_error_;
};

}  // namespace stepaside::formats
