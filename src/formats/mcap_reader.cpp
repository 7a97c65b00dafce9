#include "formats/mcap_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <tuple>

#include "formats/format_error.hpp"
#include "formats/mcap_bytes.hpp"
#include "formats/mcap_compression.hpp"
#include "formats/mcap_crc32.hpp"

namespace stepaside::formats {

namespace {

struct Record {
  std::uint8_t opcode;
  std::uint64_t start;  ///< file (or chunk) offset of the opcode
  ByteReader content;
};

Record next_record(ByteReader& r) {
  const std::uint64_t start = r.offset();
  const std::uint8_t opcode = r.u8("record opcode");
  const std::uint64_t length = r.u64("record length");
  const std::uint64_t content_at = r.offset();
  return {opcode, start, ByteReader(r.bytes(length, fmt::format("record 0x{:02x} content", opcode)), content_at, "")};
}

// ByteReader keeps `what` by view; records re-wrap their content with the reader's name.
ByteReader named(const Record& rec, std::string_view name) {
  ByteReader c = rec.content;
  return ByteReader(c.rest(), rec.content.offset(), name);
}

McapSchema parse_schema(ByteReader r) {
  McapSchema s;
  s.id = r.u16("Schema.id");
  if (s.id == 0) r.fail("Schema.id is 0 (reserved for 'no schema')");
  s.name = r.string("Schema.name");
  s.encoding = r.string("Schema.encoding");
  s.data = r.string("Schema.data");
  return s;
}

std::map<std::string, std::string> parse_string_map(ByteReader r) {
  std::map<std::string, std::string> m;
  while (!r.done()) {
    std::string k(r.string("map key"));
    m[std::move(k)] = std::string(r.string("map value"));
  }
  return m;
}

McapChannel parse_channel(ByteReader r) {
  McapChannel c;
  c.id = r.u16("Channel.id");
  c.schema_id = r.u16("Channel.schema_id");
  c.topic = r.string("Channel.topic");
  c.message_encoding = r.string("Channel.message_encoding");
  c.metadata = parse_string_map(r.prefixed32("Channel.metadata"));
  return c;
}

McapStatistics parse_statistics(ByteReader r) {
  McapStatistics s;
  s.message_count = r.u64("Statistics.message_count");
  s.schema_count = r.u16("Statistics.schema_count");
  s.channel_count = r.u32("Statistics.channel_count");
  s.attachment_count = r.u32("Statistics.attachment_count");
  s.metadata_count = r.u32("Statistics.metadata_count");
  s.chunk_count = r.u32("Statistics.chunk_count");
  s.message_start_time = r.u64("Statistics.message_start_time");
  s.message_end_time = r.u64("Statistics.message_end_time");
  ByteReader counts = r.prefixed32("Statistics.channel_message_counts");
  while (!counts.done()) {
    const std::uint16_t id = counts.u16("channel id");
    s.channel_message_counts[id] = counts.u64("message count");
  }
  return s;
}

McapChunkIndex parse_chunk_index(ByteReader r) {
  McapChunkIndex c;
  c.message_start_time = r.u64("ChunkIndex.message_start_time");
  c.message_end_time = r.u64("ChunkIndex.message_end_time");
  c.chunk_start_offset = r.u64("ChunkIndex.chunk_start_offset");
  c.chunk_length = r.u64("ChunkIndex.chunk_length");
  ByteReader offsets = r.prefixed32("ChunkIndex.message_index_offsets");
  while (!offsets.done()) {
    const std::uint16_t id = offsets.u16("channel id");
    c.message_index_offsets[id] = offsets.u64("message index offset");
  }
  c.message_index_length = r.u64("ChunkIndex.message_index_length");
  c.compression = r.string("ChunkIndex.compression");
  c.compressed_size = r.u64("ChunkIndex.compressed_size");
  c.uncompressed_size = r.u64("ChunkIndex.uncompressed_size");
  return c;
}

struct MessageRecord {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::string_view data;
};

MessageRecord parse_message(ByteReader r) {
  MessageRecord m;
  m.channel_id = r.u16("Message.channel_id");
  m.sequence = r.u32("Message.sequence");
  m.log_time = r.u64("Message.log_time");
  m.publish_time = r.u64("Message.publish_time");
  m.data = r.rest();
  return m;
}

// The records of a Chunk, decompressed and CRC-checked.
std::string chunk_records(ByteReader r, const McapReaderConfig& config, const std::string& name) {
  const std::uint64_t at = r.offset();
  r.u64("Chunk.message_start_time");
  r.u64("Chunk.message_end_time");
  const std::uint64_t uncompressed_size = r.u64("Chunk.uncompressed_size");
  const std::uint32_t crc = r.u32("Chunk.uncompressed_crc");
  const std::string_view compression = r.string("Chunk.compression");
  const std::string_view data = r.bytes(r.u64("Chunk.records length"), "Chunk.records");
  const std::string where = fmt::format("{}: chunk at byte {}", name, at - kMcapRecordHeaderSize);
  std::string records = decompress_chunk(compression, data, uncompressed_size,
                                         static_cast<std::uint64_t>(std::max(0.0, config.max_chunk_mib) * 1048576.0),
                                         where);
  if (config.validate_crcs && crc != 0 && crc32(records) != crc)
    throw FormatError(fmt::format("{}: CRC mismatch (stored {:08x}, computed {:08x})", where, crc, crc32(records)));
  return records;
}

}  // namespace

McapReader McapReader::open(const std::filesystem::path& path, McapReaderConfig config) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(fmt::format("{}: cannot open", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return McapReader(std::move(ss).str(), path.string(), config);
}

McapReader::McapReader(std::string bytes, std::string name, McapReaderConfig config)
    : bytes_(std::move(bytes)), name_(std::move(name)), config_(config) {
  ByteReader r(bytes_, 0, name_);
  if (r.bytes(kMcapMagic.size(), "leading magic") != kMcapMagic) r.fail("not an MCAP file (bad magic)");
  Record header = next_record(r);
  if (header.opcode != static_cast<std::uint8_t>(McapOpcode::kHeader))
    throw FormatError(fmt::format("{}: byte 8: first record is 0x{:02x}, not a Header", name_, header.opcode));
  ByteReader h = named(header, name_);
  profile_ = h.string("Header.profile");
  library_ = h.string("Header.library");
  data_start_ = r.offset();
  data_end_ = bytes_.size();
  read_footer_and_summary();
}

void McapReader::read_footer_and_summary() {
  const std::size_t tail = kMcapFooterRecordSize + kMcapMagic.size();
  if (bytes_.size() < data_start_ + tail ||
      std::string_view(bytes_).substr(bytes_.size() - kMcapMagic.size()) != kMcapMagic)
    return;  // no footer: truncated or still being written; only read_linear can help
  const std::uint64_t footer_at = bytes_.size() - tail;
  ByteReader f(std::string_view(bytes_).substr(footer_at, kMcapFooterRecordSize), footer_at, name_);
  if (f.u8("Footer opcode") != static_cast<std::uint8_t>(McapOpcode::kFooter) || f.u64("Footer length") != 20)
    throw FormatError(fmt::format("{}: byte {}: the record before the final magic is not a Footer", name_, footer_at));
  const std::uint64_t summary_start = f.u64("Footer.summary_start");
  const std::uint64_t summary_offset_start = f.u64("Footer.summary_offset_start");
  const std::uint32_t summary_crc = f.u32("Footer.summary_crc");
  data_end_ = footer_at;
  if (summary_start == 0) return;
  if (summary_start < data_start_ || summary_start > footer_at)
    throw FormatError(fmt::format("{}: Footer.summary_start {} is outside the file's records", name_, summary_start));
  if (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_at))
    throw FormatError(
        fmt::format("{}: Footer.summary_offset_start {} is outside the summary", name_, summary_offset_start));
  data_end_ = summary_start;
  if (config_.validate_crcs && summary_crc != 0) {
    // From the summary start through Footer.summary_offset_start (the field before the CRC).
    const std::uint32_t crc = crc32(std::string_view(bytes_).substr(
        summary_start, footer_at + kMcapRecordHeaderSize + 16 - summary_start));
    if (crc != summary_crc)
      throw FormatError(fmt::format("{}: summary CRC mismatch (stored {:08x}, computed {:08x})", name_, summary_crc, crc));
  }
  const std::uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer_at;
  ByteReader s(std::string_view(bytes_).substr(summary_start, summary_end - summary_start), summary_start, name_);
  while (!s.done()) {
    const Record rec = next_record(s);
    switch (static_cast<McapOpcode>(rec.opcode)) {
      case McapOpcode::kSchema: {
        McapSchema schema = parse_schema(named(rec, name_));
        schemas_[schema.id] = std::move(schema);
        break;
      }
      case McapOpcode::kChannel: {
        McapChannel channel = parse_channel(named(rec, name_));
        channels_[channel.id] = std::move(channel);
        break;
      }
      case McapOpcode::kStatistics: statistics_ = parse_statistics(named(rec, name_)); break;
      case McapOpcode::kChunkIndex: chunk_indexes_.push_back(parse_chunk_index(named(rec, name_))); break;
      default: break;  // attachment and metadata indexes, future records: not needed here
    }
  }
  if (summary_offset_start == 0) return;
  ByteReader o(std::string_view(bytes_).substr(summary_offset_start, footer_at - summary_offset_start),
               summary_offset_start, name_);
  while (!o.done()) {
    const Record rec = next_record(o);
    if (rec.opcode != static_cast<std::uint8_t>(McapOpcode::kSummaryOffset)) continue;
    ByteReader c = named(rec, name_);
    const std::uint8_t group = c.u8("SummaryOffset.group_opcode");
    const std::uint64_t start = c.u64("SummaryOffset.group_start");
    summary_offsets_[group] = {start, c.u64("SummaryOffset.group_length")};
  }
}

const McapSchema* McapReader::schema_of(const McapChannel& channel, std::uint64_t at) const {
  if (channel.schema_id == 0) return nullptr;
  const auto it = schemas_.find(channel.schema_id);
  if (it == schemas_.end())
    throw FormatError(fmt::format("{}: byte {}: channel {} ('{}') names unknown schema {}", name_, at, channel.id,
                                  channel.topic, channel.schema_id));
  return &it->second;
}

void McapReader::read_indexed(const McapMessageCallback& on_message) const {
  if (!indexed()) throw FormatError(fmt::format("{}: file is not indexed (no chunk indexes in a summary)", name_));
  struct Entry {
    std::uint64_t log_time;
    std::size_t chunk;
    std::uint64_t offset;
    std::uint16_t channel;
  };
  std::vector<Entry> entries;
  std::vector<std::size_t> remaining(chunk_indexes_.size(), 0);
  const std::string_view data(bytes_.data(), static_cast<std::size_t>(data_end_));
  for (std::size_t i = 0; i < chunk_indexes_.size(); ++i) {
    const McapChunkIndex& ci = chunk_indexes_[i];
    if (ci.chunk_start_offset < data_start_ || ci.chunk_start_offset > data.size() ||
        ci.chunk_length > data.size() - ci.chunk_start_offset)
      throw FormatError(fmt::format("{}: chunk index {} points at bytes {}+{}, outside the data section", name_, i,
                                    ci.chunk_start_offset, ci.chunk_length));
    for (const auto& [channel, offset] : ci.message_index_offsets) {
      if (offset < data_start_ || offset >= data.size())
        throw FormatError(fmt::format("{}: message index offset {} is outside the data section", name_, offset));
      if (!channels_.contains(channel))
        throw FormatError(fmt::format("{}: byte {}: message index for unknown channel {}", name_, offset, channel));
      ByteReader r(data.substr(offset), offset, name_);
      const Record rec = next_record(r);
      if (rec.opcode != static_cast<std::uint8_t>(McapOpcode::kMessageIndex))
        throw FormatError(fmt::format("{}: byte {}: expected a MessageIndex, found record 0x{:02x}", name_, offset,
                                      rec.opcode));
      ByteReader c = named(rec, name_);
      if (c.u16("MessageIndex.channel_id") != channel) c.fail("MessageIndex is for another channel than its index says");
      ByteReader list = c.prefixed32("MessageIndex.records");
      if (list.remaining() % 16 != 0) list.fail("MessageIndex.records is not a whole number of (time, offset) pairs");
      while (!list.done()) {
        const std::uint64_t t = list.u64("log_time");
        entries.push_back({t, i, list.u64("offset"), channel});
        ++remaining[i];
      }
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.log_time, a.chunk, a.offset) < std::tie(b.log_time, b.chunk, b.offset);
  });

