#include "formats/pcd.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <set>

#include "formats/format_error.hpp"
#include "formats/lzf.hpp"

namespace stepaside::formats {

static_assert(std::endian::native == std::endian::little,
              "binary PCD data is little-endian; a big-endian host needs byte swapping here");

namespace {

// Far more than any real cloud, small enough that sizes computed from it cannot overflow.
constexpr std::uint64_t kMaxDimension = std::uint64_t{1} << 40;
constexpr int kMaxCount = 1 << 20;

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::optional<std::uint64_t> to_unsigned(std::string_view s) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<double> to_double(std::string_view s) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

/// Where the header ends and what it says, plus each field's byte offset within a point.
struct Layout {
  PcdHeader header;
  std::size_t points = 0;
  std::vector<std::size_t> offset;  ///< bytes before field i in one point
  std::size_t point_size = 0;       ///< bytes per point
  std::size_t data_begin = 0;       ///< first byte after the DATA line
  int data_line = 0;                ///< line number of the DATA line
  int fields_line = 0;              ///< line number of the FIELDS line
};

class HeaderParser {
 public:
  HeaderParser(std::string_view bytes, const std::string& name) : s_(bytes), name_(name) {}

  Layout parse() {
    Layout out;
    std::vector<std::string_view> sizes, types, counts;
    std::optional<std::uint64_t> width, height, points;
    std::set<std::string, std::less<>> seen;
    for (;;) {
      if (pos_ >= s_.size()) fail(line_, "header", "no DATA line (truncated header?)");
      const std::size_t eol = std::min(s_.find('\n', pos_), s_.size());
      const std::string_view line = s_.substr(pos_, eol - pos_);
      pos_ = std::min(eol + 1, s_.size());
      ++line_;
      const auto tok = split(line);
      if (tok.empty() || tok[0].front() == '#') continue;
      const std::string_view key = tok[0];
      const std::vector<std::string_view> args(tok.begin() + 1, tok.end());
      if (!seen.insert(std::string(key)).second) fail(line_, key, "appears twice");
      if (key == "VERSION") continue;  // 0.5-0.7 differ only in optional keys, all handled
      if (key == "FIELDS") {
        if (args.empty()) fail(line_, key, "no field names");
        std::set<std::string_view> names;
        for (auto a : args) {
          if (!names.insert(a).second) fail(line_, key, "field '" + std::string(a) + "' appears twice");
          out.header.fields.push_back({std::string(a), 'F', 4, 1});
        }
        out.fields_line = line_;
      } else if (key == "SIZE") {
        sizes = args;
        size_line_ = line_;
      } else if (key == "TYPE") {
        types = args;
        type_line_ = line_;
      } else if (key == "COUNT") {
        counts = args;
        count_line_ = line_;
      } else if (key == "WIDTH") {
        width = dimension(key, args);
      } else if (key == "HEIGHT") {
        height = dimension(key, args);
      } else if (key == "POINTS") {
        points = dimension(key, args);
      } else if (key == "VIEWPOINT") {
        out.header.viewpoint = viewpoint(args);
      } else if (key == "DATA") {
        if (args.size() != 1) fail(line_, key, "expected one of ascii, binary, binary_compressed");
        if (args[0] == "ascii") out.header.data = PcdData::kAscii;
        else if (args[0] == "binary") out.header.data = PcdData::kBinary;
        else if (args[0] == "binary_compressed") out.header.data = PcdData::kBinaryCompressed;
        else fail(line_, key, "unknown data kind '" + std::string(args[0]) + "'");
        break;
      } else {
        fail(line_, key, "unknown header key");
      }
    }
    out.data_begin = pos_;
    out.data_line = line_;

    auto& fields = out.header.fields;
    if (fields.empty()) fail(line_, "FIELDS", "missing before DATA");
    if (sizes.empty()) fail(line_, "SIZE", "missing before DATA");
    if (types.empty()) fail(line_, "TYPE", "missing before DATA");
    if (!width) fail(line_, "WIDTH", "missing before DATA");
    if (!height) fail(line_, "HEIGHT", "missing before DATA");
    const auto n = std::to_string(fields.size());
    if (sizes.size() != fields.size()) fail(size_line_, "SIZE", std::to_string(sizes.size()) + " values for " + n + " fields");
    if (types.size() != fields.size()) fail(type_line_, "TYPE", std::to_string(types.size()) + " values for " + n + " fields");
    if (!counts.empty() && counts.size() != fields.size())
      fail(count_line_, "COUNT", std::to_string(counts.size()) + " values for " + n + " fields");
    for (std::size_t i = 0; i < fields.size(); ++i) {
      auto& f = fields[i];
      const auto size = to_unsigned(sizes[i]);
      if (types[i].size() != 1 || std::string_view("IUF").find(types[i][0]) == std::string_view::npos)
        fail(type_line_, "TYPE", "unknown type '" + std::string(types[i]) + "' of field " + f.name + " (I, U or F)");
      f.type = types[i][0];
      const bool ok = size && (f.type == 'F' ? (*size == 4 || *size == 8)
                                              : (*size == 1 || *size == 2 || *size == 4 || *size == 8));
      if (!ok) fail(size_line_, "SIZE", "invalid size '" + std::string(sizes[i]) + "' for field " + f.name + " of type " + f.type);
      f.size = static_cast<int>(*size);
      if (!counts.empty()) {
        const auto c = to_unsigned(counts[i]);
        if (!c || *c < 1 || *c > kMaxCount)
          fail(count_line_, "COUNT", "invalid count '" + std::string(counts[i]) + "' for field " + f.name);
        f.count = static_cast<int>(*c);
      }
      out.offset.push_back(out.point_size);
      out.point_size += static_cast<std::size_t>(f.size) * f.count;
    }
    if (*width > 0 && *height > kMaxDimension / *width)
      fail(line_, "WIDTH", "WIDTH * HEIGHT is absurdly large");
    if (points && *points != *width * *height)
      fail(line_, "POINTS", "POINTS " + std::to_string(*points) + " but WIDTH * HEIGHT = " + std::to_string(*width * *height));
    out.header.width = *width;
    out.header.height = *height;
    out.points = *width * *height;
    return out;
  }

