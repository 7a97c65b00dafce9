#include "sim/world.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/octants.hpp"

namespace stepaside::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Diffuse albedos at 905 nm, distinct so that intensity tells surfaces apart in a cloud.
constexpr float kFloorReflectivity = 0.25f;     // grey concrete or linoleum
constexpr float kCeilingReflectivity = 0.7f;    // painted plaster
constexpr float kWallReflectivity = 0.65f;      // painted plaster
constexpr float kBoxReflectivity = 0.45f;       // cardboard, wood
constexpr float kCylinderReflectivity = 0.55f;  // concrete pillar, plastic bin

constexpr double kEmptyMapResolution = 0.05;  // m, footprint grid when there is no map
constexpr double kEmptyMapMargin = 2.0;       // m, around the shapes

// The grid walk jumps across a free square once it saves a few single-cell steps.
constexpr int kMinJumpClearance = 3;

// The interval of ray parameters s over which a ray is inside a convex solid, built by
// intersecting the solid's slabs, and the face entered at `lo`: 2 * axis for the low face of a
// slab (outward normal -axis), 2 * axis + 1 for the high face; kNoFace while `lo` is still the
// caller's lower bound.
constexpr int kNoFace = -1;
constexpr int kSideFace = 6;  // the curved side of a cylinder

struct Span {
  double lo = -kInf;
  double hi = kInf;
  int face = kNoFace;

  void clear() { lo = kInf, hi = -kInf; }
  /// Range at which the ray meets the solid within (0, max_range]; 0 from inside.
  std::optional<double> entry(double max_range) const {
    if (lo > hi || hi <= 0.0 || lo > max_range) return std::nullopt;
    return std::max(lo, 0.0);
  }
};

// Narrows `span` to lo <= o + s * d <= hi along slab axis `axis`.
inline void clip_slab(double o, double d, double lo, double hi, int axis, Span& span) {
  if (d == 0.0) {  // parallel to the slab: inside it for every s, or for none
    if (o < lo || o > hi) span.clear();
    return;
  }
  const double inv = 1.0 / d;
  double s_lo = (lo - o) * inv, s_hi = (hi - o) * inv;
  int face = 2 * axis;  // moving up the axis, the ray enters the low face
  if (d < 0.0) {
    std::swap(s_lo, s_hi);
    face += 1;
  }
  if (s_lo > span.lo) {
    span.lo = s_lo;
    span.face = face;
  }
  span.hi = std::min(span.hi, s_hi);
}

// Narrows `span` to the inside of the infinite vertical cylinder |xy - center| <= radius.
void clip_vertical_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                            const Eigen::Vector2d& center, double radius, Span& span) {
  const Eigen::Vector2d w = o.head<2>() - center;
  const Eigen::Vector2d dxy = d.head<2>();
  const double a = dxy.squaredNorm(), b = w.dot(dxy), c = w.squaredNorm() - radius * radius;
  if (a < 1e-18) {  // vertical ray: inside for every s, or for none
    if (c > 0.0) span.clear();
    return;
  }
  const double disc = b * b - a * c;
  if (disc < 0.0) {
    span.clear();
    return;
  }
  const double root = std::sqrt(disc);
  const double s_in = (-b - root) / a, s_out = (-b + root) / a;
  if (s_in > span.lo) {
    span.lo = s_in;
    span.face = kSideFace;
  }
  span.hi = std::min(span.hi, s_out);
}

// True if the segment origin + s * dir, s in [0, reach], passes within sqrt(radius2) of center:
// a cheap reject before the exact test of a box or cylinder.
bool segment_near(const Eigen::Vector3d& center, double radius2, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& dir, double reach) {
  const Eigen::Vector3d w = center - origin;
  const double s = std::clamp(w.dot(dir), 0.0, reach);
  return (w - s * dir).squaredNorm() <= radius2;
}