  // Chunks are decompressed when first needed and dropped after their last message, so only
  // chunks that overlap in time are held at once.
  std::map<std::size_t, std::string> open_chunks;
  for (const Entry& e : entries) {
    auto it = open_chunks.find(e.chunk);
    if (it == open_chunks.end()) {
      const McapChunkIndex& ci = chunk_indexes_[e.chunk];
      ByteReader r(data.substr(ci.chunk_start_offset, ci.chunk_length), ci.chunk_start_offset, name_);
      const Record rec = next_record(r);
      if (rec.opcode != static_cast<std::uint8_t>(McapOpcode::kChunk))
        throw FormatError(fmt::format("{}: byte {}: chunk index points at record 0x{:02x}, not a Chunk", name_,
                                      ci.chunk_start_offset, rec.opcode));
      it = open_chunks.emplace(e.chunk, chunk_records(named(rec, name_), config_, name_)).first;
    }
    const std::string& records = it->second;
    const std::string where = fmt::format("{} (chunk at byte {})", name_, chunk_indexes_[e.chunk].chunk_start_offset);
    if (e.offset >= records.size())
      throw FormatError(fmt::format("{}: message index offset {} is past the chunk's {} bytes", where, e.offset,
                                    records.size()));
    ByteReader r(std::string_view(records).substr(e.offset), e.offset, where);
    const Record rec = next_record(r);
    if (rec.opcode != static_cast<std::uint8_t>(McapOpcode::kMessage))
      r.fail(fmt::format("message index points at record 0x{:02x}, not a Message", rec.opcode));
    const MessageRecord m = parse_message(named(rec, where));
    if (m.channel_id != e.channel) r.fail("message is on another channel than its index says");
    const McapChannel& channel = channels_.at(m.channel_id);
    on_message({channel, schema_of(channel, e.offset), m.sequence, m.log_time, m.publish_time, m.data});
    if (--remaining[e.chunk] == 0) open_chunks.erase(it);
  }
}