  [[noreturn]] void fail(int line, std::string_view key, const std::string& what) const {
    throw FormatError(name_ + ":" + std::to_string(line) + ": " + std::string(key) + ": " + what);
  }

 private:
  std::uint64_t dimension(std::string_view key, const std::vector<std::string_view>& args) const {
    const auto v = args.size() == 1 ? to_unsigned(args[0]) : std::nullopt;
    if (!v) fail(line_, key, "expected one non-negative integer");
    if (*v > kMaxDimension) fail(line_, key, std::to_string(*v) + " is absurdly large");
    return *v;
  }
  Pose3 viewpoint(const std::vector<std::string_view>& args) const {
    double v[7];
    if (args.size() != 7) fail(line_, "VIEWPOINT", "expected 7 numbers: tx ty tz qw qx qy qz");
    for (int i = 0; i < 7; ++i) {
      const auto d = to_double(args[i]);
      if (!d || !std::isfinite(*d)) fail(line_, "VIEWPOINT", "'" + std::string(args[i]) + "' is not a finite number");
      v[i] = *d;
    }
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (q.norm() < 1e-6) fail(line_, "VIEWPOINT", "the quaternion is zero");
    return {q, Eigen::Vector3d(v[0], v[1], v[2])};
  }

  std::string_view s_;
  const std::string& name_;
  std::size_t pos_ = 0;
  int line_ = 0;
  int size_line_ = 0, type_line_ = 0, count_line_ = 0;
};

/// One binary element as a double.
double decode(const PcdField& f, const char* p) {
  auto get = [p]<class T>(T) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (f.type) {
    case 'F': return f.size == 4 ? get(float{}) : get(double{});
    case 'I':
      switch (f.size) {
        case 1: return get(std::int8_t{});
        case 2: return get(std::int16_t{});
        case 4: return get(std::int32_t{});
        default: return get(std::int64_t{});
      }
    default:
      switch (f.size) {
        case 1: return get(std::uint8_t{});
        case 2: return get(std::uint16_t{});
        case 4: return get(std::uint32_t{});
        default: return get(std::uint64_t{});
      }
  }
}

/// Whether an ascii value fits the declared type (integers must be integral and in range).
bool representable(const PcdField& f, double v) {
  if (f.type == 'F') return true;
  if (!std::isfinite(v) || v != std::floor(v)) return false;
  const int bits = 8 * f.size;
  if (f.type == 'U') return v >= 0.0 && v < std::ldexp(1.0, bits);
  return v >= -std::ldexp(1.0, bits - 1) && v < std::ldexp(1.0, bits - 1);
}

/// The fields a PointFrame can hold; -1 when absent.
struct Roles {
  int x = -1, y = -1, z = -1, intensity = -1, time = -1, line = -1;
};

Roles find_roles(const PcdHeader& h, const HeaderParser& parser, int fields_line) {
  Roles r;
  auto find = [&](std::initializer_list<std::string_view> names) {
    for (auto n : names)
      for (std::size_t i = 0; i < h.fields.size(); ++i)
        if (h.fields[i].name == n) return static_cast<int>(i);
    return -1;
  };
  r.x = find({"x"});
  r.y = find({"y"});
  r.z = find({"z"});
  r.intensity = find({"intensity"});
  r.time = find({"timestamp", "time"});
  r.line = find({"ring", "line"});
  for (int i : {r.x, r.y, r.z}) {
    if (i < 0) parser.fail(fields_line, "FIELDS", "x, y and z are required");
  }
  for (int i : {r.x, r.y, r.z, r.intensity, r.time, r.line}) {
    if (i >= 0 && h.fields[i].count != 1)
      parser.fail(fields_line, "COUNT", "field " + h.fields[i].name + " must have COUNT 1");
  }
  return r;
}

/// Per-point values of the role fields, in the order x y z intensity time line.
struct Columns {
  std::vector<double> v[6];
};

/// Fills a PointFrame from the decoded columns; the earliest time becomes the stamp.
void assemble(const Roles& roles, Columns& c, std::size_t n, PcdCloud& out, const std::string& where) {
  out.has_intensity = roles.intensity >= 0;
  out.has_time = roles.time >= 0;
  out.has_line = roles.line >= 0;
  if (out.has_time) {
    double t0 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(c.v[4][i])) throw FormatError(where + ": point " + std::to_string(i) + ": time is not finite");
      t0 = std::min(t0, c.v[4][i]);
    }
    out.frame.stamp = n > 0 ? t0 : 0.0;
  }
  out.frame.points.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    LidarPoint& p = out.frame.points[i];
    p.x = static_cast<float>(c.v[0][i]);
    p.y = static_cast<float>(c.v[1][i]);
    p.z = static_cast<float>(c.v[2][i]);
    if (out.has_intensity) p.intensity = static_cast<float>(c.v[3][i]);
    if (out.has_time) p.dt = static_cast<float>(c.v[4][i] - out.frame.stamp);
    if (out.has_line) p.line = static_cast<std::uint8_t>(std::clamp(c.v[5][i], 0.0, 255.0));
  }
}