// Outward normal of slab face `face` given the solid's three slab axes.
Eigen::Vector3d face_normal(int face, const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                            const Eigen::Vector3d& z) {
  const Eigen::Vector3d& axis = face < 2 ? x : face < 4 ? y : z;
  return face % 2 == 1 ? axis : Eigen::Vector3d(-axis);
}

// Closest distance between a point and an axis-aligned square (centre, half side).
double distance_to_square(const Eigen::Vector2d& p, const Eigen::Vector2d& center, double half) {
  const Eigen::Vector2d gap = ((p - center).cwiseAbs().array() - half).max(0.0).matrix();
  return gap.norm();
}

// Distance from a point to the ground-plane footprint of a box (0 inside).
double distance_to_box(const Eigen::Vector2d& p, const Box& box) {
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-box.yaw) * (p - box.center.head<2>());
  const Eigen::Vector2d gap =
      (local.cwiseAbs().array() - 0.5 * box.size.head<2>().array()).max(0.0).matrix();
  return gap.norm();
}

// True if the square cell (centre, half side) overlaps the box footprint: separating axis
// test on the cell's axes (x, y) and the box's axes (u, v).
bool cell_overlaps_box(const Eigen::Vector2d& cell, double half, const Box& box) {
  const double c = std::abs(std::cos(box.yaw)), s = std::abs(std::sin(box.yaw));
  const double hx = 0.5 * box.size.x(), hy = 0.5 * box.size.y();
  const Eigen::Vector2d delta = cell - box.center.head<2>();
  if (std::abs(delta.x()) > half + c * hx + s * hy) return false;
  if (std::abs(delta.y()) > half + s * hx + c * hy) return false;
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-box.yaw) * delta;
  const double cell_extent = half * (c + s);
  return std::abs(local.x()) <= hx + cell_extent && std::abs(local.y()) <= hy + cell_extent;
}

// Ground-plane bounding rectangle of a box footprint.
void box_bounds(const Box& box, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
  const double c = std::abs(std::cos(box.yaw)), s = std::abs(std::sin(box.yaw));
  const Eigen::Vector2d ext(c * 0.5 * box.size.x() + s * 0.5 * box.size.y(),
                            s * 0.5 * box.size.x() + c * 0.5 * box.size.y());
  lo = box.center.head<2>() - ext;
  hi = box.center.head<2>() + ext;
}

}  // namespace

StaticWorld::StaticWorld(OccupancyGrid map, double wall_height, std::vector<Box> boxes,
                         std::vector<Cylinder> cylinders, double ceiling_height)
    : map_(std::move(map)),
      wall_height_(wall_height),
      ceiling_height_(ceiling_height),
      boxes_(std::move(boxes)),
      cylinders_(std::move(cylinders)) {
  for (const Box& box : boxes_) box_axes_.emplace_back(std::cos(box.yaw), std::sin(box.yaw));
  compute_clearance();
  rasterise_footprint();
  distance_ = DistanceField(footprint_);
}

