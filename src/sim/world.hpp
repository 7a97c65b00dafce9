#pragma once
// The static world the simulator casts rays into: a ROS map_server occupancy grid whose occupied
// cells are extruded from the floor to `wall_height`, plus boxes and vertical cylinders, plus the
// floor plane z = 0. Ray casting is exact (each surface is intersected analytically) and uses a
// 2D grid traversal (Amanatides & Woo) over the map, so a ray's cost grows with the cells it
// crosses, not with the size of the map; across open space it jumps over squares of cells
// known to be free (each cell stores its chessboard distance to the nearest wall). Every solid
// is seen from outside; a ray that starts inside one (a sensor buried in a wall) hits it at
// range 0, so the LiDAR's blind zone drops it.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "core/point_frame.hpp"

namespace stepaside::sim {

/// An upright box: centre of its volume, full edge lengths, rotation about +z.
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double yaw = 0.0;

  template <class V>
  void visit(V& v) {
    v("center", center, "centre of the box volume [x, y, z], m");
    v("size", size, "full edge lengths [x, y, z], m");
    v("yaw", yaw, "rotation about +z, rad");
  }
};

/// A vertical cylinder standing on the floor (a pillar, a bin).
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.25;
  double height = 1.0;

  template <class V>
  void visit(V& v) {
    v("center", center, "axis position [x, y], m");
    v("radius", radius, "m");
    v("height", height, "m, from the floor");
  }
};

/// What a ray hit.
struct RayHit {
  double range = 0.0;                 ///< distance along the unit ray direction, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< surface normal at the hit, world frame
  std::int32_t label = kLabelStatic;  ///< kLabelStatic or a person id
  float reflectivity = 0.5f;          ///< surface albedo in [0, 1]
};

/// The boxes and cylinders (indices into StaticWorld::boxes() and cylinders(), ascending) that
/// a ray can meet, per octant of its direction (octant()), for rays that start anywhere on a
/// segment of the sensor's path: a LiDAR sweep tests these instead of every shape.
struct ShapeCulling {
  std::array<std::vector<std::uint32_t>, 8> boxes, cylinders;
};

class StaticWorld {
 public:
  StaticWorld() = default;
  /// `map` may be empty (an open floor). Walls are extruded from z = 0 to `wall_height`.
  /// `ceiling_height` > 0 closes the world with a ceiling plane there (indoors); 0 is open sky.
  StaticWorld(OccupancyGrid map, double wall_height, std::vector<Box> boxes,
              std::vector<Cylinder> cylinders, double ceiling_height = 0.0);

  /// Nearest hit along origin + s * dir for s in (0, max_range]; dir must be a unit vector.
  /// (Range 0 if the origin is inside a solid.)
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                             double max_range) const;
  /// The same, testing only the shapes `culling` lists for dir's octant: the same hit when
  /// `culling` is cull() of a segment that holds `origin`.
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range,
                             const ShapeCulling& culling) const;
  /// The shapes that rays starting anywhere between `from` and `to` can meet, by octant.
  ShapeCulling cull(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  /// True if a disc (in the ground plane) overlaps or touches a wall cell, a box or a cylinder
  /// (boxes count at any height: the footprint of everything static is an obstacle).
  bool disc_collides(const Eigen::Vector2d& center, double radius) const;

  /// Map plus boxes and cylinders rasterised into one grid (for distance queries and planning):
  /// the map's geometry, or, for an empty map, a 0.05 m grid covering the boxes and cylinders
  /// with a 2 m margin. A cell is occupied if it overlaps a shape.
  const OccupancyGrid& footprint() const { return footprint_; }
  /// Distance from any ground-plane point to the nearest static obstacle, m.
  const DistanceField& distance_field() const { return distance_; }

  const OccupancyGrid& map() const { return map_; }
  double wall_height() const { return wall_height_; }
  double ceiling_height() const { return ceiling_height_; }
  const std::vector<Box>& boxes() const { return boxes_; }
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }

 private:
  /// cast() over the listed shapes (null: all of them).
  std::optional<RayHit> cast_shapes(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range,
                                    const std::vector<std::uint32_t>* boxes,
                                    const std::vector<std::uint32_t>* cylinders) const;
  /// Nearest wall (extruded occupied cell) hit for s in [s_min, s_max].
  std::optional<RayHit> cast_walls(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                   double s_min, double s_max) const;
  bool disc_touches_walls(const Eigen::Vector2d& center, double radius) const;
  void rasterise_footprint();
  void compute_clearance();

  OccupancyGrid map_;
  double wall_height_ = 2.0;
  double ceiling_height_ = 0.0;
  std::vector<Box> boxes_;
  std::vector<Cylinder> cylinders_;
  std::vector<Eigen::Vector2d> box_axes_;  ///< (cos yaw, sin yaw) of each box
  /// Per map cell: chessboard distance in cells to the nearest wall cell (0 on walls, capped
  /// at 255), so every cell less than that away in both directions is free.
  std::vector<std::uint8_t> clearance_;
  OccupancyGrid footprint_;
  DistanceField distance_;
};

}  // namespace stepaside::sim
