#include "formats/mcap_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/cpu_time.hpp"
#include "formats/mcap_bytes.hpp"
#include "formats/mcap_compression.hpp"

namespace stepaside::formats {

namespace {

// Appends `opcode, length, content` where `content` is written by `fill` (the length is patched
// in afterwards). Returns the record's size.
template <class Fill>
std::size_t append_record(std::string& out, McapOpcode opcode, Fill&& fill) {
  ByteWriter w(out);
  const std::size_t start = out.size();
  w.u8(static_cast<std::uint8_t>(opcode));
  w.u64(0);
  fill(w);
  w.patch_u64(start + 1, out.size() - start - kMcapRecordHeaderSize);
  return out.size() - start;
}

void append_schema(std::string& out, const McapSchema& s) {
  append_record(out, McapOpcode::kSchema, [&](ByteWriter& w) {
    w.u16(s.id);
    w.string(s.name);
    w.string(s.encoding);
    w.string(s.data);  // Bytes with a u32 length: the same layout as a String
  });
}

void append_channel(std::string& out, const McapChannel& c) {
  append_record(out, McapOpcode::kChannel, [&](ByteWriter& w) {
    w.u16(c.id);
    w.u16(c.schema_id);
    w.string(c.topic);
    w.string(c.message_encoding);
    std::string map;
    ByteWriter m(map);
    for (const auto& [k, v] : c.metadata) {
      m.string(k);
      m.string(v);
    }
    w.string(map);
  });
}

void append_statistics(std::string& out, const McapStatistics& s) {
  append_record(out, McapOpcode::kStatistics, [&](ByteWriter& w) {
    w.u64(s.message_count);
    w.u16(s.schema_count);
    w.u32(s.channel_count);
    w.u32(s.attachment_count);
    w.u32(s.metadata_count);
    w.u32(s.chunk_count);
    w.u64(s.message_start_time);
    w.u64(s.message_end_time);
    w.u32(static_cast<std::uint32_t>(s.channel_message_counts.size() * 10));
    for (const auto& [id, n] : s.channel_message_counts) {
      w.u16(id);
      w.u64(n);
    }
  });
}

void append_chunk_index(std::string& out, const McapChunkIndex& c) {
  append_record(out, McapOpcode::kChunkIndex, [&](ByteWriter& w) {
    w.u64(c.message_start_time);
    w.u64(c.message_end_time);
    w.u64(c.chunk_start_offset);
    w.u64(c.chunk_length);
    w.u32(static_cast<std::uint32_t>(c.message_index_offsets.size() * 10));
    for (const auto& [id, off] : c.message_index_offsets) {
      w.u16(id);
      w.u64(off);
    }
    w.u64(c.message_index_length);
    w.string(c.compression);
    w.u64(c.compressed_size);
    w.u64(c.uncompressed_size);
  });
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterConfig config, std::string_view library)
    : config_(std::move(config)), path_(path) {
  if (config_.compression != "" && config_.compression != "zstd")
    throw std::invalid_argument(fmt::format("mcap: compression '{}' is not supported (use 'zstd' or '')",
                                            config_.compression));
  if (config_.chunk_size <= 0) throw std::invalid_argument("mcap: chunk_size must be > 0");
  file_.open(path, std::ios::binary | std::ios::trunc);
  if (!file_) throw std::runtime_error(fmt::format("{}: cannot open for writing", path.string()));
  std::string head(kMcapMagic);
  append_record(head, McapOpcode::kHeader, [&](ByteWriter& w) {
    w.string(config_.profile);
    w.string(library);
  });
  write_out(head);
  if (config_.background) thread_ = std::thread([this] { chunk_thread(); });
}

McapWriter::~McapWriter() {
  if (!closed_) {
    try {
      close();
    } catch (const std::exception&) {
      // A destructor must not throw; callers that care call close() themselves.
    }
  }
  if (thread_.joinable()) {  // close() failed before stopping it
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
}

void McapWriter::chunk_thread() {
  std::unique_lock lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return job_pending_ || stopping_; });
    if (!job_pending_) return;  // stopping, nothing left
    lock.unlock();
    try {
      write_chunk(job_);
    } catch (...) {
      lock.lock();
      thread_error_ = std::current_exception();
      job_pending_ = false;
      changed_.notify_all();
      continue;
    }
    lock.lock();
    job_pending_ = false;
    changed_.notify_all();
  }
}

