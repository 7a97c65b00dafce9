#include "lio/voxel_downsample.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

namespace stepaside::lio {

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

std::vector<std::size_t> voxel_select(const std::vector<Eigen::Vector3d>& points, double leaf_size) {
  std::vector<std::size_t> out;
  if (!(leaf_size > 0.0)) {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].allFinite()) out.push_back(i);
    return out;
  }
  std::unordered_set<std::uint64_t> taken;
  taken.reserve(points.size());
  const double inv = 1.0 / leaf_size;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].allFinite() && taken.insert(leaf_key(points[i], inv)).second) out.push_back(i);
  return out;
}

}  // namespace stepaside::lio
