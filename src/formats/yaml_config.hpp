#pragma once
// Strict YAML reading. A typo must never be silently ignored: every error names the file, the
// line and column, and the key path ("scenario.yaml:12:5: robot.gait.frequncy: unknown key").
// Config structs are read through their visit() list (core/config.hpp), which also rejects
// keys the struct does not have.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.hpp"
#include "formats/format_error.hpp"

namespace stepaside::formats {

/// A YAML node that knows its file and key path, and which of its keys were read.
class YamlNode {
 public:
  /// Parses a file; a syntax error names its line.
  static YamlNode load_file(const std::filesystem::path& path);
  /// Parses text; `name` stands in for the file name in messages, and relative paths in it
  /// resolve against `directory` (default: the working directory).
  static YamlNode load_string(const std::string& text, const std::string& name,
                              const std::filesystem::path& directory = std::filesystem::current_path());

  bool is_map() const { return node_.IsMap(); }
  bool is_null() const { return !node_ || node_.IsNull(); }
  bool has(std::string_view key) const;
  /// The child at `key`; missing is an error.
  YamlNode operator[](std::string_view key) const;
  /// The child at `key`, if present.
  std::optional<YamlNode> find(std::string_view key) const;
  /// Elements of a sequence (an error if this is not one).
  std::vector<YamlNode> elements() const;

  template <class T>
  T as() const;
  /// Reads `key` into `value` if the key is present (a present key of the wrong type is an error).
  template <class T>
  void read(std::string_view key, T& value) const {
    if (auto child = find(key)) value = child->as<T>();
  }

  /// Fails on the first key of this map that is not in `allowed`, suggesting the closest
  /// allowed key ("did you mean 'frequency'?").
  void expect_only(const std::vector<std::string_view>& allowed) const;

  /// "file:line:col"
  std::string where() const;
  const std::string& path() const { return key_path_; }
  /// A path written in this file, relative to the file's directory unless absolute.
  std::filesystem::path resolve_path() const;
  [[noreturn]] void fail(std::string_view what) const;

 private:
  struct File {
    std::string name;
    std::filesystem::path directory;
  };
  YamlNode(YAML::Node node, std::shared_ptr<const File> file, std::string key_path);

  YAML::Node node_;
  std::shared_ptr<const File> file_;
  std::string key_path_;
};

template <>
double YamlNode::as<double>() const;
template <>
int YamlNode::as<int>() const;
template <>
bool YamlNode::as<bool>() const;
template <>
std::string YamlNode::as<std::string>() const;
template <>
Eigen::Vector2d YamlNode::as<Eigen::Vector2d>() const;
template <>
Eigen::Vector3d YamlNode::as<Eigen::Vector3d>() const;
template <>
std::vector<double> YamlNode::as<std::vector<double>>() const;

/// Reads a config struct's fields from a map node via its visit() list; keys the struct does
/// not have (other than `extra_keys`, which the caller reads itself) are errors. Absent keys
/// keep their defaults.
template <Visitable Config>
void read_config(const YamlNode& node, Config& config,
                 std::vector<std::string_view> extra_keys = {});

/// The config as YAML, one `key: value  # doc` line per field (nested structs indented), so the
/// defaults and their documentation can be printed from the one place they are written.
template <Visitable Config>
std::string config_to_yaml(Config config, int indent = 0);

namespace detail {
std::string yaml_value(double v);
std::string yaml_value(int v);
std::string yaml_value(bool v);
std::string yaml_value(const std::string& v);
std::string yaml_value(const Eigen::Vector2d& v);
std::string yaml_value(const Eigen::Vector3d& v);
std::string yaml_value(const std::vector<double>& v);

struct ConfigWriter {
  int indent;
  std::string out;
  template <class T>
  void operator()(std::string_view key, T& value, std::string_view doc) {
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    if constexpr (Visitable<T>) {
      out += pad + std::string(key) + ":  # " + std::string(doc) + "\n" + config_to_yaml(value, indent + 2);
    } else {
      out += pad + std::string(key) + ": " + yaml_value(value) + "  # " + std::string(doc) + "\n";
    }
  }
};

struct ConfigReader {
  const YamlNode& node;
  std::vector<std::string_view> keys;
  template <class T>
  void operator()(std::string_view key, T& value, std::string_view /*doc*/) {
    keys.push_back(key);
    if constexpr (Visitable<T>) {
      if (auto child = node.find(key)) read_config(*child, value);
    } else {
      node.read(key, value);
    }
  }
};
}  // namespace detail

template <Visitable Config>
std::string config_to_yaml(Config config, int indent) {
  detail::ConfigWriter writer{indent, {}};
  config.visit(writer);
  return writer.out;
}

template <Visitable Config>
void read_config(const YamlNode& node, Config& config, std::vector<std::string_view> extra_keys) {
  if (node.is_null()) return;
  if (!node.is_map()) node.fail("expected a map of settings");
  detail::ConfigReader reader{node, std::move(extra_keys)};
  config.visit(reader);
  node.expect_only(reader.keys);
}

}  // namespace stepaside::formats
