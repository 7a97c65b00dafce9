#include "lio/voxel_downsample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <stdexcept>

namespace stepaside::lio {
namespace {

// A fixed fraction in [0, 1) for a leaf: the splitmix64 finaliser scrambles the packed
// coordinates, so neighbouring leaves get unrelated target times.
double unit_fraction(std::uint64_t key) {
  key += 0x9e3779b97f4a7c15ull;
  key = (key ^ (key >> 30)) * 0xbf58476d1ce4e5b9ull;
  key = (key ^ (key >> 27)) * 0x94d049bb133111ebull;
  key ^= key >> 31;
  return static_cast<double>(key >> 11) * 0x1.0p-53;
}

}  // namespace

std::uint64_t leaf_key(const Eigen::Vector3d& p, double inv_leaf_size) {
  const Eigen::Array3d c = (p * inv_leaf_size).array().floor().max(-1e15).min(1e15);  // castable to int64
  const auto k = [&](int i) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(c[i]) & 0x1fffff); };
  return k(0) | (k(1) << 21) | (k(2) << 42);
}

std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points, double leaf_size) {
  std::vector<Eigen::Vector3d> out;
  if (!(leaf_size > 0.0)) {
    for (const auto& p : points)
      if (p.allFinite()) out.push_back(p);
    return out;
  }
  struct Leaf {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
  };
  std::vector<Leaf> leaves;
  std::unordered_map<std::uint64_t, std::size_t> index;  // packed leaf coordinates -> leaves
  index.reserve(points.size());
  const double inv = 1.0 / leaf_size;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const auto [it, fresh] = index.emplace(leaf_key(p, inv), leaves.size());
    if (fresh) leaves.emplace_back();
    leaves[it->second].sum += p;
    ++leaves[it->second].n;
  }
  out.reserve(leaves.size());
  for (const auto& l : leaves) out.push_back(l.sum / l.n);
  return out;
}

std::vector<std::size_t> voxel_select(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                                      double leaf_size) {
  if (points.size() != times.size()) throw std::invalid_argument("voxel_select: one time per point");
  std::vector<std::size_t> out;
  if (!(leaf_size > 0.0)) {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].allFinite()) out.push_back(i);
    return out;
  }
  double t_min = INFINITY, t_max = -INFINITY;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].allFinite() && std::isfinite(times[i])) {
      t_min = std::min(t_min, times[i]);
      t_max = std::max(t_max, times[i]);
    }
  struct Leaf {
    double target;
    std::size_t best;
    double best_gap;
  };
  std::unordered_map<std::uint64_t, Leaf> leaves;
  leaves.reserve(points.size());
  const double inv = 1.0 / leaf_size;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite() || !std::isfinite(times[i])) continue;
    const std::uint64_t key = leaf_key(points[i], inv);
    auto [it, fresh] = leaves.try_emplace(key);
    Leaf& leaf = it->second;
    if (fresh) leaf = {t_min + unit_fraction(key) * (t_max - t_min), i, INFINITY};
    const double gap = std::abs(times[i] - leaf.target);
    if (gap < leaf.best_gap) {
      leaf.best = i;
      leaf.best_gap = gap;
    }
  }
  out.reserve(leaves.size());
  for (const auto& [key, leaf] : leaves) out.push_back(leaf.best);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace stepaside::lio
