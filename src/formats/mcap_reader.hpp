#pragma once
// formats::McapReader: reads MCAP files, indexed (through the summary's ChunkIndex and the
// MessageIndex records, as Foxglove does) or linearly (every record of the data section in file
// order, for files without a summary). Every length and offset is checked against the file and
// every CRC that is present (chunk, data section, summary) is validated unless disabled, so a
// truncated or corrupt file throws FormatError ("run.mcap: byte 1234: ...") instead of crashing
// or allocating what the file does not hold.
//
//   const auto r = formats::McapReader::open("run.mcap");
//   r.read_indexed([&](const formats::McapMessageView& m) { ... m.channel.topic, m.data ... });

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "formats/mcap_records.hpp"

namespace stepaside::formats {

struct McapReaderConfig {
  bool validate_crcs = true;
  double max_chunk_mib = 256.0;

  template <class V>
  void visit(V& v) {
    v("validate_crcs", validate_crcs, "check chunk, data section and summary CRCs (non-zero ones)");
    v("max_chunk_mib", max_chunk_mib, "largest uncompressed chunk accepted, MiB (bounds memory on lying files)");
  }
};

/// One message as the reader hands it out; `data` points into the reader's buffers and is valid
/// only during the callback.
struct McapMessageView {
  const McapChannel& channel;
  const McapSchema* schema;  ///< nullptr when the channel has none
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;  ///< ns
  std::string_view data;
};

using McapMessageCallback = std::function<void(const McapMessageView&)>;

class McapReader {
 public:
  /// Reads the whole file and parses Header, Footer and (if present) the summary.
  static McapReader open(const std::filesystem::path& path, McapReaderConfig config = {});
  /// The same on bytes in memory; `name` is used in error messages.
  McapReader(std::string bytes, std::string name, McapReaderConfig config = {});

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  /// True when the file has a summary with chunk indexes (the seekable path).
  bool indexed() const { return !chunk_indexes_.empty(); }
  /// From the summary (and, after read_linear, from the data section too).
  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  const std::optional<McapStatistics>& statistics() const { return statistics_; }
  const std::vector<McapChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  /// SummaryOffset records: group opcode -> (start, length).
  const std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>>& summary_offsets() const {
    return summary_offsets_;
  }

  /// Every message through the chunk and message indexes, in log_time order (file order among
  /// equal times). Checks that each index entry points at a Message of its channel. Throws
  /// FormatError if the file is not indexed or is inconsistent.
  void read_indexed(const McapMessageCallback& on_message) const;
  /// Every record of the data section in file order (chunks decompressed), validating the data
  /// section CRC at DataEnd; schemas and channels met on the way are added. Returns the message
  /// count. A file that ends before DataEnd throws FormatError after delivering what it held.
  std::uint64_t read_linear(const McapMessageCallback& on_message);

 private:
  void read_footer_and_summary();
  const McapSchema* schema_of(const McapChannel& channel, std::uint64_t at) const;

  std::string bytes_;
  std::string name_;
  McapReaderConfig config_;
  std::string profile_, library_;
  std::uint64_t data_start_ = 0;  ///< first record after the Header
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::optional<McapStatistics> statistics_;
  std::vector<McapChunkIndex> chunk_indexes_;
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> summary_offsets_;
  std::uint64_t data_end_ = 0;  ///< end of the data section: summary start, else the Footer
};

}  // namespace stepaside::formats