void McapWriter::wait_for_chunk_thread() {
  if (!thread_.joinable()) return;
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !job_pending_; });
  if (thread_error_) std::rethrow_exception(std::exchange(thread_error_, nullptr));
}

void McapWriter::write_out(std::string_view bytes) {
  file_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (config_.data_section_crc) data_crc_.update(bytes);
  offset_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (closed_) throw std::logic_error("mcap: add_schema after close");
  wait_for_chunk_thread();  // it may be writing to the file
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max() - 1)
    throw std::invalid_argument("mcap: too many schemas");
  McapSchema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::string(name), std::string(encoding),
               std::string(data)};
  scratch_.clear();
  append_schema(scratch_, s);
  write_out(scratch_);
  schemas_.push_back(std::move(s));
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (closed_) throw std::logic_error("mcap: add_channel after close");
  wait_for_chunk_thread();
  if (schema_id > schemas_.size())
    throw std::invalid_argument(fmt::format("mcap: channel '{}' names unknown schema {}", topic, schema_id));
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("mcap: too many channels");
  // Channel ids start at 0 in the spec's examples, but @mcap/core treats 0 like any other id;
  // starting at 1 keeps 0 free to mean "none" in our own APIs.
  McapChannel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, std::string(topic),
                std::string(message_encoding), metadata};
  scratch_.clear();
  append_channel(scratch_, c);
  write_out(scratch_);
  channels_.push_back(std::move(c));
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  stats_.channel_message_counts[channels_.back().id] = 0;
  return channels_.back().id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                       std::string_view data) {
  char* out = begin_message(channel_id, log_time, publish_time, data.size());
  if (!data.empty()) std::memcpy(out, data.data(), data.size());
  end_message();
}

char* McapWriter::begin_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                                std::size_t size) {
  if (closed_) throw std::logic_error("mcap: write after close");
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument(fmt::format("mcap: write to unknown channel {}", channel_id));
  std::string& records = chunk_.records;
  if (records.empty()) chunk_.start_time = chunk_.end_time = log_time;
  chunk_.start_time = std::min(chunk_.start_time, log_time);
  chunk_.end_time = std::max(chunk_.end_time, log_time);
  chunk_.message_index[channel_id].emplace_back(log_time, records.size());
  const std::uint32_t sequence = next_sequence_[channel_id]++;
  ByteWriter w(records);
  w.u8(static_cast<std::uint8_t>(McapOpcode::kMessage));
  w.u64(2 + 4 + 8 + 8 + size);
  w.u16(channel_id);
  w.u32(sequence);
  w.u64(log_time);
  w.u64(publish_time);

  if (stats_.message_count == 0) stats_.message_start_time = stats_.message_end_time = log_time;
  stats_.message_start_time = std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  const std::size_t at = records.size();
  // Grown geometrically by hand: resize() alone may reallocate to the exact size every time.
  if (records.capacity() < at + size) records.reserve(std::max(2 * records.capacity(), at + size));
  records.resize(at + size);
  return records.data() + at;
}

void McapWriter::end_message() {
  if (chunk_.records.size() >= static_cast<std::size_t>(config_.chunk_size)) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.records.empty()) return;
  ++stats_.chunk_count;
  if (!thread_.joinable()) {
    write_chunk(chunk_);
    return;
  }
  wait_for_chunk_thread();
  {
    const std::lock_guard lock(mutex_);
    std::swap(job_, chunk_);  // the thread left job_ cleared, its buffer's capacity kept
    job_pending_ = true;
  }
  changed_.notify_all();
}

