#include "formats/yaml_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace stepaside::formats {

YamlNode::YamlNode(YAML::Node node, std::shared_ptr<const File> file, std::string key_path)
    : node_(std::move(node)),
      file_(std::move(file)),
      key_path_(std::move(key_path)) {}

YamlNode YamlNode::load_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FormatError(fmt::format("{}: cannot open file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path.string(), path.parent_path());
}

YamlNode YamlNode::load_string(const std::string& text, const std::string& name,
                               const std::filesystem::path& directory) {
  auto file = std::make_shared<File>(File{name, directory});
  try {
    return YamlNode(YAML::Load(text), file, "");
  } catch (const YAML::Exception& e) {
    throw FormatError(fmt::format("{}:{}:{}: {}", name, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

std::string YamlNode::where() const {
  const YAML::Mark m = node_ ? node_.Mark() : YAML::Mark::null_mark();
  if (m.is_null()) return file_->name;
  return fmt::format("{}:{}:{}", file_->name, m.line + 1, m.column + 1);
}

void YamlNode::fail(std::string_view what) const {
  if (key_path_.empty()) throw FormatError(fmt::format("{}: {}", where(), what));
  throw FormatError(fmt::format("{}: {}: {}", where(), key_path_, what));
}

bool YamlNode::has(std::string_view key) const {
  return node_.IsMap() && node_[std::string(key)].IsDefined();
}

std::optional<YamlNode> YamlNode::find(std::string_view key) const {
  if (!node_.IsMap()) return std::nullopt;
  const std::string k(key);
  // Look the key up without inserting it; a duplicate key is YAML the user did not mean.
  int count = 0;
  YAML::Node found;
  for (const auto& kv : node_) {
    if (kv.first.Scalar() == k) {
      ++count;
      found = kv.second;
    }
  }
  if (count == 0) return std::nullopt;
  YamlNode child(found, file_, key_path_.empty() ? k : key_path_ + "." + k);
  if (count > 1) child.fail("key given more than once");
  return child;
}

YamlNode YamlNode::operator[](std::string_view key) const {
  if (!node_.IsMap()) fail("expected a map");
  if (auto child = find(key)) return *child;
  fail(fmt::format("missing required key '{}'", key));
}

std::vector<YamlNode> YamlNode::elements() const {
  if (!node_.IsSequence()) fail("expected a list");
  std::vector<YamlNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.push_back(YamlNode(node_[i], file_, fmt::format("{}[{}]", key_path_, i)));
  return out;
}

namespace {
// Levenshtein distance, to suggest the key a typo meant.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

void YamlNode::expect_only(const std::vector<std::string_view>& allowed) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string_view closest;
    std::size_t best = k.size() / 2 + 2;  // only suggest plausible typos
    for (auto a : allowed) {
      const std::size_t d = edit_distance(k, a);
      if (d < best) best = d, closest = a;
    }
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    const YamlNode bad(kv.first, file_, key_path_.empty() ? k : key_path_ + "." + k);
    if (!closest.empty()) bad.fail(fmt::format("unknown key (did you mean '{}'?)", closest));
    bad.fail(fmt::format("unknown key (expected one of: {})", list));
  }
}

std::filesystem::path YamlNode::resolve_path() const {
  const std::filesystem::path p(as<std::string>());
  return p.is_absolute() ? p : file_->directory / p;
}

template <>
double YamlNode::as<double>() const {
  if (!node_.IsScalar()) fail("expected a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(node_, v)) fail(fmt::format("expected a number, got '{}'", node_.Scalar()));
  if (!std::isfinite(v)) fail(fmt::format("expected a finite number, got '{}'", node_.Scalar()));
  return v;
}

template <>
int YamlNode::as<int>() const {
  if (!node_.IsScalar()) fail("expected an integer");
  int v = 0;
  if (!YAML::convert<int>::decode(node_, v)) fail(fmt::format("expected an integer, got '{}'", node_.Scalar()));
  return v;
}

template <>
bool YamlNode::as<bool>() const {
  if (!node_.IsScalar()) fail("expected true or false");
  bool v = false;
  if (!YAML::convert<bool>::decode(node_, v)) fail(fmt::format("expected true or false, got '{}'", node_.Scalar()));
  return v;
}

template <>
std::string YamlNode::as<std::string>() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

template <>
std::vector<double> YamlNode::as<std::vector<double>>() const {
  std::vector<double> out;
  for (const auto& e : elements()) out.push_back(e.as<double>());
  return out;
}

namespace {
template <int N>
Eigen::Matrix<double, N, 1> fixed_vector(const YamlNode& node) {
  const auto items = node.elements();
  if (static_cast<int>(items.size()) != N) node.fail(fmt::format("expected a list of {} numbers", N));
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = items[i].as<double>();
  return v;
}
}  // namespace

template <>
Eigen::Vector2d YamlNode::as<Eigen::Vector2d>() const {
  if (!node_.IsSequence()) fail("expected a list of 2 numbers");
  return fixed_vector<2>(*this);
}

template <>
Eigen::Vector3d YamlNode::as<Eigen::Vector3d>() const {
  if (!node_.IsSequence()) fail("expected a list of 3 numbers");
  return fixed_vector<3>(*this);
}

namespace detail {

// Shortest text that reads back to the same double.
std::string yaml_value(double v) { return fmt::format("{}", v); }
std::string yaml_value(int v) { return fmt::format("{}", v); }
std::string yaml_value(bool v) { return v ? "true" : "false"; }
std::string yaml_value(const std::string& v) { return v.empty() ? "\"\"" : v; }
std::string yaml_value(const Eigen::Vector2d& v) { return fmt::format("[{}, {}]", v.x(), v.y()); }
std::string yaml_value(const Eigen::Vector3d& v) { return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z()); }
std::string yaml_value(const std::vector<double>& v) { return fmt::format("[{}]", fmt::join(v, ", ")); }

}  // namespace detail

}  // namespace stepaside::formats