void StaticWorld::compute_clearance() {
  // Chessboard distance transform in two raster passes (Rosenfeld & Pfaltz): each pass takes
  // the smallest neighbour value + 1 over the half of the 8-neighbourhood already visited.
  const int w = map_.width, h = map_.height;
  clearance_.assign(static_cast<std::size_t>(w) * h, 255);
  for (std::size_t i = 0; i < clearance_.size(); ++i)
    if (map_.cells[i] == OccupancyGrid::kOccupied) clearance_[i] = 0;
  auto relax = [&](int c, int r, const int (*neighbours)[2]) {
    int best = clearance_[static_cast<std::size_t>(r) * w + c];
    for (int i = 0; i < 4; ++i) {
      const int nc = c + neighbours[i][0], nr = r + neighbours[i][1];
      if (nc >= 0 && nr >= 0 && nc < w && nr < h)
        best = std::min(best, clearance_[static_cast<std::size_t>(nr) * w + nc] + 1);
    }
    clearance_[static_cast<std::size_t>(r) * w + c] = static_cast<std::uint8_t>(best);
  };
  static constexpr int kBefore[4][2] = {{-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  static constexpr int kAfter[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) relax(c, r, kBefore);
  for (int r = h - 1; r >= 0; --r)
    for (int c = w - 1; c >= 0; --c) relax(c, r, kAfter);
}

void StaticWorld::rasterise_footprint() {
  footprint_ = map_;
  if (footprint_.empty()) {
    if (boxes_.empty() && cylinders_.empty()) return;  // open floor: nothing to rasterise
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
    for (const Box& box : boxes_) {
      Eigen::Vector2d b_lo, b_hi;
      box_bounds(box, b_lo, b_hi);
      lo = lo.cwiseMin(b_lo);
      hi = hi.cwiseMax(b_hi);
    }
    for (const Cylinder& cyl : cylinders_) {
      lo = lo.cwiseMin(cyl.center - Eigen::Vector2d::Constant(cyl.radius));
      hi = hi.cwiseMax(cyl.center + Eigen::Vector2d::Constant(cyl.radius));
    }
    lo.array() -= kEmptyMapMargin;
    hi.array() += kEmptyMapMargin;
    const Eigen::Vector2i cells = ((hi - lo) / kEmptyMapResolution).array().ceil().cast<int>();
    footprint_ = OccupancyGrid(cells.x(), cells.y(), kEmptyMapResolution, lo);
  }

  OccupancyGrid& grid = footprint_;
  const double half = 0.5 * grid.resolution;
  // Visits the cells whose squares meet the rectangle [lo, hi] and marks those `overlaps` accepts.
  auto mark = [&](const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, auto overlaps) {
    const Eigen::Vector2d a = (lo - grid.origin) / grid.resolution;
    const Eigen::Vector2d b = (hi - grid.origin) / grid.resolution;
    const int c0 = std::max(0, static_cast<int>(std::floor(a.x())));
    const int r0 = std::max(0, static_cast<int>(std::floor(a.y())));
    const int c1 = std::min(grid.width - 1, static_cast<int>(std::floor(b.x())));
    const int r1 = std::min(grid.height - 1, static_cast<int>(std::floor(b.y())));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        if (overlaps(grid.center_of(c, r))) grid.at(c, r) = OccupancyGrid::kOccupied;
  };
  for (const Box& box : boxes_) {
    Eigen::Vector2d lo, hi;
    box_bounds(box, lo, hi);
    mark(lo, hi, [&](const Eigen::Vector2d& cell) { return cell_overlaps_box(cell, half, box); });
  }
  for (const Cylinder& cyl : cylinders_) {
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(cyl.radius);
    mark(cyl.center - r, cyl.center + r, [&](const Eigen::Vector2d& cell) {
      return distance_to_square(cyl.center, cell, half) <= cyl.radius;
    });
  }
}

std::optional<RayHit> StaticWorld::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                        double max_range) const {
  return cast_shapes(origin, dir, max_range, nullptr, nullptr);
}

std::optional<RayHit> StaticWorld::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                        double max_range, const ShapeCulling& culling) const {
  const int o = octant(dir);
  return cast_shapes(origin, dir, max_range, &culling.boxes[o], &culling.cylinders[o]);
}