std::vector<int> role_list(const Roles& r) { return {r.x, r.y, r.z, r.intensity, r.time, r.line}; }

void read_ascii(std::string_view s, const Layout& L, const Roles& roles, const std::string& name, PcdCloud& out) {
  const auto& fields = L.header.fields;
  std::size_t elements = 0;
  std::vector<std::size_t> first;  // token index of each field's first element
  for (const auto& f : fields) {
    first.push_back(elements);
    elements += static_cast<std::size_t>(f.count);
  }
  // Each value takes at least one byte, which bounds what the file can hold (and what the
  // columns below may reserve).
  const std::size_t available = s.size() - L.data_begin;
  if (L.points > available / elements + 1)
    throw FormatError(name + ": DATA ascii: " + std::to_string(L.points) + " points announced but only " +
                      std::to_string(available) + " bytes of data");
  const auto wanted = role_list(roles);
  Columns c;
  for (int k = 0; k < 6; ++k) if (wanted[k] >= 0) c.v[k].reserve(L.points);
  std::size_t pos = L.data_begin, n = 0;
  int line = L.data_line;
  while (pos < s.size()) {
    const std::size_t eol = std::min(s.find('\n', pos), s.size());
    const auto tok = split(s.substr(pos, eol - pos));
    pos = eol + 1;
    ++line;
    if (tok.empty()) continue;
    const std::string where = name + ":" + std::to_string(line);
    if (n == L.points) throw FormatError(where + ": DATA ascii: more than the " + std::to_string(L.points) + " points announced");
    if (tok.size() != elements)
      throw FormatError(where + ": DATA ascii: expected " + std::to_string(elements) + " values, got " + std::to_string(tok.size()));
    for (std::size_t f = 0; f < fields.size(); ++f) {
      for (int e = 0; e < fields[f].count; ++e) {
        const auto t = tok[first[f] + e];
        const auto v = to_double(t);
        if (!v || !representable(fields[f], *v))
          throw FormatError(where + ": DATA ascii: " + fields[f].name + ": '" + std::string(t) + "' is not a valid " +
                            fields[f].type + std::to_string(fields[f].size));
        for (int k = 0; k < 6; ++k)
          if (wanted[k] == static_cast<int>(f)) c.v[k].push_back(*v);
      }
    }
    ++n;
  }
  if (n != L.points)
    throw FormatError(name + ": DATA ascii: truncated: " + std::to_string(L.points) + " points announced, " +
                      std::to_string(n) + " found");
  assemble(roles, c, n, out, name + ": DATA ascii");
}

