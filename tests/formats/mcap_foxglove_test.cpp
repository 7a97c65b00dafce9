#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "formats/foxglove_messages.hpp"
#include "formats/foxglove_schemas.hpp"

namespace stepaside::formats::foxglove {
namespace {

using nlohmann::json;

// A small JSON Schema checker for the keywords our schemas use (type, properties, required,
// items, minimum, maximum); returns the first problem with its path, or "".
std::string check(const json& v, const json& s, const std::string& path = "$") {
  const std::string type = s.at("type");
  if (type == "object") {
    if (!v.is_object()) return path + ": not an object";
    for (const auto& r : s.at("required"))
      if (!v.contains(r.get<std::string>())) return path + ": missing " + r.get<std::string>();
    for (const auto& [k, sub] : s.at("properties").items())
      if (v.contains(k))
        if (auto p = check(v.at(k), sub, path + "." + k); !p.empty()) return p;
    return "";
  }
  if (type == "array") {
    if (!v.is_array()) return path + ": not an array";
    for (std::size_t i = 0; i < v.size(); ++i)
      if (auto p = check(v[i], s.at("items"), path + "[" + std::to_string(i) + "]"); !p.empty()) return p;
    return "";
  }
  if (type == "number" && !v.is_number()) return path + ": not a number";
  if (type == "integer") {
    if (!v.is_number_integer()) return path + ": not an integer";
    if (s.contains("minimum") && v.get<double>() < s["minimum"].get<double>()) return path + ": below minimum";
    if (s.contains("maximum") && v.get<double>() > s["maximum"].get<double>()) return path + ": above maximum";
  }
  if (type == "string" && !v.is_string()) return path + ": not a string";
  if (type == "boolean" && !v.is_boolean()) return path + ": not a boolean";
  return "";
}

TEST(FoxgloveTest, Base64MatchesRfc4648) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_encode(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(FoxgloveTest, FrameTransformValidatesAndSplitsTime) {
  FrameTransform m{12.25, "world", "base_link",
                   Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())), {1, 2, 0.3})};
  const json j = json::parse(to_json(m));
  EXPECT_EQ(check(j, json::parse(frame_transform_schema().text)), "");
  EXPECT_EQ(j["timestamp"]["sec"], 12);
  EXPECT_EQ(j["timestamp"]["nsec"], 250000000);
  EXPECT_EQ(j["translation"]["y"], 2.0);
  EXPECT_NEAR(j["rotation"]["z"].get<double>(), std::sin(0.25), 1e-12);
  EXPECT_EQ(frame_transform_schema().name, "foxglove.FrameTransform");
  m.stamp = std::nan("");
  EXPECT_THROW(to_json(m), std::invalid_argument);
  m.stamp = -1.0;
  EXPECT_THROW(to_json(m), std::invalid_argument);
}

TEST(FoxgloveTest, SceneUpdateWritesEveryArrayAndValidates) {
  SceneEntity e;
  e.stamp = 1.0;
  e.frame_id = "world";
  e.id = "person/1";
  e.metadata = {{"speed", "1.2"}};
  e.cylinders.push_back({Pose3(), {0.5, 0.5, 1.7}, 1.0, 1.0, {0.9, 0.3, 0.2, 0.8}});
  e.arrows.push_back({});
  e.texts.push_back({Pose3(), true, 14.0, true, {}, "1"});
  e.lines.push_back({LinePrimitive::kLineStrip, Pose3(), 0.05, false, {{0, 0, 0}, {1, 1, 0}}, {}});
  SceneUpdate u;
  u.entities.push_back(e);
  u.entities.push_back(SceneEntity{});  // empty entity: all arrays still present
  u.deletions.push_back({1.0, SceneEntityDeletion::kAll, ""});
  const json j = json::parse(to_json(u));
  EXPECT_EQ(check(j, json::parse(scene_update_schema().text)), "");
  EXPECT_EQ(j["entities"][1]["models"], json::array());
  EXPECT_EQ(j["entities"][0]["cylinders"][0]["size"]["z"], 1.7);
  EXPECT_EQ(j["entities"][0]["lines"][0]["points"].size(), 2u);
  EXPECT_EQ(j["deletions"][0]["type"], 1);
  // The checker itself must catch a missing property.
  json broken = j;
  broken["entities"][0].erase("spheres");
  EXPECT_NE(check(broken, json::parse(scene_update_schema().text)), "");
}

TEST(FoxgloveTest, PointCloudAndGridCarryBase64Data) {
  PointCloud pc;
  pc.stamp = 2.0;
  pc.frame_id = "livox_frame";
  pc.point_stride = 4;
  pc.fields = {{"x", 0, PackedElementField::kFloat32}};
  const float x = 1.5f;
  pc.data.assign(reinterpret_cast<const char*>(&x), 4);
  const json p = json::parse(to_json(pc));
  EXPECT_EQ(check(p, json::parse(point_cloud_schema().text)), "");
  EXPECT_EQ(p["data"], base64_encode(pc.data));
  EXPECT_EQ(p["fields"][0]["type"], 7);

  Grid g;
  g.frame_id = "world";
  g.column_count = 2;
  g.cell_size = {0.05, 0.05};
  g.cell_stride = 1;
  g.row_stride = 2;
  g.fields = {{"occupancy", 0, PackedElementField::kUint8}};
  g.data = std::string("\x00\x64\x64\x00", 4);
  const json gj = json::parse(to_json(g));
  EXPECT_EQ(check(gj, json::parse(grid_schema().text)), "");
  EXPECT_EQ(gj["data"], "AGRkAA==");
  EXPECT_EQ(gj["cell_size"]["x"], 0.05);
}

}  // namespace
}  // namespace stepaside::formats::foxglove
