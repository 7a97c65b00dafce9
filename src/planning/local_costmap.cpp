#include "planning/local_costmap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace stepaside::planning {

LocalCostmap::LocalCostmap(const LocalCostmapConfig& c) : config_(c), cells_per_side_(0) {
  const auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(c.size) || !finite(c.resolution) || !(c.size > 0.0) || !(c.resolution > 0.0))
    throw std::invalid_argument("local costmap: size and resolution must be > 0");
  cells_per_side_ = static_cast<int>(std::lround(c.size / c.resolution));
  if (cells_per_side_ < 1 || cells_per_side_ > 4096)
    throw std::invalid_argument("local costmap: size / resolution must give 1 to 4096 cells a side");
  if (!finite(c.person_radius) || c.person_radius < 0.0 || !finite(c.sweep_time) || c.sweep_time < 0.0)
    throw std::invalid_argument("local costmap: person_radius and sweep_time must be >= 0");
  if (!finite(c.min_obstacle_height) || !finite(c.max_obstacle_height) ||
      !(c.min_obstacle_height < c.max_obstacle_height))
    throw std::invalid_argument("local costmap: min_obstacle_height must be below max_obstacle_height");
  if (!finite(c.known_obstacle_tolerance) || c.known_obstacle_tolerance < 0.0)
    throw std::invalid_argument("local costmap: known_obstacle_tolerance must be >= 0");
}

namespace {

// 1 where a cell lies within k cells (Chebyshev) of an occupied cell of `grid`: a running count
// of occupied cells in a window of 2k + 1, along the rows and then along the columns.
std::vector<std::uint8_t> near_occupied(const OccupancyGrid& grid, int k) {
  const int w = grid.width, h = grid.height;
  std::vector<std::uint8_t> along_rows(grid.cells.size(), 0), near(grid.cells.size(), 0);
  const auto window = [k](int n, auto&& occupied, auto&& mark) {
    int count = 0;
    for (int i = 0; i < std::min(k, n); ++i) count += occupied(i);
    for (int i = 0; i < n; ++i) {
      if (i + k < n) count += occupied(i + k);
      if (i - k - 1 >= 0) count -= occupied(i - k - 1);
      if (count > 0) mark(i);
    }
  };
  for (int r = 0; r < h; ++r)
    window(w, [&](int c) { return grid.at(c, r) == OccupancyGrid::kOccupied ? 1 : 0; },
           [&](int c) { along_rows[static_cast<size_t>(r) * w + c] = 1; });
  for (int c = 0; c < w; ++c)
    window(h, [&](int r) { return int(along_rows[static_cast<size_t>(r) * w + c]); },
           [&](int r) { near[static_cast<size_t>(r) * w + c] = 1; });
  return near;
}

}  // namespace

void LocalCostmap::mark_capsule(OccupancyGrid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                double radius) {
  const double res = grid.resolution;
  const Eigen::Vector2d lo = a.cwiseMin(b).array() - radius, hi = a.cwiseMax(b).array() + radius;
  // Cells whose centres can lie in the capsule's bounding box, clipped to the grid in floating
  // point first (a huge but finite velocity must not overflow the int conversion).
  const auto first = [&](double v, double o, int n) {
    return static_cast<int>(std::clamp(std::ceil((v - o) / res - 0.5), 0.0, double(n)));
  };
  const auto last = [&](double v, double o, int n) {
    return static_cast<int>(std::clamp(std::floor((v - o) / res - 0.5), -1.0, double(n - 1)));
  };
  const int c0 = first(lo.x(), grid.origin.x(), grid.width), c1 = last(hi.x(), grid.origin.x(), grid.width);
  const int r0 = first(lo.y(), grid.origin.y(), grid.height), r1 = last(hi.y(), grid.origin.y(), grid.height);
  const Eigen::Vector2d ab = b - a;
  const double ab2 = ab.squaredNorm();
  const double r2 = radius * radius;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const Eigen::Vector2d ap = grid.center_of(c, r) - a;
      const double s = ab2 > 0.0 ? std::clamp(ap.dot(ab) / ab2, 0.0, 1.0) : 0.0;
      if ((ap - s * ab).squaredNorm() <= r2) grid.at(c, r) = OccupancyGrid::kOccupied;
    }
  }
}

