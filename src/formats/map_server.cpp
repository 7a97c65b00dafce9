#include "formats/map_server.hpp"

#include <fmt/format.h>

#include <cctype>
#include <fstream>
#include <limits>
#include <sstream>

#include "formats/yaml_config.hpp"

namespace stepaside::formats {

namespace {

// Reads PGM header tokens, skipping whitespace and '#' comments, and tracks the line number.
class PgmTokenizer {
 public:
  PgmTokenizer(const std::string& bytes, const std::string& name) : s_(bytes), name_(name) {}

  std::string token() {
    skip_space_and_comments();
    std::string out;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) out += s_[pos_++];
    if (out.empty()) fail("unexpected end of file");
    return out;
  }
  long number(long lo, long hi, const char* what) {
    const std::string t = token();
    long v = 0;
    std::size_t used = 0;
    try {
      v = std::stol(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size()) fail(fmt::format("{}: expected a number, got '{}'", what, t));
    if (v < lo || v > hi) fail(fmt::format("{} {} out of range [{}, {}]", what, v, lo, hi));
    return v;
  }
  /// After the max value, exactly one whitespace byte precedes binary pixel data.
  void single_whitespace() {
    if (pos_ >= s_.size() || !std::isspace(static_cast<unsigned char>(s_[pos_])))
      fail("expected whitespace before the pixel data");
    if (s_[pos_] == '\n') ++line_;
    ++pos_;
  }
  std::size_t position() const { return pos_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(fmt::format("{}:{}: {}", name_, line_, what));
  }

 private:
  void skip_space_and_comments() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '#') {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        if (c == '\n') ++line_;
        ++pos_;
      } else {
        break;
      }
    }
  }
  const std::string& s_;
  const std::string& name_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(fmt::format("{}: cannot open file", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

GrayImage parse_pgm(const std::string& bytes, const std::string& name) {
  PgmTokenizer tok(bytes, name);
  const std::string magic = tok.token();
  if (magic != "P2" && magic != "P5") tok.fail(fmt::format("not a PGM image (magic '{}', expected P2 or P5)", magic));
  GrayImage img;
  // 2^15 per side bounds the allocation (a 1.6 km square map at 5 cm).
  img.width = static_cast<int>(tok.number(1, 1 << 15, "width"));
  img.height = static_cast<int>(tok.number(1, 1 << 15, "height"));
  img.max_value = static_cast<int>(tok.number(1, 65535, "max value"));
  const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
  img.pixels.resize(n);
  if (magic == "P2") {
    for (std::size_t i = 0; i < n; ++i)
      img.pixels[i] = static_cast<std::uint16_t>(tok.number(0, img.max_value, "pixel"));
    return img;
  }
  tok.single_whitespace();
  const std::size_t bytes_per_pixel = img.max_value < 256 ? 1 : 2;
  const std::size_t start = tok.position();
  if (bytes.size() - start < n * bytes_per_pixel)
    tok.fail(fmt::format("truncated pixel data: {} bytes for {}x{} pixels", bytes.size() - start,
                         img.width, img.height));
  for (std::size_t i = 0; i < n; ++i) {
    std::uint16_t v = static_cast<unsigned char>(bytes[start + i * bytes_per_pixel]);
    if (bytes_per_pixel == 2)  // 16-bit PGM is big-endian
      v = static_cast<std::uint16_t>(v << 8 | static_cast<unsigned char>(bytes[start + 2 * i + 1]));
    if (v > img.max_value) tok.fail(fmt::format("pixel {} exceeds the max value {}", v, img.max_value));
    img.pixels[i] = v;
  }
  return img;
}

GrayImage read_pgm(const std::filesystem::path& path) { return parse_pgm(read_bytes(path), path.string()); }

void write_pgm(const std::filesystem::path& path, const GrayImage& image) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw FormatError(fmt::format("{}: cannot write file", path.string()));
  out << "P5\n" << image.width << " " << image.height << "\n" << image.max_value << "\n";
  for (std::uint16_t v : image.pixels) {
    if (image.max_value >= 256) out.put(static_cast<char>(v >> 8));
    out.put(static_cast<char>(v & 0xff));
  }
}

OccupancyGrid load_map(const std::filesystem::path& yaml_path) {
  const YamlNode root = YamlNode::load_file(yaml_path);
  if (!root.is_map()) root.fail("expected a map_server map description");
  root.expect_only({"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});
  const YamlNode image_node = root["image"];
  const std::filesystem::path image_path = image_node.resolve_path();
  if (!std::filesystem::exists(image_path))
    image_node.fail(fmt::format("map image '{}' does not exist", image_path.string()));
  const double resolution = root["resolution"].as<double>();
  if (resolution <= 0.0) root["resolution"].fail("must be positive");
  const YamlNode origin_node = root["origin"];
  const Eigen::Vector3d origin = origin_node.as<Eigen::Vector3d>();
  if (std::abs(origin.z()) > 1e-9) origin_node.fail("a rotated map origin (yaw != 0) is not supported");
  int negate = 0;
  root.read("negate", negate);
  if (negate != 0 && negate != 1) root["negate"].fail("must be 0 or 1");
  double occupied_thresh = 0.65, free_thresh = 0.196;  // map_server's documented defaults
  root.read("occupied_thresh", occupied_thresh);
  root.read("free_thresh", free_thresh);
  if (!(0.0 <= free_thresh && free_thresh < occupied_thresh && occupied_thresh <= 1.0))
    root.fail("need 0 <= free_thresh < occupied_thresh <= 1");
  std::string mode = "trinary";
  root.read("mode", mode);
  if (mode != "trinary") root["mode"].fail(fmt::format("mode '{}' is not supported (only trinary)", mode));

  const GrayImage img = read_pgm(image_path);
  OccupancyGrid grid(img.width, img.height, resolution, origin.head<2>(), OccupancyGrid::kUnknown);
  for (int r = 0; r < img.height; ++r) {
    for (int c = 0; c < img.width; ++c) {
      const double v = img.pixels[static_cast<std::size_t>(r) * img.width + c];
      const double p = negate ? v / img.max_value : (img.max_value - v) / img.max_value;
      std::int8_t cell = OccupancyGrid::kUnknown;
      if (p > occupied_thresh) cell = OccupancyGrid::kOccupied;
      else if (p < free_thresh) cell = OccupancyGrid::kFree;
      grid.at(c, img.height - 1 - r) = cell;
    }
  }
  return grid;
}

}  // namespace stepaside::formats
