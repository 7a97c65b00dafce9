#pragma once
// A 2D occupancy grid in the map frame, laid out as ROS map_server / nav_msgs/OccupancyGrid:
// cell (col, row) = (0, 0) is the lower-left corner at `origin`, rows grow along +y.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace stepaside {

struct OccupancyGrid {
  enum Cell : std::int8_t { kFree = 0, kOccupied = 100, kUnknown = -1 };

  int width = 0;            ///< columns (along +x)
  int height = 0;           ///< rows (along +y)
  double resolution = 0.05; ///< metres per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< map-frame position of the lower-left corner
  std::vector<std::int8_t> cells;                     ///< row-major, width * height

  OccupancyGrid() = default;
  OccupancyGrid(int w, int h, double res, const Eigen::Vector2d& org, std::int8_t fill = kFree)
      : width(w), height(h), resolution(res), origin(org), cells(static_cast<size_t>(w) * h, fill) {}

  bool empty() const { return width == 0 || height == 0; }
  bool in_bounds(int col, int row) const { return col >= 0 && row >= 0 && col < width && row < height; }
  std::int8_t at(int col, int row) const { return cells[static_cast<size_t>(row) * width + col]; }
  std::int8_t& at(int col, int row) { return cells[static_cast<size_t>(row) * width + col]; }
  bool occupied(int col, int row) const { return in_bounds(col, row) && at(col, row) == kOccupied; }

  /// Cell containing a map-frame point, if inside the grid.
  std::optional<Eigen::Vector2i> cell_of(const Eigen::Vector2d& p) const;
  /// Map-frame centre of a cell.
  Eigen::Vector2d center_of(int col, int row) const {
    return origin + resolution * Eigen::Vector2d(col + 0.5, row + 0.5);
  }
  /// Map-frame upper corner (x max, y max) of the grid.
  Eigen::Vector2d extent_max() const { return origin + resolution * Eigen::Vector2d(width, height); }
};

/// Exact Euclidean distance (metres) from every cell centre to the nearest occupied cell centre,
/// computed with the linear-time separable algorithm of Felzenszwalb and Huttenlocher (2012).
/// Cells of an all-free grid get +infinity.
class DistanceField {
 public:
  DistanceField() = default;
  explicit DistanceField(const OccupancyGrid& grid);

  const OccupancyGrid& grid() const { return grid_; }
  /// Distance at a cell (0 on occupied cells).
  float at(int col, int row) const { return dist_[static_cast<size_t>(row) * grid_.width + col]; }
  /// Distance at a map-frame point, bilinear between cell centres; outside the grid the
  /// value of the nearest border cell plus the distance to the border.
  double distance(const Eigen::Vector2d& p) const;
  /// Gradient of distance() (points away from the nearest obstacle), central differences.
  Eigen::Vector2d gradient(const Eigen::Vector2d& p) const;

 private:
  OccupancyGrid grid_;
  std::vector<float> dist_;
};

}  // namespace stepaside