CostmapFusion LocalCostmap::update(const Eigen::Vector2d& robot_position, const OccupancyGrid* known_map,
                                   std::span<const Eigen::Vector3d> static_points,
                                   std::span<const prediction::PredictedPerson> people) {
  CostmapFusion fusion;
  // Beyond a million metres no map applies, and cell indices would overflow.
  if (!robot_position.allFinite() || robot_position.cwiseAbs().maxCoeff() > 1e6) {
    fusion.accepted = false;
    return fusion;
  }
  robot_position_ = robot_position;
  const double res = config_.resolution;
  const double half = 0.5 * cells_per_side_ * res;
  const Eigen::Vector2d origin = ((robot_position.array() - half) / res).floor() * res;
  OccupancyGrid grid(cells_per_side_, cells_per_side_, res, origin, OccupancyGrid::kFree);

  if (known_map != nullptr && !known_map->empty()) {
    // The known-map column of every local column and row of every local row, looked up once
    // (clamped in floating point first: the known map's origin may be anywhere), -1 outside.
    const auto index = [](double v, double origin, double resolution, int n) {
      const double i = std::floor((v - origin) / resolution);
      return i >= 0.0 && i < n ? static_cast<int>(i) : -1;
    };
    std::vector<int> known_col(static_cast<size_t>(grid.width));
    for (int c = 0; c < grid.width; ++c)
      known_col[static_cast<size_t>(c)] =
          index(grid.origin.x() + (c + 0.5) * res, known_map->origin.x(), known_map->resolution, known_map->width);
    for (int r = 0; r < grid.height; ++r) {
      const int kr = index(grid.origin.y() + (r + 0.5) * res, known_map->origin.y(), known_map->resolution,
                           known_map->height);
      if (kr < 0) continue;  // beyond the known map: only perception can say
      for (int c = 0; c < grid.width; ++c) {
        const int kc = known_col[static_cast<size_t>(c)];
        if (kc < 0) continue;
        const std::int8_t v = known_map->at(kc, kr);
        if (v == OccupancyGrid::kOccupied || (v == OccupancyGrid::kUnknown && config_.unknown_is_obstacle))
          grid.at(c, r) = OccupancyGrid::kOccupied;
      }
    }
  }

  // Computed only when some known obstacle is there to be near.
  std::vector<std::uint8_t> near_known;
  if (config_.known_obstacle_tolerance > 0.0 &&
      std::find(grid.cells.begin(), grid.cells.end(), OccupancyGrid::kOccupied) != grid.cells.end())
    near_known = near_occupied(grid, static_cast<int>(std::ceil(config_.known_obstacle_tolerance / res - 1e-9)));

  for (const Eigen::Vector3d& p : static_points) {
    if (!p.allFinite()) {
      ++fusion.static_points_not_finite;
      continue;
    }
    if (p.z() < config_.min_obstacle_height || p.z() > config_.max_obstacle_height) {
      ++fusion.static_points_out_of_band;
      continue;
    }
    // The distance test first keeps the cell index in range for any finite point.
    const auto cell = (p.head<2>() - robot_position).cwiseAbs().maxCoeff() <= half + res
                          ? grid.cell_of(p.head<2>())
                          : std::nullopt;
    if (!cell) {
      ++fusion.static_points_outside;
      continue;
    }
    if (!near_known.empty() && near_known[static_cast<size_t>(cell->y()) * grid.width + cell->x()]) {
      ++fusion.static_points_on_known;
      continue;
    }
    grid.at(cell->x(), cell->y()) = OccupancyGrid::kOccupied;
    ++fusion.static_points_used;
  }

  static_field_ = DistanceField(grid);
  OccupancyGrid swept(cells_per_side_, cells_per_side_, res, origin, OccupancyGrid::kFree);
  for (const prediction::PredictedPerson& person : people) {
    if (!person.position.allFinite() || !person.velocity.allFinite()) {
      ++fusion.people_not_finite;
      continue;
    }
    // Volume x velocity: the footprint swept along the predicted motion.
    mark_capsule(swept, person.position, person.position + config_.sweep_time * person.velocity,
                 config_.person_radius);
    ++fusion.people_swept;
  }
  people_field_ = fusion.people_swept > 0 ? DistanceField(swept) : DistanceField();
  for (std::size_t i = 0; i < grid.cells.size(); ++i)
    if (swept.cells[i] == OccupancyGrid::kOccupied) grid.cells[i] = OccupancyGrid::kOccupied;
  fused_ = std::move(grid);
  return fusion;
}

}  // namespace stepaside::planning
