#include "core/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stepaside {

std::optional<Eigen::Vector2i> OccupancyGrid::cell_of(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d c = (p - origin) / resolution;
  const int col = static_cast<int>(std::floor(c.x()));
  const int row = static_cast<int>(std::floor(c.y()));
  if (!in_bounds(col, row)) return std::nullopt;
  return Eigen::Vector2i(col, row);
}

namespace {

// 1D squared distance transform of f (Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions", Theory of Computing 8, 2012). f[i] is 0 on sites and +inf elsewhere.
void edt_1d(const double* f, int n, double* d, int* v, double* z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    while (k >= 0) {
      const double s = ((f[q] + q * double(q)) - (f[v[k]] + v[k] * double(v[k]))) / (2.0 * (q - v[k]));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInf : ((f[q] + q * double(q)) - (f[v[k - 1]] + v[k - 1] * double(v[k - 1]))) /
                                (2.0 * (q - v[k - 1]));
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    d[q] = (q - v[j]) * double(q - v[j]) + f[v[j]];
  }
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid) : grid_(grid) {
  const int w = grid.width, h = grid.height;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> sq(static_cast<size_t>(w) * h);
  const int n = std::max(w, h);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int r = 0; r < h; ++r) {  // along rows
    for (int c = 0; c < w; ++c) f[c] = grid.at(c, r) == OccupancyGrid::kOccupied ? 0.0 : kInf;
    edt_1d(f.data(), w, d.data(), v.data(), z.data());
    for (int c = 0; c < w; ++c) sq[static_cast<size_t>(r) * w + c] = d[c];
  }
  for (int c = 0; c < w; ++c) {  // then along columns
    for (int r = 0; r < h; ++r) f[r] = sq[static_cast<size_t>(r) * w + c];
    edt_1d(f.data(), h, d.data(), v.data(), z.data());
    for (int r = 0; r < h; ++r) sq[static_cast<size_t>(r) * w + c] = d[r];
  }
  dist_.resize(sq.size());
  for (size_t i = 0; i < sq.size(); ++i)
    dist_[i] = static_cast<float>(std::sqrt(sq[i]) * grid.resolution);
}

double DistanceField::distance(const Eigen::Vector2d& p) const {
  // No obstacle anywhere: every cell is +inf (and bilinear weights would turn it into NaN).
  if (grid_.empty() || !std::isfinite(dist_[0])) return std::numeric_limits<double>::infinity();
  // Continuous cell coordinates with centres on integers.
  const Eigen::Vector2d c = (p - grid_.origin) / grid_.resolution - Eigen::Vector2d(0.5, 0.5);
  const Eigen::Vector2d clamped(std::clamp(c.x(), 0.0, double(grid_.width - 1)),
                                std::clamp(c.y(), 0.0, double(grid_.height - 1)));
  const double outside = (c - clamped).norm() * grid_.resolution;
  const int c0 = std::min(static_cast<int>(clamped.x()), grid_.width - 1);
  const int r0 = std::min(static_cast<int>(clamped.y()), grid_.height - 1);
  const int c1 = std::min(c0 + 1, grid_.width - 1), r1 = std::min(r0 + 1, grid_.height - 1);
  const double fx = clamped.x() - c0, fy = clamped.y() - r0;
  const double v = (1 - fx) * (1 - fy) * at(c0, r0) + fx * (1 - fy) * at(c1, r0) +
                   (1 - fx) * fy * at(c0, r1) + fx * fy * at(c1, r1);
  return v + outside;
}

Eigen::Vector2d DistanceField::gradient(const Eigen::Vector2d& p) const {
  const double e = 0.5 * grid_.resolution;
  return {(distance(p + Eigen::Vector2d(e, 0)) - distance(p - Eigen::Vector2d(e, 0))) / (2 * e),
          (distance(p + Eigen::Vector2d(0, e)) - distance(p - Eigen::Vector2d(0, e))) / (2 * e)};
}

}  // namespace stepaside