ShapeCulling StaticWorld::cull(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  // A ray from a point within l of the segment's midpoint m is parallel to one from m shifted
  // by at most l. Toward a box whose footprint lies d > l from m, that one points within
  // asin(l / d) of the angles its corners span from m; toward a cylinder (radius r, axis c) it
  // passes within r + l of c, within asin((r + l) / |c - m|) of the direction to c.
  ShapeCulling culling;
  const Eigen::Vector2d m = 0.5 * (from + to).head<2>();
  const double l = 0.5 * (to - from).head<2>().norm();
  auto add = [](std::array<std::vector<std::uint32_t>, 8>& lists, std::size_t i, const std::array<bool, 8>& in) {
    for (int o = 0; o < 8; ++o)
      if (in[o]) lists[o].push_back(static_cast<std::uint32_t>(i));
  };
  std::array<bool, 8> all;
  all.fill(true);
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& box = boxes_[i];
    const Eigen::Vector2d u = box_axes_[i], v(-u.y(), u.x()), half = 0.5 * box.size.head<2>();
    const Eigen::Vector2d to_center = box.center.head<2>() - m;
    const Eigen::Vector2d local(-to_center.dot(u), -to_center.dot(v));  // m in the box frame
    const double d = (local.cwiseAbs() - half).cwiseMax(0.0).norm();
    if (d <= l) {
      add(culling.boxes, i, all);
      continue;
    }
    // The corners' angles about the direction to the centre: the footprint does not hold m, so
    // they span less than pi around it.
    const double middle = std::atan2(to_center.y(), to_center.x());
    const Eigen::Vector2d w = to_center.normalized();
    double lo = 0.0, hi = 0.0;
    for (const double a : {-1.0, 1.0})
      for (const double b : {-1.0, 1.0}) {
        const Eigen::Vector2d corner = to_center + a * half.x() * u + b * half.y() * v;
        const double angle = std::atan2(w.x() * corner.y() - w.y() * corner.x(), w.dot(corner));
        lo = std::min(lo, angle);
        hi = std::max(hi, angle);
      }
    add(culling.boxes, i, octants_of_cone(middle + 0.5 * (lo + hi), 0.5 * (hi - lo) + std::asin(l / d)));
  }
  for (std::size_t i = 0; i < cylinders_.size(); ++i) {
    const Eigen::Vector2d to_center = cylinders_[i].center - m;
    const double reach = cylinders_[i].radius + l, distance = to_center.norm();
    add(culling.cylinders, i,
        distance <= reach ? all : octants_of_cone(std::atan2(to_center.y(), to_center.x()), std::asin(reach / distance)));
  }
  return culling;
}

