#include "formats/pcd.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/format_error.hpp"
#include "formats/lzf.hpp"

namespace stepaside::formats {
namespace {

using ::testing::HasSubstr;

std::string header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, std::size_t width, std::size_t height,
                   const std::string& data, const std::string& points = "") {
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields +
                  "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " + count + "\nWIDTH " +
                  std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
                  "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
                  (points.empty() ? std::to_string(width * height) : points) + "\nDATA " + data + "\n";
  return h;
}

/// `text` with its first `from` replaced by `to`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  out.append(b, sizeof b);
}

// A greedy LZF compressor (liblzf's format, no hash table: searches the whole window), so the
// tests can make binary_compressed files that contain back references.
std::string lzf_compress(const std::string& in) {
  std::string out, lit;
  auto flush = [&] {
    for (std::size_t i = 0; i < lit.size(); i += 32) {
      const std::size_t n = std::min<std::size_t>(32, lit.size() - i);
      out += static_cast<char>(n - 1);
      out += lit.substr(i, n);
    }
    lit.clear();
  };
  std::size_t i = 0;
  while (i < in.size()) {
    std::size_t best_len = 0, best_off = 0;
    for (std::size_t off = 1; off <= std::min<std::size_t>(i, 8192); ++off) {
      std::size_t len = 0;
      while (i + len < in.size() && len < 264 && in[i + len] == in[i + len - off]) ++len;
      if (len > best_len) best_len = len, best_off = off;
    }
    if (best_len < 3) {
      lit += in[i++];
      continue;
    }
    flush();
    const std::size_t l = best_len - 2, o = best_off - 1;
    if (l < 7) {
      out += static_cast<char>((l << 5) | (o >> 8));
    } else {
      out += static_cast<char>((7 << 5) | (o >> 8));
      out += static_cast<char>(l - 7);
    }
    out += static_cast<char>(o & 0xff);
    i += best_len;
  }
  flush();
  return out;
}

