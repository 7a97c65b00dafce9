#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "common/temp_dir.hpp"
#include "formats/format_error.hpp"
#include "formats/mcap_crc32.hpp"
#include "formats/mcap_reader.hpp"
#include "formats/mcap_writer.hpp"

namespace stepaside::formats {
namespace {

using McapTest = testing::TempDirTest;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Seen {
  std::string topic;
  std::uint64_t log_time;
  std::string data;
  std::uint32_t sequence;
};

std::vector<Seen> read_all(const McapReader& r) {
  std::vector<Seen> seen;
  r.read_indexed([&](const McapMessageView& m) {
    seen.push_back({m.channel.topic, m.log_time, std::string(m.data), m.sequence});
  });
  return seen;
}

// Two channels, messages spread over several small chunks, one of them out of time order.
std::filesystem::path write_sample(const std::filesystem::path& path, McapWriterConfig config = {}) {
  config.chunk_size = 200;
  McapWriter w(path, config);
  const auto s = w.add_schema("test/Blob", "jsonschema", R"({"type":"object"})");
  const auto a = w.add_channel(s, "/a", "json", {{"k", "v"}});
  const auto b = w.add_channel(s, "/b", "json");
  for (int i = 0; i < 20; ++i) w.write(i % 3 == 0 ? b : a, 1000u * (i + 1), 1000u * (i + 1), "{\"i\":" + std::to_string(i) + "}");
  w.write(a, 500, 500, "{\"late\":true}");
  w.close();
  return path;
}

TEST_F(McapTest, CrcMatchesTheIeeeCheckValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // the standard CRC-32 check value
  Crc32 c;                                     // incremental == one shot, across the 8-byte fold
  c.update("1234");
  c.update("56789");
  EXPECT_EQ(c.value(), 0xCBF43926u);
  EXPECT_EQ(crc32(""), 0u);
}

TEST_F(McapTest, RoundTripThroughTheIndexInTimeOrder) {
  const McapReader r = McapReader::open(write_sample(dir_ / "a.mcap"));
  ASSERT_TRUE(r.indexed());
  EXPECT_EQ(r.library(), "stepaside");
  EXPECT_GT(r.chunk_indexes().size(), 3u);
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channels().at(1).metadata.at("k"), "v");
  ASSERT_EQ(r.schemas().size(), 1u);
  EXPECT_EQ(r.schemas().at(1).name, "test/Blob");
  ASSERT_TRUE(r.statistics());
  EXPECT_EQ(r.statistics()->message_count, 21u);
  EXPECT_EQ(r.statistics()->message_start_time, 500u);
  EXPECT_EQ(r.statistics()->message_end_time, 20000u);
  EXPECT_EQ(r.statistics()->channel_message_counts.at(2), 7u);
  EXPECT_EQ(r.statistics()->chunk_count, r.chunk_indexes().size());
  for (auto op : {McapOpcode::kSchema, McapOpcode::kChannel, McapOpcode::kStatistics, McapOpcode::kChunkIndex})
    EXPECT_TRUE(r.summary_offsets().contains(static_cast<std::uint8_t>(op)));

