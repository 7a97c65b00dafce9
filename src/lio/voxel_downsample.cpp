#include "lio/voxel_downsample.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace stepaside::lio {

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
    // 21 bits per axis: leaves within +-1e6 leaf sizes of the origin stay distinct (10 km at 1 cm).
    const Eigen::Array3d c = (p * inv).array().floor().max(-1e15).min(1e15);  // castable to int64
    const auto k = [&](int i) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(c[i]) & 0x1fffff); };
    const std::uint64_t key = k(0) | (k(1) << 21) | (k(2) << 42);
    const auto [it, fresh] = index.emplace(key, leaves.size());
    if (fresh) leaves.emplace_back();
    leaves[it->second].sum += p;
    ++leaves[it->second].n;
  }
  out.reserve(leaves.size());
  for (const auto& l : leaves) out.push_back(l.sum / l.n);
  return out;
}

}  // namespace stepaside::lio
