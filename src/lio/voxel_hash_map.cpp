#include "lio/voxel_hash_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stepaside::lio {

std::size_t VoxelHashMap::KeyHash::operator()(const Key& k) const {
  // The spatial hash of Teschner et al. (2003), as iVox uses: large primes, xor-combined.
  return static_cast<std::size_t>((static_cast<std::int64_t>(k.x()) * 73856093) ^
                                  (static_cast<std::int64_t>(k.y()) * 19349669) ^
                                  (static_cast<std::int64_t>(k.z()) * 83492791));
}

VoxelHashMap::VoxelHashMap(const VoxelHashMapConfig& config) : config_(config) {
  if (!(config_.voxel_size > 0.0)) throw std::invalid_argument("voxel_size must be positive");
  if (config_.max_points_per_voxel < 1) throw std::invalid_argument("max_points_per_voxel must be at least 1");
  if (!(config_.min_point_spacing >= 0.0)) throw std::invalid_argument("min_point_spacing must be >= 0");
  if (config_.max_voxels < 1) throw std::invalid_argument("max_voxels must be at least 1");
  const int t = config_.nearby_type;
  if (t != 0 && t != 6 && t != 18 && t != 26)
    throw std::invalid_argument("nearby_type must be 0, 6, 18 or 26, not " + std::to_string(t));
  inv_voxel_size_ = 1.0 / config_.voxel_size;

  // A neighbour offset with m non-zero coordinates is a face (m = 1), edge (2) or corner (3).
  const int max_nonzero = t == 0 ? 0 : t == 6 ? 1 : t == 18 ? 2 : 3;
  nearby_.push_back(Key::Zero());
  for (int m = 1; m <= max_nonzero; ++m)
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if ((x != 0) + (y != 0) + (z != 0) == m) nearby_.emplace_back(x, y, z);
}

VoxelHashMap::Key VoxelHashMap::key_of(const Eigen::Vector3d& p) const {
  // Clamped so that the cast to int is defined; points beyond 1e9 voxels share boundary voxels.
  return (p * inv_voxel_size_).array().floor().max(-1e9).min(1e9).cast<int>();
}

std::size_t VoxelHashMap::insert(const Eigen::Vector3d& point) {
  if (!point.allFinite()) return 0;
  const Key key = key_of(point);
  auto it = index_.find(key);
  if (it == index_.end()) {
    if (index_.size() >= static_cast<std::size_t>(config_.max_voxels)) {
      point_count_ -= voxels_.back().points.size();
      index_.erase(voxels_.back().key);
      voxels_.pop_back();
    }
    voxels_.push_front({key, {}});
    it = index_.emplace(key, voxels_.begin()).first;
  } else if (it->second != voxels_.begin()) {
    voxels_.splice(voxels_.begin(), voxels_, it->second);  // iterators stay valid
  }
  auto& pts = it->second->points;
  if (pts.size() >= static_cast<std::size_t>(config_.max_points_per_voxel)) return 0;
  const Eigen::Vector3f p = point.cast<float>();
  const float spacing2 = static_cast<float>(config_.min_point_spacing * config_.min_point_spacing);
  for (const auto& q : pts)
    if ((q - p).squaredNorm() < spacing2) return 0;
  if (pts.empty()) pts.reserve(config_.max_points_per_voxel);
  pts.push_back(p);
  ++point_count_;
  return 1;
}

std::size_t VoxelHashMap::insert(const std::vector<Eigen::Vector3d>& points) {
  std::size_t kept = 0;
  for (const auto& p : points) kept += insert(p);
  return kept;
}

void VoxelHashMap::knn(const Eigen::Vector3d& query, int k, std::vector<Neighbor>& out) const {
  out.clear();
  if (k <= 0 || !query.allFinite()) return;
  const Key center = key_of(query);
  const Eigen::Vector3f q = query.cast<float>();
  const double size = config_.voxel_size;
  for (const Key& offset : nearby_) {
    const Key key = center + offset;
    if (static_cast<int>(out.size()) == k) {
      // A voxel whose box lies farther than the k-th neighbour found so far cannot improve on it:
      // skipped before the hash lookup. Own voxel first (nearby_), so once it has filled `out`
      // most face neighbours go this way; this is about half of the odometry's time on a full
      // map. The slack covers the float rounding of the point distances below.
      const Eigen::Vector3d lo = key.cast<double>() * size;
      const Eigen::Vector3d gap = (lo - query).cwiseMax(query - (lo.array() + size).matrix()).cwiseMax(0.0);
      if (gap.squaredNorm() > out.back().squared_distance + 1e-6) continue;
    }
    const auto it = index_.find(key);
    if (it == index_.end()) continue;
    for (const auto& p : it->second->points) {
      const double d2 = static_cast<double>((p - q).squaredNorm());
      if (static_cast<int>(out.size()) == k && d2 >= out.back().squared_distance) continue;
      if (static_cast<int>(out.size()) == k) out.pop_back();
      // Insertion into a list of at most k (5) entries: cheaper than a heap at this size.
      auto pos = std::upper_bound(out.begin(), out.end(), d2,
                                  [](double d, const Neighbor& n) { return d < n.squared_distance; });
      out.insert(pos, {p.cast<double>(), d2});
    }
  }
}

void VoxelHashMap::remove_far(const Eigen::Vector3d& center, double radius) {
  const double r2 = radius * radius;
  for (auto it = voxels_.begin(); it != voxels_.end();) {
    const Eigen::Vector3d c = (it->key.cast<double>().array() + 0.5) * config_.voxel_size;
    if ((c - center).squaredNorm() > r2) {
      point_count_ -= it->points.size();
      index_.erase(it->key);
      it = voxels_.erase(it);
    } else {
      ++it;
    }
  }
}

std::vector<Eigen::Vector3d> VoxelHashMap::points() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(point_count_);
  for (const auto& v : voxels_)
    for (const auto& p : v.points) out.push_back(p.cast<double>());
  return out;
}

}  // namespace stepaside::lio