  const auto seen = read_all(r);
  ASSERT_EQ(seen.size(), 21u);
  EXPECT_EQ(seen.front().data, "{\"late\":true}");  // sorted by log time across chunks
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_LE(seen[i - 1].log_time, seen[i].log_time);
  EXPECT_EQ(seen[1].topic, "/b");
  EXPECT_EQ(seen[1].data, "{\"i\":0}");
  EXPECT_EQ(seen[2].sequence, 0u);  // per-channel sequence numbers
  EXPECT_EQ(seen[3].sequence, 1u);
}

TEST_F(McapTest, LinearReadSeesTheSameMessagesInFileOrder) {
  for (const std::string compression : {"zstd", ""}) {
    McapWriterConfig config;
    config.compression = compression;
    McapReader r = McapReader::open(write_sample(dir_ / "b.mcap", config));
    std::vector<std::string> data;
    EXPECT_EQ(r.read_linear([&](const McapMessageView& m) { data.emplace_back(m.data); }), 21u);
    ASSERT_EQ(data.size(), 21u);
    EXPECT_EQ(data.front(), "{\"i\":0}");
    EXPECT_EQ(data.back(), "{\"late\":true}");
    EXPECT_EQ(read_all(r).size(), 21u) << compression;
  }
}

TEST_F(McapTest, MessagesWrittenInPlaceReadBackLikeCopiedOnes) {
  // Large in-place messages cross many chunk boundaries; the file must equal one written from copies.
  McapWriterConfig config;
  config.chunk_size = 1000;
  auto write = [&](const std::filesystem::path& path, bool in_place) {
    McapWriter w(path, config);
    const auto c = w.add_channel(w.add_schema("test/Blob", "jsonschema", "{}"), "/big", "json");
    for (int i = 0; i < 12; ++i) {
      const std::string data(static_cast<std::size_t>(300 * i), static_cast<char>('a' + i));
      if (in_place)
        w.write(c, 10u * i, 10u * i, data.size(), [&](char* out) { std::memcpy(out, data.data(), data.size()); });
      else
        w.write(c, 10u * i, 10u * i, data);
    }
    w.close();
    return path;
  };
  const auto in_place = write(dir_ / "in_place.mcap", true);
  EXPECT_EQ(slurp(in_place), slurp(write(dir_ / "copied.mcap", false)));
  const auto seen = read_all(McapReader::open(in_place));
  ASSERT_EQ(seen.size(), 12u);
  EXPECT_EQ(seen[0].data, "");
  EXPECT_EQ(seen[11].data, std::string(3300, 'l'));
}

TEST_F(McapTest, TheBackgroundChunkThreadWritesTheSameFile) {
  // Chunks are small, so many are in flight while messages and a late channel are added.
  auto write = [&](const std::filesystem::path& path, bool background) {
    McapWriterConfig config;
    config.chunk_size = 300;
    config.background = background;
    McapWriter w(path, config);
    const auto s = w.add_schema("test/Blob", "jsonschema", "{}");
    const auto a = w.add_channel(s, "/a", "json");
    for (int i = 0; i < 200; ++i) {
      w.write(a, 10u * i, 10u * i, std::string(static_cast<std::size_t>(i % 50), 'x'));
      if (i == 100) {
        const auto b = w.add_channel(s, "/late", "json");
        w.write(b, 5, 5, "{}");
      }
    }
    w.close();
    return path;
  };
  const auto background = write(dir_ / "background.mcap", true);
  EXPECT_EQ(slurp(background), slurp(write(dir_ / "inline.mcap", false)));
  EXPECT_EQ(read_all(McapReader::open(background)).size(), 201u);
}

TEST_F(McapTest, AFileThatCannotBeWrittenFailsAtCloseInBothModes) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  for (const bool background : {false, true}) {
    McapWriterConfig config;
    config.chunk_size = 1000;
    config.background = background;
    McapWriter w("/dev/full", config);
    const auto c = w.add_channel(w.add_schema("test/Blob", "jsonschema", "{}"), "/a", "json");
    for (int i = 0; i < 50; ++i) w.write(c, i, i, std::string(500, 'y'));
    EXPECT_THROW(w.close(), std::runtime_error) << background;
  }
}

TEST_F(McapTest, WithoutDataSectionCrcDataEndSaysNone) {
  McapWriterConfig config;
  config.data_section_crc = false;
  config.zstd_level = -3;
  const std::string f = slurp(write_sample(dir_ / "n.mcap", config));
  const McapReader probe(f, "n.mcap");
  // DataEnd (opcode, length 4, crc) sits right before the summary.
  const std::uint64_t data_end = probe.summary_offsets().at(static_cast<std::uint8_t>(McapOpcode::kSchema)).first - 13;
  ASSERT_EQ(static_cast<std::uint8_t>(f[data_end]), static_cast<std::uint8_t>(McapOpcode::kDataEnd));
  std::uint32_t crc = 1;
  std::memcpy(&crc, f.data() + data_end + 9, 4);
  EXPECT_EQ(crc, 0u);
  McapReader r(f, "n.mcap");
  EXPECT_EQ(r.read_linear([](const McapMessageView&) {}), 21u);
  EXPECT_EQ(read_all(r).size(), 21u);  // chunk CRCs are still there and checked
}

TEST_F(McapTest, AnEmptyFileIsValidAndHasNoMessages) {
  {
    McapWriter w(dir_ / "e.mcap");
    w.close();
  }
  McapReader r = McapReader::open(dir_ / "e.mcap");
  EXPECT_FALSE(r.indexed());
  EXPECT_EQ(r.read_linear([](const McapMessageView&) {}), 0u);
  EXPECT_THROW(r.read_indexed([](const McapMessageView&) {}), FormatError);
}

