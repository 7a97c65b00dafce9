#include "formats/foxglove_messages.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace stepaside::formats::foxglove {

namespace {

using nlohmann::json;

json time_json(Time t) {
  if (!std::isfinite(t) || t < 0.0 || t >= 4294967296.0)
    throw std::invalid_argument(fmt::format("foxglove: {} s cannot be a timestamp", t));
  double sec = std::floor(t);
  double ns = std::round((t - sec) * 1e9);
  if (ns >= 1e9) {
    sec += 1.0;
    ns -= 1e9;
  }
  return {{"sec", static_cast<std::uint32_t>(sec)}, {"nsec", static_cast<std::uint32_t>(ns)}};
}

json duration_json(double s) { return time_json(std::max(0.0, s)); }

json vector3_json(const Eigen::Vector3d& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }

json quaternion_json(const Eigen::Quaterniond& q) { return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}; }

json pose_json(const Pose3& p) { return {{"position", vector3_json(p.t)}, {"orientation", quaternion_json(p.q)}}; }

json color_json(const Color& c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }

json fields_json(const std::vector<PackedElementField>& fields) {
  json a = json::array();
  for (const auto& f : fields) a.push_back({{"name", f.name}, {"offset", f.offset}, {"type", static_cast<int>(f.type)}});
  return a;
}

json entity_json(const SceneEntity& e) {
  json metadata = json::array();
  for (const auto& [k, v] : e.metadata) metadata.push_back({{"key", k}, {"value", v}});
  json arrows = json::array(), cubes = json::array(), spheres = json::array(), cylinders = json::array(),
       lines = json::array(), texts = json::array();
  for (const auto& a : e.arrows)
    arrows.push_back({{"pose", pose_json(a.pose)},
                      {"shaft_length", a.shaft_length},
                      {"shaft_diameter", a.shaft_diameter},
                      {"head_length", a.head_length},
                      {"head_diameter", a.head_diameter},
                      {"color", color_json(a.color)}});
  for (const auto& c : e.cubes)
    cubes.push_back({{"pose", pose_json(c.pose)}, {"size", vector3_json(c.size)}, {"color", color_json(c.color)}});
  for (const auto& s : e.spheres)
    spheres.push_back({{"pose", pose_json(s.pose)}, {"size", vector3_json(s.size)}, {"color", color_json(s.color)}});
  for (const auto& c : e.cylinders)
    cylinders.push_back({{"pose", pose_json(c.pose)},
                         {"size", vector3_json(c.size)},
                         {"bottom_scale", c.bottom_scale},
                         {"top_scale", c.top_scale},
                         {"color", color_json(c.color)}});
  for (const auto& l : e.lines) {
    json points = json::array();
    for (const auto& p : l.points) points.push_back(vector3_json(p));
    lines.push_back({{"type", static_cast<int>(l.type)},
                     {"pose", pose_json(l.pose)},
                     {"thickness", l.thickness},
                     {"scale_invariant", l.scale_invariant},
                     {"points", points},
                     {"color", color_json(l.color)},
                     {"colors", json::array()},
                     {"indices", json::array()}});
  }
  for (const auto& t : e.texts)
    texts.push_back({{"pose", pose_json(t.pose)},
                     {"billboard", t.billboard},
                     {"font_size", t.font_size},
                     {"scale_invariant", t.scale_invariant},
                     {"color", color_json(t.color)},
                     {"text", t.text}});
  return {{"timestamp", time_json(e.stamp)},
          {"frame_id", e.frame_id},
          {"id", e.id},
          {"lifetime", duration_json(e.lifetime)},
          {"frame_locked", e.frame_locked},
          {"metadata", metadata},
          {"arrows", arrows},
          {"cubes", cubes},
          {"spheres", spheres},
          {"cylinders", cylinders},
          {"lines", lines},
          {"triangles", json::array()},
          {"texts", texts},
          {"models", json::array()}};
}

// Point clouds and grids carry hundreds of kB of base64: it is appended to the dumped JSON
// rather than put through nlohmann's string escaping, which base64 never needs.
std::string with_data(const json& j, std::string_view data) {
  std::string s = j.dump();
  s.pop_back();  // the closing brace
  s.reserve(s.size() + 12 + (data.size() + 2) / 3 * 4);
  s += ",\"data\":\"";
  s += base64_encode(data);
  s += "\"}";
  return s;
}

}  // namespace

std::string base64_encode(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out((bytes.size() + 2) / 3 * 4, '=');
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  char* o = out.data();
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{p[i]} << 16) | (std::uint32_t{p[i + 1]} << 8) | p[i + 2];
    *o++ = kAlphabet[v >> 18];
    *o++ = kAlphabet[(v >> 12) & 63];
    *o++ = kAlphabet[(v >> 6) & 63];
    *o++ = kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 2 == bytes.size();
    const std::uint32_t v = (std::uint32_t{p[i]} << 16) | (two ? std::uint32_t{p[i + 1]} << 8 : 0);
    *o++ = kAlphabet[v >> 18];
    *o++ = kAlphabet[(v >> 12) & 63];
    if (two) *o = kAlphabet[(v >> 6) & 63];
  }
  return out;
}

std::string to_json(const FrameTransform& m) {
  return json{{"timestamp", time_json(m.stamp)},
              {"parent_frame_id", m.parent_frame_id},
              {"child_frame_id", m.child_frame_id},
              {"translation", vector3_json(m.T_parent_child.t)},
              {"rotation", quaternion_json(m.T_parent_child.q)}}
      .dump();
}

std::string to_json(const SceneUpdate& m) {
  json deletions = json::array(), entities = json::array();
  for (const auto& d : m.deletions)
    deletions.push_back({{"timestamp", time_json(d.stamp)}, {"type", static_cast<int>(d.type)}, {"id", d.id}});
  for (const auto& e : m.entities) entities.push_back(entity_json(e));
  return json{{"deletions", deletions}, {"entities", entities}}.dump();
}

std::string to_json(const PointCloud& m) {
  return with_data({{"timestamp", time_json(m.stamp)},
                    {"frame_id", m.frame_id},
                    {"pose", pose_json(m.pose)},
                    {"point_stride", m.point_stride},
                    {"fields", fields_json(m.fields)}},
                   m.data);
}

std::string to_json(const Grid& m) {
  return with_data({{"timestamp", time_json(m.stamp)},
                    {"frame_id", m.frame_id},
                    {"pose", pose_json(m.pose)},
                    {"column_count", m.column_count},
                    {"cell_size", {{"x", m.cell_size.x()}, {"y", m.cell_size.y()}}},
                    {"row_stride", m.row_stride},
                    {"cell_stride", m.cell_stride},
                    {"fields", fields_json(m.fields)}},
                   m.data);
}

}  // namespace stepaside::formats::foxglove
