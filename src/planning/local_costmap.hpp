#pragma once
// The fused local map of the avoidance stage (paper section IV-B and Fig. 4): a robot-centred
// grid holding the static obstacles (the known map, and the perception map's static points in
// the robot's height band) and every tracked person's footprint dilated along their predicted
// motion ("Volume x Velocity"), with exact Euclidean distance transforms for d(x).
//
// The two kinds of obstacle keep one distance field each, d_s(x) to the static ones and d_p(x)
// to the swept people, because equations 7 and 8 weigh them differently (potential_field.hpp,
// avoidance_point_selector.hpp): a wall does not move and may be passed closely, a person's
// path is uncertain. d(x) = min(d_s, d_p) is the fused map's distance of the paper.
//
// The grid is axis-aligned in the map frame (the robot is treated as a disc, so its heading
// does not matter) and its origin is snapped to a multiple of the resolution, so a cell keeps
// its place in the world as the robot moves and static obstacles do not shimmer by half a cell.
//
// A person is a disc of person_radius swept from their position along velocity * sweep_time:
// a capsule whose length grows with speed, so a fast walker blocks a longer stretch ahead of
// them and a standing person only their own footprint.
//
// Bad input never throws: points or people that are not finite are skipped and counted; a
// robot position that is not finite leaves the map as it was and says so.

#include <Eigen/Core>
#include <algorithm>
#include <span>

#include "core/occupancy_grid.hpp"
#include "prediction/predicted_person.hpp"

namespace stepaside::planning {

struct LocalCostmapConfig {
  double size = 10.0;        ///< m, edge of the square grid
  double resolution = 0.05;  ///< m
  /// The band of heights (map frame, ground at z = 0) in which a static point can touch the
  /// robot: above the ground returns, up to the top of a standing Go1 with its MID360 (~0.5 m)
  /// plus a margin. Table tops and ceilings above it do not block the robot.
  double min_obstacle_height = 0.1;
  double max_obstacle_height = 0.6;
  /// Known-map cells of unknown occupancy (map_server's -1) count as obstacles when true: they
  /// are usually outside the building, and nothing has shown them free.
  bool unknown_is_obstacle = true;
  /// A static point within this of a known-map obstacle (in cells, rounded up: two at 0.05 m)
  /// is that obstacle's face seen through the LiDAR's range noise, and marks nothing: the map
  /// already has it. Marked, the MID360's 2 cm of noise put cells up to 0.1 m in front of a
  /// corridor's walls (a point 2.5 sigma short is one in 160, and a wall returns thousands),
  /// and the walls' barrier (equation 7) and the local planner kept the robot that much
  /// further from the wall than the map says it is, off the clearance of a person passing it.
  /// 0: every point marks. Obstacles that are not in the map are marked wherever they stand
  /// further from it than this.
  double known_obstacle_tolerance = 0.1;
  /// CrowdNav's human radius.
  double person_radius = 0.3;
  /// How far ahead a person's footprint is swept: a 1.3 m/s walker blocks 6.5 m ahead of them,
  /// more than the avoidance point's sampling radius (3 m) plus its safety saturation (1.5 m),
  /// so that backing away along a person's path never scores safer (equation 8) than stepping
  /// out of it. With 2.5 s the robot in a corridor retreated in front of the person, just
  /// beyond the tip of their footprint, until it was cornered.
  double sweep_time = 5.0;

  template <class V>
  void visit(V& v) {
    v("size", size, "edge of the square robot-centred grid, m");
    v("resolution", resolution, "cell edge, m");
    v("min_obstacle_height", min_obstacle_height, "lowest static point that blocks the robot (map z), m");
    v("max_obstacle_height", max_obstacle_height, "highest static point that blocks the robot (map z), m");
    v("unknown_is_obstacle", unknown_is_obstacle, "known-map cells of unknown occupancy block the robot");
    v("known_obstacle_tolerance", known_obstacle_tolerance,
      "static points this close to a known-map obstacle are that obstacle and mark nothing (0: all mark), m");
    v("person_radius", person_radius, "radius of a person's footprint, m");
    v("sweep_time", sweep_time, "a person's footprint is swept along velocity * sweep_time, s");
  }
};

/// What one update used and skipped.
struct CostmapFusion {
  bool accepted = true;  ///< false: robot position not finite (or beyond 1e6 m), the map was left as it was
  int static_points_used = 0;     ///< marked on the grid
  int static_points_out_of_band = 0;
  int static_points_outside = 0;  ///< beyond the grid
  int static_points_not_finite = 0;
  int static_points_on_known = 0;  ///< within known_obstacle_tolerance of a known-map obstacle
  int people_swept = 0;
  int people_not_finite = 0;
};

class LocalCostmap {
 public:
  /// Throws std::invalid_argument for a config that cannot work (size or resolution <= 0, a
  /// grid of more than 4096 cells a side, negative radius, sweep time or known-obstacle
  /// tolerance, an empty height band).
  explicit LocalCostmap(const LocalCostmapConfig& config = {});

  /// Rebuilds the grid around the robot from the known map (may be null), static obstacle
  /// points (map frame) and people, then the distance fields (the people's only when there
  /// are people).
  CostmapFusion update(const Eigen::Vector2d& robot_position, const OccupancyGrid* known_map,
                       std::span<const Eigen::Vector3d> static_points,
                       std::span<const prediction::PredictedPerson> people);

  /// The fused obstacles: kOccupied or kFree. Empty before the first update.
  const OccupancyGrid& grid() const { return fused_; }
  /// d_s(x): distance from each cell centre to the nearest static obstacle cell centre (+inf
  /// if none).
  const DistanceField& static_field() const { return static_field_; }
  /// d_p(x): the same to the nearest swept footprint. Without people it has no grid and
  /// distance() is +inf everywhere.
  const DistanceField& people_field() const { return people_field_; }
  /// d(x) = min(d_s(x), d_p(x)).
  double distance(const Eigen::Vector2d& p) const {
    return std::min(static_field_.distance(p), people_field_.distance(p));
  }
  /// The robot position of the last accepted update.
  const Eigen::Vector2d& robot_position() const { return robot_position_; }
  const LocalCostmapConfig& config() const { return config_; }

 private:
  /// Marks the cells whose centres lie within radius of the segment a-b.
  static void mark_capsule(OccupancyGrid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius);

  LocalCostmapConfig config_;
  int cells_per_side_;
  Eigen::Vector2d robot_position_ = Eigen::Vector2d::Zero();
  OccupancyGrid fused_;
  DistanceField static_field_, people_field_;
};

}  // namespace stepaside::planning