TEST_F(McapTest, WriterRejectsMisuse) {
  McapWriter w(dir_ / "m.mcap");
  EXPECT_THROW(w.add_channel(7, "/x", "json"), std::invalid_argument);
  EXPECT_THROW(w.write(3, 0, 0, "x"), std::invalid_argument);
  w.close();
  EXPECT_THROW(w.write(1, 0, 0, "x"), std::logic_error);
  McapWriterConfig lz4;
  lz4.compression = "lz4";
  EXPECT_THROW(McapWriter(dir_ / "n.mcap", lz4), std::invalid_argument);
}

TEST_F(McapTest, FlippedBytesFailTheCrcs) {
  const std::string good = slurp(write_sample(dir_ / "c.mcap"));
  const McapReader probe(good, "probe");
  const McapChunkIndex& ci = probe.chunk_indexes().front();
  // Inside the first chunk's compressed records: the chunk CRC (or zstd itself) must object.
  std::string bad_chunk = good;
  bad_chunk[ci.chunk_start_offset + ci.chunk_length - 3] ^= 0x40;
  const McapReader r1(bad_chunk, "bad_chunk.mcap");
  EXPECT_THROW(read_all(r1), FormatError);
  // With the chunk uncompressed, only the CRC can catch a flipped payload byte.
  McapWriterConfig raw;
  raw.compression = "";
  std::string plain = slurp(write_sample(dir_ / "d.mcap", raw));
  const McapChunkIndex ci2 = McapReader(plain, "p").chunk_indexes().front();
  plain[ci2.chunk_start_offset + ci2.chunk_length - 2] ^= 0x01;
  try {
    read_all(McapReader(plain, "plain.mcap"));
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC mismatch"), std::string::npos) << e.what();
  }
  McapReaderConfig no_crc;
  no_crc.validate_crcs = false;
  EXPECT_EQ(read_all(McapReader(plain, "plain.mcap", no_crc)).size(), 21u);
  // In the data section before DataEnd: linear read checks the data section CRC.
  McapReader r3(plain, "plain.mcap");
  EXPECT_THROW(r3.read_linear([](const McapMessageView&) {}), FormatError);
  // In the summary: caught when the file is opened.
  std::string bad_summary = good;
  bad_summary[bad_summary.size() - 8 - kMcapFooterRecordSize - 5] ^= 0x10;
  EXPECT_THROW(McapReader(bad_summary, "bad_summary.mcap"), FormatError);
}

TEST_F(McapTest, TruncatedFilesGiveAClearErrorAtEveryLength) {
  const std::string good = slurp(write_sample(dir_ / "t.mcap"));
  for (std::size_t n = 0; n < good.size(); n += 7) {
    const std::string cut = good.substr(0, n);
    try {
      McapReader r(cut, "cut.mcap");
      r.read_linear([](const McapMessageView&) {});
      // Only a cut inside the final magic-less tail can still read the whole data section.
      EXPECT_GT(n, good.size() / 2) << "cut at " << n << " read without error";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.mcap"), std::string::npos) << e.what();
    }
  }
}

TEST_F(McapTest, LyingSizesAreRefusedWithoutAllocating) {
  McapWriterConfig raw;
  raw.compression = "";
  std::string f = slurp(write_sample(dir_ / "l.mcap", raw));
  const McapChunkIndex ci = McapReader(f, "l").chunk_indexes().front();
  // Chunk.uncompressed_size sits after opcode, length and two times.
  const std::uint64_t huge = 1ull << 60;
  std::memcpy(f.data() + ci.chunk_start_offset + 9 + 16, &huge, 8);
  try {
    read_all(McapReader(f, "lying.mcap"));
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit"), std::string::npos) << e.what();
  }
  // A record length beyond the end of the file.
  std::string g = slurp(write_sample(dir_ / "g.mcap"));
  std::memcpy(g.data() + 9, &huge, 8);  // the Header's length
  EXPECT_THROW(McapReader(g, "g.mcap"), FormatError);
  EXPECT_THROW(McapReader(std::string("not an mcap file at all"), "x"), FormatError);
}

}  // namespace
}  // namespace stepaside::formats
