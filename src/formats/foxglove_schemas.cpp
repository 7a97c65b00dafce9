#include "formats/foxglove_schemas.hpp"

#include <nlohmann/json.hpp>

#include <string_view>
#include <utility>
#include <vector>

namespace stepaside::formats::foxglove {

namespace {

using nlohmann::json;
using Properties = std::vector<std::pair<std::string, json>>;

json number() { return {{"type", "number"}}; }
json integer(int min, long long max) { return {{"type", "integer"}, {"minimum", min}, {"maximum", max}}; }
json uint32() { return integer(0, 4294967295LL); }
json string() { return {{"type", "string"}}; }
json boolean() { return {{"type", "boolean"}}; }
json bytes() { return {{"type", "string"}, {"contentEncoding", "base64"}}; }
json array(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }

// An object whose every property is required, as in @foxglove/schemas.
json object(std::string_view title, const Properties& properties) {
  json props = json::object(), required = json::array();
  for (const auto& [name, schema] : properties) {
    props[name] = schema;
    required.push_back(name);
  }
  return {{"title", title}, {"type", "object"}, {"properties", props}, {"required", required}};
}

json time() { return object("time", {{"sec", uint32()}, {"nsec", integer(0, 999999999)}}); }
json vector3() { return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
json quaternion() {
  return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
json pose() { return object("foxglove.Pose", {{"position", vector3()}, {"orientation", quaternion()}}); }
json color() { return object("foxglove.Color", {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}); }
json packed_element_field() {
  return object("foxglove.PackedElementField", {{"name", string()}, {"offset", uint32()}, {"type", integer(0, 8)}});
}

json scene_entity() {
  const json p = pose(), c = color(), v = vector3();
  return object(
      "foxglove.SceneEntity",
      {{"timestamp", time()},
       {"frame_id", string()},
       {"id", string()},
       {"lifetime", time()},
       {"frame_locked", boolean()},
       {"metadata", array(object("foxglove.KeyValuePair", {{"key", string()}, {"value", string()}}))},
       {"arrows", array(object("foxglove.ArrowPrimitive", {{"pose", p},
                                                           {"shaft_length", number()},
                                                           {"shaft_diameter", number()},
                                                           {"head_length", number()},
                                                           {"head_diameter", number()},
                                                           {"color", c}}))},
       {"cubes", array(object("foxglove.CubePrimitive", {{"pose", p}, {"size", v}, {"color", c}}))},
       {"spheres", array(object("foxglove.SpherePrimitive", {{"pose", p}, {"size", v}, {"color", c}}))},
       {"cylinders", array(object("foxglove.CylinderPrimitive", {{"pose", p},
                                                                 {"size", v},
                                                                 {"bottom_scale", number()},
                                                                 {"top_scale", number()},
                                                                 {"color", c}}))},
       {"lines", array(object("foxglove.LinePrimitive", {{"type", integer(0, 2)},
                                                         {"pose", p},
                                                         {"thickness", number()},
                                                         {"scale_invariant", boolean()},
                                                         {"points", array(v)},
                                                         {"color", c},
                                                         {"colors", array(c)},
                                                         {"indices", array(uint32())}}))},
       {"triangles", array(object("foxglove.TriangleListPrimitive",
                                  {{"pose", p}, {"points", array(v)}, {"color", c}, {"colors", array(c)},
                                   {"indices", array(uint32())}}))},
       {"texts", array(object("foxglove.TextPrimitive", {{"pose", p},
                                                         {"billboard", boolean()},
                                                         {"font_size", number()},
                                                         {"scale_invariant", boolean()},
                                                         {"color", c},
                                                         {"text", string()}}))},
       {"models", array(object("foxglove.ModelPrimitive", {{"pose", p},
                                                           {"scale", v},
                                                           {"color", c},
                                                           {"override_color", boolean()},
                                                           {"url", string()},
                                                           {"media_type", string()},
                                                           {"data", bytes()}}))}});
}

JsonSchema make(std::string name, json schema) { return {std::move(name), schema.dump()}; }

}  // namespace

JsonSchema frame_transform_schema() {
  return make("foxglove.FrameTransform", object("foxglove.FrameTransform", {{"timestamp", time()},
                                                                           {"parent_frame_id", string()},
                                                                           {"child_frame_id", string()},
                                                                           {"translation", vector3()},
                                                                           {"rotation", quaternion()}}));
}

JsonSchema scene_update_schema() {
  return make("foxglove.SceneUpdate",
              object("foxglove.SceneUpdate",
                     {{"deletions", array(object("foxglove.SceneEntityDeletion",
                                                 {{"timestamp", time()}, {"type", integer(0, 1)}, {"id", string()}}))},
                      {"entities", array(scene_entity())}}));
}

JsonSchema point_cloud_schema() {
  return make("foxglove.PointCloud", object("foxglove.PointCloud", {{"timestamp", time()},
                                                                   {"frame_id", string()},
                                                                   {"pose", pose()},
                                                                   {"point_stride", uint32()},
                                                                   {"fields", array(packed_element_field())},
                                                                   {"data", bytes()}}));
}

JsonSchema grid_schema() {
  return make("foxglove.Grid",
              object("foxglove.Grid", {{"timestamp", time()},
                                       {"frame_id", string()},
                                       {"pose", pose()},
                                       {"column_count", uint32()},
                                       {"cell_size", object("foxglove.Vector2", {{"x", number()}, {"y", number()}})},
                                       {"row_stride", uint32()},
                                       {"cell_stride", uint32()},
                                       {"fields", array(packed_element_field())},
                                       {"data", bytes()}}));
}

}  // namespace stepaside::formats::foxglove