std::uint64_t McapReader::read_linear(const McapMessageCallback& on_message) {
  std::uint64_t count = 0;
  auto handle = [&](const Record& rec, std::string_view where, bool in_chunk) -> bool {
    switch (static_cast<McapOpcode>(rec.opcode)) {
      case McapOpcode::kSchema: {
        McapSchema schema = parse_schema(named(rec, where));
        schemas_[schema.id] = std::move(schema);
        return true;
      }
      case McapOpcode::kChannel: {
        McapChannel channel = parse_channel(named(rec, where));
        channels_[channel.id] = std::move(channel);
        return true;
      }
      case McapOpcode::kMessage: {
        const MessageRecord m = parse_message(named(rec, where));
        const auto it = channels_.find(m.channel_id);
        if (it == channels_.end())
          throw FormatError(fmt::format("{}: byte {}: message on channel {}, which no Channel record defined yet",
                                        where, rec.start, m.channel_id));
        on_message({it->second, schema_of(it->second, rec.start), m.sequence, m.log_time, m.publish_time, m.data});
        ++count;
        return true;
      }
      case McapOpcode::kChunk: {
        if (in_chunk) throw FormatError(fmt::format("{}: byte {}: chunk inside a chunk", where, rec.start));
        return true;  // handled by the caller, which owns the decompressed records
      }
      case McapOpcode::kDataEnd:
      case McapOpcode::kFooter: return in_chunk;  // outside a chunk: the end of the data section
      default: return true;  // indexes, attachments, metadata: not messages
    }
  };

  ByteReader r(std::string_view(bytes_).substr(data_start_), data_start_, name_);
  while (!r.done()) {
    const Record rec = next_record(r);
    if (rec.opcode == static_cast<std::uint8_t>(McapOpcode::kChunk)) {
      const std::string records = chunk_records(named(rec, name_), config_, name_);
      const std::string where = fmt::format("{} (chunk at byte {})", name_, rec.start);
      ByteReader inner(records, 0, where);
      while (!inner.done()) handle(next_record(inner), where, true);
      continue;
    }
    if (handle(rec, name_, false)) continue;
    if (rec.opcode == static_cast<std::uint8_t>(McapOpcode::kDataEnd)) {
      const std::uint32_t stored = named(rec, name_).u32("DataEnd.data_section_crc");
      // The data section CRC covers every byte from the start of the file up to DataEnd.
      if (config_.validate_crcs && stored != 0) {
        const std::uint32_t crc = crc32(std::string_view(bytes_).substr(0, rec.start));
        if (crc != stored)
          throw FormatError(
              fmt::format("{}: data section CRC mismatch (stored {:08x}, computed {:08x})", name_, stored, crc));
      }
    }
    return count;
  }
  throw FormatError(fmt::format("{}: file ends at byte {} before DataEnd (truncated?)", name_, bytes_.size()));
}

}  // namespace stepaside::formats