void McapWriter::write_chunk(ChunkJob& job) {
  const CpuTimer timer(chunk_cpu_seconds_);
  const std::string_view records = config_.compression == "zstd"
                                       ? zstd_compress(job.records, config_.zstd_level, compressed_)
                                       : std::string_view(job.records);

  McapChunkIndex index;
  index.message_start_time = job.start_time;
  index.message_end_time = job.end_time;
  index.chunk_start_offset = offset_;
  index.compression = config_.compression;
  index.compressed_size = records.size();
  index.uncompressed_size = job.records.size();

  // The Chunk record's fields, then its records straight from the (compressed) buffer.
  std::string head;
  ByteWriter h(head);
  h.u8(static_cast<std::uint8_t>(McapOpcode::kChunk));
  h.u64(8 + 8 + 8 + 4 + 4 + config_.compression.size() + 8 + records.size());
  h.u64(job.start_time);
  h.u64(job.end_time);
  h.u64(job.records.size());
  h.u32(crc32(job.records));
  h.string(config_.compression);
  h.u64(records.size());
  index.chunk_length = head.size() + records.size();
  write_out(head);
  write_out(records);

  // One MessageIndex per channel with messages in this chunk, right after it (ascending ids).
  std::string indexes;
  for (const auto& [channel, entries] : job.message_index) {
    index.message_index_offsets[channel] = offset_ + indexes.size();
    // Init-captures: C++20 lets a lambda capture structured bindings, clang 14 does not yet.
    append_record(indexes, McapOpcode::kMessageIndex, [id = channel, &list = entries](ByteWriter& w) {
      w.u16(id);
      w.u32(static_cast<std::uint32_t>(list.size() * 16));
      for (const auto& [t, off] : list) {
        w.u64(t);
        w.u64(off);
      }
    });
  }
  index.message_index_length = indexes.size();
  write_out(indexes);

  chunk_indexes_.push_back(std::move(index));
  job.records.clear();
  job.message_index.clear();
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  if (thread_.joinable()) {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();  // it writes the job in flight first
    if (thread_error_) std::rethrow_exception(std::exchange(thread_error_, nullptr));
  }

  scratch_.clear();
  append_record(scratch_, McapOpcode::kDataEnd,
                [&](ByteWriter& w) { w.u32(config_.data_section_crc ? data_crc_.value() : 0); });  // 0: none
  write_out(scratch_);

  // Summary: each record type in its own group, with a SummaryOffset per group. Channels come
  // before Statistics (it has per-channel counts), as the spec asks.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  struct Group {
    McapOpcode opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](McapOpcode opcode, auto&& fill) {
    const std::size_t before = summary.size();
    fill();
    if (summary.size() > before) groups.push_back({opcode, summary_start + before, summary.size() - before});
  };
  group(McapOpcode::kSchema, [&] {
    for (const auto& s : schemas_) append_schema(summary, s);
  });
  group(McapOpcode::kChannel, [&] {
    for (const auto& c : channels_) append_channel(summary, c);
  });
  group(McapOpcode::kStatistics, [&] { append_statistics(summary, stats_); });
  group(McapOpcode::kChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) append_chunk_index(summary, c);
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups)
    append_record(summary, McapOpcode::kSummaryOffset, [&](ByteWriter& w) {
      w.u8(static_cast<std::uint8_t>(g.opcode));
      w.u64(g.start);
      w.u64(g.length);
    });

  // The summary CRC covers the summary, the SummaryOffsets and the Footer up to its crc field.
  ByteWriter w(summary);
  w.u8(static_cast<std::uint8_t>(McapOpcode::kFooter));
  w.u64(8 + 8 + 4);
  w.u64(summary_start);
  w.u64(summary_offset_start);
  w.u32(crc32(summary));
  w.bytes(kMcapMagic);
  write_out(summary);
  file_.close();
  if (!file_) throw std::runtime_error(fmt::format("{}: write failed", path_.string()));
}

}  // namespace stepaside::formats
