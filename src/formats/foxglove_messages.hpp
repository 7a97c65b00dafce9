#pragma once
// Foxglove's well-known message types as JSON (MCAP `json` encoding), so our outputs show in
// Foxglove's 3D panel without configuration: foxglove.FrameTransform, foxglove.SceneUpdate,
// foxglove.PointCloud and foxglove.Grid (@foxglove/schemas 2.1.0 field names). Every property
// is written, empty arrays included, because those schemas list every property as required.
// Times are {sec, nsec}; binary fields are base64. The schemas are in foxglove_schemas.hpp.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/pose.hpp"
#include "core/time.hpp"

namespace stepaside::formats::foxglove {

struct Color {
  double r = 1.0, g = 1.0, b = 1.0, a = 1.0;  ///< 0..1
};

/// T_parent_child: where child_frame_id is in parent_frame_id.
struct FrameTransform {
  Time stamp = 0.0;
  std::string parent_frame_id, child_frame_id;
  Pose3 T_parent_child;
};

struct CubePrimitive {
  Pose3 pose;  ///< centre
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  Color color;
};
using SpherePrimitive = CubePrimitive;  ///< same fields; `size` are the diameters

struct CylinderPrimitive {
  Pose3 pose;  ///< centre; the axis is the pose's z
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double bottom_scale = 1.0, top_scale = 1.0;  ///< 0 makes a cone
  Color color;
};

struct ArrowPrimitive {
  Pose3 pose;  ///< tail; points along the pose's x
  double shaft_length = 1.0, shaft_diameter = 0.05, head_length = 0.2, head_diameter = 0.1;
  Color color;
};

struct LinePrimitive {
  enum Type : int { kLineStrip = 0, kLineLoop = 1, kLineList = 2 };
  Type type = kLineStrip;
  Pose3 pose;
  double thickness = 0.05;
  bool scale_invariant = false;  ///< thickness in pixels instead of metres
  std::vector<Eigen::Vector3d> points;
  Color color;
};

struct TextPrimitive {
  Pose3 pose;
  bool billboard = true;
  double font_size = 12.0;
  bool scale_invariant = true;
  Color color;
  std::string text;
};

struct SceneEntity {
  Time stamp = 0.0;
  std::string frame_id;
  std::string id;        ///< an entity replaces the earlier one with the same id
  double lifetime = 0.0; ///< s; 0 = until replaced or deleted
  bool frame_locked = false;
  std::vector<std::pair<std::string, std::string>> metadata;
  std::vector<ArrowPrimitive> arrows;
  std::vector<CubePrimitive> cubes;
  std::vector<SpherePrimitive> spheres;
  std::vector<CylinderPrimitive> cylinders;
  std::vector<LinePrimitive> lines;
  std::vector<TextPrimitive> texts;
};

struct SceneEntityDeletion {
  enum Type : int { kMatchingId = 0, kAll = 1 };
  Time stamp = 0.0;
  Type type = kMatchingId;
  std::string id;
};

struct SceneUpdate {
  std::vector<SceneEntityDeletion> deletions;
  std::vector<SceneEntity> entities;
};

/// A field of a packed point or cell (PackedElementField). The type codes are Foxglove's
/// NumericType, which differ from sensor_msgs/PointField's.
struct PackedElementField {
  enum Type : int { kUint8 = 1, kInt8 = 2, kUint16 = 3, kInt16 = 4, kUint32 = 5, kInt32 = 6, kFloat32 = 7, kFloat64 = 8 };
  std::string name;
  std::uint32_t offset = 0;
  Type type = kFloat32;
};

struct PointCloud {
  Time stamp = 0.0;
  std::string frame_id;
  Pose3 pose;  ///< of the points' origin in frame_id
  std::uint32_t point_stride = 0;
  std::vector<PackedElementField> fields;
  std::string data;  ///< raw bytes (base64 in the JSON)
};

/// A 2D grid of cells; cell (0, 0) is at `pose`, columns along its x, rows along its y.
struct Grid {
  Time stamp = 0.0;
  std::string frame_id;
  Pose3 pose;
  std::uint32_t column_count = 0;
  Eigen::Vector2d cell_size = Eigen::Vector2d::Ones();
  std::uint32_t row_stride = 0, cell_stride = 0;
  std::vector<PackedElementField> fields;
  std::string data;
};

/// The JSON text of each message (compact). Throws std::invalid_argument for a non-finite or
/// negative stamp.
std::string to_json(const FrameTransform& m);
std::string to_json(const SceneUpdate& m);
std::string to_json(const PointCloud& m);
std::string to_json(const Grid& m);

/// Standard base64 (RFC 4648, with '=' padding), as JSON Schema's contentEncoding "base64".
std::string base64_encode(std::string_view bytes);

}  // namespace stepaside::formats::foxglove
