#pragma once
// JSON Schemas (MCAP `jsonschema` encoding) of the Foxglove message types in
// foxglove_messages.hpp, under the schema names Foxglove recognises ("foxglove.SceneUpdate",
// ...). They state the same properties and types as @foxglove/schemas 2.1.0, every property
// required; tests/node validates our messages against both.

#include <string>

namespace stepaside::formats::foxglove {

/// An MCAP schema record's name and data.
struct JsonSchema {
  std::string name;
  std::string text;
};

JsonSchema frame_transform_schema();
JsonSchema scene_update_schema();
JsonSchema point_cloud_schema();
JsonSchema grid_schema();

}  // namespace stepaside::formats::foxglove