std::string error_of(const std::string& bytes, const std::string& name = "cloud.pcd") {
  try {
    parse_pcd(bytes, name);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

TEST(Lzf, BackReferenceThatOverlapsItsOutputRepeatsThePattern) {
  // literal "ab", then a reference 2 bytes back of length 6: "ab" + "ababab".
  const std::string stream = std::string("\x01" "ab", 3) + std::string("\x80\x01", 2);
  EXPECT_EQ(lzf_decompress(stream, 8), "abababab");
  EXPECT_THROW(lzf_decompress(stream, 7), FormatError);  // would write past the announced size
  EXPECT_THROW(lzf_decompress(stream, 9), FormatError);  // expands to less than announced
}

TEST(Lzf, CorruptStreamsAreRejected) {
  try {
    lzf_decompress(std::string("\x20\x05", 2), 3);  // a reference 6 bytes back, at the start
    ADD_FAILURE() << "no error";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("back reference before the start of the output at compressed byte 0"));
  }
  EXPECT_THROW(lzf_decompress(std::string("\x05" "ab", 3), 6), FormatError);  // literal cut off
  EXPECT_THROW(lzf_decompress(std::string("\x00" "a\xe0", 3), 20), FormatError);  // reference cut off
}

TEST(Lzf, RoundTripsTheTestCompressor) {
  std::string text;
  for (int i = 0; i < 2000; ++i) text += static_cast<char>((i * i) % 7 + (i % 100 < 50 ? 'a' : 'A'));
  const std::string packed = lzf_compress(text);
  EXPECT_LT(packed.size(), text.size() / 2);  // it did use back references
  EXPECT_EQ(lzf_decompress(packed, text.size()), text);
}

TEST(Pcd, AsciiWithFieldsInAnyOrderAndPerPointTime) {
  const std::string file = header("timestamp intensity z y x", "8 4 4 4 4", "F F F F F", "1 1 1 1 1", 3, 1, "ascii") +
                           "100.25 7 3 2 1\n"
                           "100.05 8 6 5 4\n"
                           "\n"
                           "100.15 9 nan 8 7\n";
  const PcdCloud c = parse_pcd(file, "a.pcd");
  ASSERT_EQ(c.frame.points.size(), 3u);
  EXPECT_EQ(c.header.data, PcdData::kAscii);
  EXPECT_TRUE(c.has_intensity);
  EXPECT_TRUE(c.has_time);
  EXPECT_FALSE(c.has_line);
  EXPECT_DOUBLE_EQ(c.frame.stamp, 100.05);  // the earliest point, not the first
  EXPECT_FLOAT_EQ(c.frame.points[0].x, 1.f);
  EXPECT_FLOAT_EQ(c.frame.points[0].y, 2.f);
  EXPECT_FLOAT_EQ(c.frame.points[0].z, 3.f);
  EXPECT_FLOAT_EQ(c.frame.points[0].intensity, 7.f);
  EXPECT_NEAR(c.frame.points[0].dt, 0.2, 1e-6);
  EXPECT_NEAR(c.frame.points[1].dt, 0.0, 1e-6);
  EXPECT_NEAR(c.frame.points[2].dt, 0.1, 1e-6);
  EXPECT_TRUE(std::isnan(c.frame.points[2].z));  // invalid returns are kept as stored
}

TEST(Pcd, AsciiWithoutOptionalFieldsAndCountGreaterThanOne) {
  // "rgba" is skipped, whatever its count; no intensity or time.
  const std::string file = header("x y z rgba", "4 4 4 1", "F F F U", "1 1 1 4", 1, 2, "ascii") +
                           "1 2 3 255 0 0 255\n-1 -2 -3 1 2 3 4\n";
  const PcdCloud c = parse_pcd(file, "a.pcd");
  ASSERT_EQ(c.frame.points.size(), 2u);
  EXPECT_EQ(c.header.width, 1u);
  EXPECT_EQ(c.header.height, 2u);
  EXPECT_FALSE(c.has_intensity);
  EXPECT_FALSE(c.has_time);
  EXPECT_EQ(c.frame.stamp, 0.0);
  EXPECT_FLOAT_EQ(c.frame.points[1].z, -3.f);
  EXPECT_FLOAT_EQ(c.frame.points[1].intensity, 0.f);
}

// Three points with mixed types: x float64, y float32, z int16 (millimetres would be a user's
// choice; here plain integers), a padding field, intensity uint8, ring uint16, time float64.
struct Mixed {
  std::string fields = "y pad x ring z intensity timestamp";
  std::string size = "4 1 8 2 2 1 8";
  std::string type = "F U F U I U F";
  std::string count = "1 3 1 1 1 1 1";
  std::vector<double> x{1.5, -2.25, 1000.125}, y{0.5, 3.0, -7.0}, t{5.01, 5.0, 5.05};
  std::vector<std::int16_t> z{-3, 4, 300};
  std::vector<std::uint8_t> intensity{0, 128, 255};
  std::vector<std::uint16_t> ring{0, 3, 60};

  std::string interleaved() const {
    std::string d;
    for (std::size_t i = 0; i < 3; ++i) {
      put(d, static_cast<float>(y[i]));
      d += std::string("\x11\x22\x33", 3);
      put(d, x[i]);
      put(d, ring[i]);
      put(d, z[i]);
      put(d, intensity[i]);
      put(d, t[i]);
    }
    return d;
  }
  std::string field_by_field() const {
    std::string d;
    for (double v : y) put(d, static_cast<float>(v));
    for (int i = 0; i < 3; ++i) d += std::string("\x11\x22\x33", 3);
    for (double v : x) put(d, v);
    for (auto v : ring) put(d, v);
    for (auto v : z) put(d, v);
    for (auto v : intensity) put(d, v);
    for (double v : t) put(d, v);
    return d;
  }
  void expect(const PcdCloud& c) const {
    ASSERT_EQ(c.frame.points.size(), 3u);
    EXPECT_TRUE(c.has_intensity && c.has_time && c.has_line);
    EXPECT_DOUBLE_EQ(c.frame.stamp, 5.0);
    for (std::size_t i = 0; i < 3; ++i) {
      const LidarPoint& p = c.frame.points[i];
      EXPECT_FLOAT_EQ(p.x, static_cast<float>(x[i]));
      EXPECT_FLOAT_EQ(p.y, static_cast<float>(y[i]));
      EXPECT_FLOAT_EQ(p.z, static_cast<float>(z[i]));
      EXPECT_FLOAT_EQ(p.intensity, intensity[i]);
      EXPECT_EQ(p.line, ring[i]);
      EXPECT_NEAR(p.dt, t[i] - 5.0, 1e-6);
    }
  }
};

TEST(Pcd, BinaryWithMixedTypesSizesAndPadding) {
  const Mixed m;
  const PcdCloud c = parse_pcd(header(m.fields, m.size, m.type, m.count, 3, 1, "binary") + m.interleaved(), "b.pcd");
  EXPECT_EQ(c.header.data, PcdData::kBinary);
  ASSERT_EQ(c.header.fields.size(), 7u);
  EXPECT_EQ(c.header.fields[1].count, 3);
  m.expect(c);
}

TEST(Pcd, BinaryCompressedIsLaidOutFieldByField) {
  const Mixed m;
  const std::string raw = m.field_by_field();
  const std::string packed = lzf_compress(raw);
  std::string file = header(m.fields, m.size, m.type, m.count, 3, 1, "binary_compressed");
  put(file, static_cast<std::uint32_t>(packed.size()));
  put(file, static_cast<std::uint32_t>(raw.size()));
  file += packed;
  const PcdCloud c = parse_pcd(file, "c.pcd");
  EXPECT_EQ(c.header.data, PcdData::kBinaryCompressed);
  m.expect(c);
}

TEST(Pcd, ViewpointIsRead) {
  const std::string file =
      edit(header("x y z", "4 4 4", "F F F", "1 1 1", 0, 1, "ascii"), "VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 1 2 3 0 0 0 1");
  const PcdCloud c = parse_pcd(file, "v.pcd");
  EXPECT_TRUE(c.frame.points.empty());
  EXPECT_TRUE(c.header.viewpoint.t.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(std::abs(c.header.viewpoint.q.z()), 1.0, 1e-12);  // 180 degrees about z
}

// A lying or broken file is a FormatError that names the file and the problem.
struct Malformed {
  const char* what;
  std::string bytes;
  const char* message;
};

std::vector<Malformed> malformed_cases() {
  const std::string xyz = "x y z", s4 = "4 4 4", tf = "F F F", c1 = "1 1 1";
  std::string twelve(12, '\0');
  std::vector<Malformed> m = {
      {"points vs width*height", header(xyz, s4, tf, c1, 2, 1, "binary", "3") + twelve + twelve, "POINTS 3 but WIDTH * HEIGHT = 2"},
      {"binary truncated", header(xyz, s4, tf, c1, 2, 1, "binary") + twelve + "abc", "(truncated)"},
      {"binary trailing bytes", header(xyz, s4, tf, c1, 1, 1, "binary") + twelve + "x", "(trailing bytes)"},
      {"absurd width", edit(header(xyz, s4, tf, c1, 1, 1, "binary"), "WIDTH 1", "WIDTH 99999999999999999"), "absurdly large"},
      {"huge cloud, small file", header(xyz, s4, tf, c1, 1000000, 1000, "binary") + twelve, "need 12000000000 bytes"},
      {"huge ascii cloud, small file", header(xyz, s4, tf, c1, 1000000, 1000, "ascii") + "1 2 3\n", "points announced but only"},
      {"unknown type", header(xyz, s4, "F F Q", c1, 0, 1, "ascii"), "unknown type 'Q'"},
      {"float of two bytes", header(xyz, "4 4 2", tf, c1, 0, 1, "ascii"), "invalid size '2'"},
      {"size list too short", header(xyz, "4 4", tf, c1, 0, 1, "ascii"), "SIZE: 2 values for 3 fields"},
      {"zero count", header(xyz, s4, tf, "1 0 1", 0, 1, "ascii"), "invalid count '0'"},
      {"no z", header("x y intensity", s4, tf, c1, 0, 1, "ascii"), "x, y and z are required"},
      {"x with count 2", header(xyz, s4, tf, "2 1 1", 0, 1, "ascii"), "field x must have COUNT 1"},
      {"duplicate field", header("x y z x", "4 4 4 4", "F F F F", "1 1 1 1", 0, 1, "ascii"), "field 'x' appears twice"},
      {"unknown data kind", header(xyz, s4, tf, c1, 0, 1, "gzip"), "unknown data kind 'gzip'"},
      {"unknown key", "FIELDS x y z\nCOLOUR red\n", "COLOUR: unknown header key"},
      {"no DATA line", "FIELDS x y z\nSIZE 4 4 4\n", "no DATA line"},
      {"empty file", "", "no DATA line"},
      {"missing WIDTH", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nHEIGHT 1\nDATA ascii\n", "WIDTH: missing"},
      {"negative width", edit(header(xyz, s4, tf, c1, 1, 1, "ascii"), "WIDTH 1", "WIDTH -1"), "WIDTH: expected one non-negative integer"},
      {"bad viewpoint", edit(header(xyz, s4, tf, c1, 0, 1, "ascii"), "VIEWPOINT 0 0 0 1", "VIEWPOINT 0 0 0 x"), "VIEWPOINT: 'x' is not a finite number"},
      {"ascii too few values", header(xyz, s4, tf, c1, 1, 1, "ascii") + "1 2\n", "expected 3 values, got 2"},
      {"ascii truncated", header(xyz, s4, tf, c1, 2, 1, "ascii") + "1 2 3\n", "2 points announced, 1 found"},
      {"ascii too many points", header(xyz, s4, tf, c1, 1, 1, "ascii") + "1 2 3\n4 5 6\n", "more than the 1 points"},
      {"ascii not a number", header(xyz, s4, tf, c1, 1, 1, "ascii") + "1 two 3\n", "y: 'two' is not a valid F4"},
      {"ascii fraction in an integer field", header("x y z ring", "4 4 4 2", "F F F U", "1 1 1 1", 1, 1, "ascii") + "1 2 3 1.5\n", "ring: '1.5' is not a valid U2"},
      {"ascii negative unsigned", header("x y z ring", "4 4 4 1", "F F F U", "1 1 1 1", 1, 1, "ascii") + "1 2 3 -1\n", "not a valid U1"},
      {"non-finite time", header("x y z time", "4 4 4 4", "F F F F", "1 1 1 1", 1, 1, "ascii") + "1 2 3 nan\n", "time is not finite"},
      {"compressed sizes missing", header(xyz, s4, tf, c1, 1, 1, "binary_compressed") + "abc", "no compressed/uncompressed sizes"},
  };
  auto compressed = [&](std::uint32_t csize, std::uint32_t usize, const std::string& payload, std::size_t points) {
    std::string f = header(xyz, s4, tf, c1, points, 1, "binary_compressed");
    put(f, csize);
    put(f, usize);
    return f + payload;
  };
  const std::string packed = lzf_compress(std::string(24, '\0'));
  m.push_back({"uncompressed size lies", compressed(packed.size(), 36, packed, 2), "uncompressed size 36 but 2 points"});
  m.push_back({"compressed size lies", compressed(packed.size() + 5, 24, packed, 2), "compressed size"});
  m.push_back({"impossible ratio", compressed(2, 1200000000, std::string(2, '\0'), 100000000), "impossible from 2 compressed bytes"});
  m.push_back({"corrupt LZF", compressed(3, 24, std::string("\x20\x05\x00", 3), 2), "LZF: back reference before the start"});
  m.push_back({"LZF expands short", compressed(packed.size(), 36, packed, 3), "LZF: stream expands to 24 bytes, 36 announced"});
  return m;
}

TEST(Pcd, MalformedFilesAreClearErrors) {
  for (const auto& c : malformed_cases()) {
    SCOPED_TRACE(c.what);
    const std::string e = error_of(c.bytes, "bad.pcd");
    EXPECT_THAT(e, HasSubstr("bad.pcd"));
    EXPECT_THAT(e, HasSubstr(c.message));
  }
}

TEST(Pcd, HeaderErrorsNameTheLine) {
  const std::string file = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nWIDTH 2\n";
  EXPECT_EQ(error_of(file, "h.pcd"), "h.pcd:6: WIDTH: appears twice");
}

TEST(Pcd, MissingFileIsAFormatError) {
  EXPECT_THROW(read_pcd("/nonexistent/stepaside/cloud.pcd"), FormatError);
}

std::filesystem::path shared_lidar() { return std::filesystem::path(STEPASIDE_SHARED_DIR) / "data" / "lidar"; }

TEST(PcdReal, FastGicpPairBinary) {
  const auto dir = shared_lidar() / "fast_gicp_pair";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "reference data not found at " << dir << " (../shared absent)";
  for (const auto& [file, n, max_intensity] : {std::tuple{"251370668.pcd", 69088u, 215.f},
                                               std::tuple{"251371071.pcd", 69792u, 187.f}}) {
    SCOPED_TRACE(file);
    const PcdCloud c = read_pcd(dir / file);
    EXPECT_EQ(c.header.data, PcdData::kBinary);
    ASSERT_EQ(c.frame.points.size(), n);
    EXPECT_TRUE(c.has_intensity);
    EXPECT_FALSE(c.has_time);
    std::size_t zeros = 0;
    float imax = 0.f, rmax = 0.f;
    for (const auto& p : c.frame.points) {
      const float r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      zeros += r == 0.f;
      rmax = std::max(rmax, r);
      imax = std::max(imax, p.intensity);
    }
    EXPECT_EQ(imax, max_intensity);
    // SOURCE.md: about 7% invalid returns stored as (0, 0, 0), ranges up to ~50-80 m.
    EXPECT_NEAR(static_cast<double>(zeros) / n, 0.07, 0.02);
    EXPECT_GT(rmax, 50.f);
    EXPECT_LT(rmax, 80.f);
  }
}

TEST(PcdReal, PjlabBinaryCompressedWithPerPointTime) {
  const auto dir = shared_lidar() / "pjlab_lidar_ins" / "top_center_lidar";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "reference data not found at " << dir << " (../shared absent)";
  const PcdCloud c = read_pcd(dir / "2021-10-26-16-21-29-468.pcd");
  EXPECT_EQ(c.header.data, PcdData::kBinaryCompressed);
  ASSERT_EQ(c.frame.points.size(), 80787u);
  ASSERT_TRUE(c.has_time && c.has_intensity && c.has_line);
  // SOURCE.md: t in [1635236489.369082, 1635236489.468977], rings 0-60, intensity 2-254.
  EXPECT_NEAR(c.frame.stamp, 1635236489.369082, 1e-5);
  float dt_max = 0.f, imin = 1e9f, imax = 0.f;
  int line_max = 0;
  for (const auto& p : c.frame.points) {
    dt_max = std::max(dt_max, p.dt);
    imin = std::min(imin, p.intensity);
    imax = std::max(imax, p.intensity);
    line_max = std::max<int>(line_max, p.line);
  }
  EXPECT_NEAR(dt_max, 0.0999, 1e-4);
  EXPECT_EQ(line_max, 60);
  EXPECT_EQ(imin, 2.f);
  EXPECT_EQ(imax, 254.f);

  std::size_t total = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) total += read_pcd(entry.path()).frame.points.size();
  EXPECT_EQ(total, 80787u + 80753u + 80793u + 80764u + 80748u);
}

}  // namespace
}  // namespace stepaside::formats