/// Decodes the role fields from binary data: point after point (`interleaved`, DATA binary) or
/// field after field (DATA binary_compressed, once decompressed).
void read_binary(std::string_view data, const Layout& L, const Roles& roles, bool interleaved,
                 const std::string& where, PcdCloud& out) {
  const auto wanted = role_list(roles);
  Columns c;
  for (int k = 0; k < 6; ++k) {
    const int f = wanted[k];
    if (f < 0) continue;
    const PcdField& field = L.header.fields[f];
    c.v[k].resize(L.points);
    const std::size_t stride = interleaved ? L.point_size : static_cast<std::size_t>(field.size) * field.count;
    const std::size_t base = interleaved ? L.offset[f] : L.points * L.offset[f];
    for (std::size_t i = 0; i < L.points; ++i) c.v[k][i] = decode(field, data.data() + base + i * stride);
  }
  assemble(roles, c, L.points, out, where);
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path.string() + ": cannot open file");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

PcdCloud parse_pcd(std::string_view bytes, const std::string& name) {
  HeaderParser parser(bytes, name);
  const Layout L = parser.parse();
  PcdCloud out;
  out.header = L.header;
  const Roles roles = find_roles(L.header, parser, L.fields_line);
  const std::string_view data = bytes.substr(L.data_begin);
  if (L.points > std::numeric_limits<std::size_t>::max() / L.point_size)
    throw FormatError(name + ": DATA: the data size overflows");
  const std::size_t need = L.points * L.point_size;
  switch (L.header.data) {
    case PcdData::kAscii:
      read_ascii(bytes, L, roles, name, out);
      break;
    case PcdData::kBinary: {
      const std::string where = name + ": DATA binary";
      if (data.size() != need)
        throw FormatError(where + ": " + std::to_string(L.points) + " points of " + std::to_string(L.point_size) +
                          " bytes need " + std::to_string(need) + " bytes, the file has " +
                          std::to_string(data.size()) + (data.size() < need ? " (truncated)" : " (trailing bytes)"));
      read_binary(data, L, roles, true, where, out);
      break;
    }
    case PcdData::kBinaryCompressed: {
      const std::string where = name + ": DATA binary_compressed";
      if (data.size() < 8) throw FormatError(where + ": truncated: no compressed/uncompressed sizes");
      std::uint32_t compressed = 0, uncompressed = 0;
      std::memcpy(&compressed, data.data(), 4);
      std::memcpy(&uncompressed, data.data() + 4, 4);
      if (uncompressed != need)
        throw FormatError(where + ": uncompressed size " + std::to_string(uncompressed) + " but " +
                          std::to_string(L.points) + " points of " + std::to_string(L.point_size) +
                          " bytes need " + std::to_string(need));
      if (compressed != data.size() - 8)
        throw FormatError(where + ": compressed size " + std::to_string(compressed) + " but the file has " +
                          std::to_string(data.size() - 8) + " bytes after the sizes");
      // An LZF back reference of 3 bytes expands to at most 264: a claim beyond that ratio is a
      // lie, and rejecting it keeps the allocation bounded by the file size.
      if (uncompressed / 88 > compressed)
        throw FormatError(where + ": uncompressed size " + std::to_string(uncompressed) + " impossible from " +
                          std::to_string(compressed) + " compressed bytes");
      std::string raw;
      try {
        raw = lzf_decompress(data.substr(8), uncompressed);
      } catch (const FormatError& e) {
        throw FormatError(where + ": " + e.what());
      }
      read_binary(raw, L, roles, false, where, out);
      break;
    }
  }
  return out;
}

PcdCloud read_pcd(const std::filesystem::path& path) { return parse_pcd(read_bytes(path), path.string()); }

}  // namespace stepaside::formats