std::optional<RayHit> StaticWorld::cast_shapes(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                               double max_range, const std::vector<std::uint32_t>* boxes,
                                               const std::vector<std::uint32_t>* cylinders) const {
  std::optional<RayHit> best;
  double reach = max_range;  // each test only looks nearer than the best hit so far
  auto take = [&](double range, const Eigen::Vector3d& normal, float reflectivity) {
    best = RayHit{range, normal, kLabelStatic, reflectivity};
    reach = range;
  };

  // The floor: the half-space z <= 0.
  if (origin.z() <= 0.0) {
    take(0.0, -dir, kFloorReflectivity);
  } else if (dir.z() < 0.0 && -origin.z() / dir.z() <= reach) {
    take(-origin.z() / dir.z(), Eigen::Vector3d::UnitZ(), kFloorReflectivity);
  }
  // The ceiling, indoors: the half-space z >= ceiling_height.
  if (ceiling_height_ > 0.0) {
    const double above = ceiling_height_ - origin.z();
    if (above <= 0.0) take(0.0, -dir, kCeilingReflectivity);
    else if (dir.z() > 0.0 && above / dir.z() <= reach) take(above / dir.z(), -Eigen::Vector3d::UnitZ(), kCeilingReflectivity);
  }

  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  auto test_box = [&](std::size_t i) {
    // Slabs in the box frame (axes u, v, z); the box's half sizes bound them.
    const Box& box = boxes_[i];
    if (!segment_near(box.center, 0.25 * box.size.squaredNorm(), origin, dir, reach)) return;
    const Eigen::Vector3d u(box_axes_[i].x(), box_axes_[i].y(), 0.0), v(-u.y(), u.x(), 0.0);
    const Eigen::Vector3d p = origin - box.center;
    Span span;
    clip_slab(p.dot(u), dir.dot(u), -0.5 * box.size.x(), 0.5 * box.size.x(), 0, span);
    clip_slab(p.dot(v), dir.dot(v), -0.5 * box.size.y(), 0.5 * box.size.y(), 1, span);
    clip_slab(p.z(), dir.z(), -0.5 * box.size.z(), 0.5 * box.size.z(), 2, span);
    if (const auto s = span.entry(reach))
      take(*s, *s > 0.0 ? face_normal(span.face, u, v, up) : Eigen::Vector3d(-dir), kBoxReflectivity);
  };
  auto test_cylinder = [&](std::size_t i) {
    const Cylinder& cyl = cylinders_[i];
    const Eigen::Vector3d middle(cyl.center.x(), cyl.center.y(), 0.5 * cyl.height);
    const double radius2 = cyl.radius * cyl.radius + 0.25 * cyl.height * cyl.height;
    if (!segment_near(middle, radius2, origin, dir, reach)) return;
    Span span;
    clip_slab(origin.z(), dir.z(), 0.0, cyl.height, 2, span);  // the caps
    clip_vertical_cylinder(origin, dir, cyl.center, cyl.radius, span);
    const auto s = span.entry(reach);
    if (!s) return;
    Eigen::Vector3d normal = -dir;
    if (*s > 0.0 && span.face == kSideFace)
      normal << ((origin + *s * dir).head<2>() - cyl.center) / cyl.radius, 0.0;
    else if (*s > 0.0)
      normal = span.face % 2 == 1 ? up : Eigen::Vector3d(-up);
    take(*s, normal, kCylinderReflectivity);
  };
  // In index order either way, so that culling changes no hit.
  if (boxes) for (const std::uint32_t i : *boxes) test_box(i);
  else for (std::size_t i = 0; i < boxes_.size(); ++i) test_box(i);
  if (cylinders) for (const std::uint32_t i : *cylinders) test_cylinder(i);
  else for (std::size_t i = 0; i < cylinders_.size(); ++i) test_cylinder(i);

  // The grid walk is the costly part: it only needs to go as far as the nearest hit so far.
  if (!map_.empty()) {
    if (const auto wall = cast_walls(origin, dir, 0.0, reach)) best = wall;
  }
  return best;
}

std::optional<RayHit> StaticWorld::cast_walls(const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& dir, double s_min,
                                              double s_max) const {
  // Clip to the slab of wall heights and to the grid, so that rays that climb above the walls
  // or leave the map stop early.
  const Eigen::Vector2d grid_max = map_.extent_max();
  Span span;
  span.lo = s_min;
  span.hi = s_max;
  clip_slab(origin.x(), dir.x(), map_.origin.x(), grid_max.x(), 0, span);
  clip_slab(origin.y(), dir.y(), map_.origin.y(), grid_max.y(), 1, span);
  clip_slab(origin.z(), dir.z(), 0.0, wall_height_, 2, span);
  if (span.lo > span.hi) return std::nullopt;

  auto wall_hit = [](double s, const Eigen::Vector3d& normal) {
    return RayHit{s, normal, kLabelStatic, kWallReflectivity};
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();

  // The walk works in cell units (the grid corner at 0, one unit per cell) while s stays in
  // metres along the ray: the ray is at u + s * v.
  const double inv_res = 1.0 / map_.resolution;
  const double ux = (origin.x() - map_.origin.x()) * inv_res, uy = (origin.y() - map_.origin.y()) * inv_res;
  const double vx = dir.x() * inv_res, vy = dir.y() * inv_res;
  // The clipped ray lies inside the grid, where truncation is floor; clamping absorbs the
  // rounding at the border.
  auto cell_index = [](double u, int size) { return std::clamp(static_cast<int>(u), 0, size - 1); };
  int col = cell_index(ux + span.lo * vx, map_.width);
  int row = cell_index(uy + span.lo * vy, map_.height);
  auto clearance = [&](int c, int r) { return clearance_[static_cast<std::size_t>(r) * map_.width + c]; };
  if (clearance(col, row) == 0)  // entered through the top, a border, or starts inside
    return wall_hit(span.lo, span.face == kNoFace
                                 ? Eigen::Vector3d(-dir)
                                 : face_normal(span.face, x, y, Eigen::Vector3d::UnitZ()));

  // Amanatides & Woo: s at which the ray leaves column c (row r) on its way, and the s
  // between two column (row) boundaries.
  const int step_col = vx > 0.0 ? 1 : -1, step_row = vy > 0.0 ? 1 : -1;
  const double col_offset = (step_col > 0 ? 1.0 : 0.0) - ux, row_offset = (step_row > 0 ? 1.0 : 0.0) - uy;
  const double s_per_col = vx != 0.0 ? 1.0 / vx : 0.0, s_per_row = vy != 0.0 ? 1.0 / vy : 0.0;
  auto col_exit = [&](int c) { return vx != 0.0 ? (c + col_offset) * s_per_col : kInf; };
  auto row_exit = [&](int r) { return vy != 0.0 ? (r + row_offset) * s_per_row : kInf; };
  const double delta_col = vx != 0.0 ? std::abs(s_per_col) : kInf;
  const double delta_row = vy != 0.0 ? std::abs(s_per_row) : kInf;
  double next_col = col_exit(col), next_row = row_exit(row);
  const Eigen::Vector3d col_face = -double(step_col) * x, row_face = -double(step_row) * y;

  while (true) {
    const int free = clearance(col, row);
    double s;
    bool through_col;
    if (free >= kMinJumpClearance) {
      // Every cell less than `free` away in both directions is free: leave that square at once,
      // into the first cell beyond it.
      const int reach = free - 1;
      const double s_col = col_exit(col + step_col * reach), s_row = row_exit(row + step_row * reach);
      through_col = s_col < s_row;
      s = through_col ? s_col : s_row;
      if (s > span.hi) return std::nullopt;
      if (through_col) {
        col += step_col * free;
        row = std::clamp(static_cast<int>(uy + s * vy), row - reach, row + reach);
      } else {
        row += step_row * free;
        col = std::clamp(static_cast<int>(ux + s * vx), col - reach, col + reach);
      }
      if (!map_.in_bounds(col, row)) return std::nullopt;
      next_col = col_exit(col);
      next_row = row_exit(row);
    } else {
      through_col = next_col < next_row;
      if (through_col) {
        s = next_col;
        col += step_col;
        next_col += delta_col;
      } else {
        s = next_row;
        row += step_row;
        next_row += delta_row;
      }
      if (s > span.hi || !map_.in_bounds(col, row)) return std::nullopt;
    }
    if (clearance(col, row) == 0) return wall_hit(std::max(s, span.lo), through_col ? col_face : row_face);
  }
}

bool StaticWorld::disc_collides(const Eigen::Vector2d& center, double radius) const {
  for (const Box& box : boxes_)
    if (distance_to_box(center, box) <= radius) return true;
  for (const Cylinder& cyl : cylinders_)
    if ((center - cyl.center).norm() <= radius + cyl.radius) return true;
  return !map_.empty() && disc_touches_walls(center, radius);
}

bool StaticWorld::disc_touches_walls(const Eigen::Vector2d& center, double radius) const {
  const double res = map_.resolution;
  const Eigen::Vector2d lo = (center.array() - radius - map_.origin.array()) / res;
  const Eigen::Vector2d hi = (center.array() + radius - map_.origin.array()) / res;
  const int c0 = std::max(0, static_cast<int>(std::floor(lo.x())));
  const int r0 = std::max(0, static_cast<int>(std::floor(lo.y())));
  const int c1 = std::min(map_.width - 1, static_cast<int>(std::floor(hi.x())));
  const int r1 = std::min(map_.height - 1, static_cast<int>(std::floor(hi.y())));
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c)
      if (map_.at(c, r) == OccupancyGrid::kOccupied &&
          distance_to_square(center, map_.center_of(c, r), 0.5 * res) <= radius)
        return true;
  return false;
}

}  // namespace stepaside::sim
