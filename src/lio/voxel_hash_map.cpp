#include "lio/voxel_hash_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stepaside::lio {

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
  rehash(1024);
}

VoxelHashMap::Key VoxelHashMap::key_of(const Eigen::Vector3d& p) const {
  // Clamped so that the cast to int is defined; points beyond 1e9 voxels share boundary voxels.
  return (p * inv_voxel_size_).array().floor().max(-1e9).min(1e9).cast<int>();
}

std::size_t VoxelHashMap::home(const Key& key) const {
  // The spatial hash of Teschner et al. (2003), as iVox uses (large primes, xor-combined), then
  // Fibonacci hashing: the top bits of a multiplication by 2^64 / phi pick the slot, so the
  // power-of-two table uses every bit of the product.
  const auto h = static_cast<std::uint64_t>((static_cast<std::int64_t>(key.x()) * 73856093) ^
                                            (static_cast<std::int64_t>(key.y()) * 19349669) ^
                                            (static_cast<std::int64_t>(key.z()) * 83492791));
  return static_cast<std::size_t>((h * 0x9e3779b97f4a7c15ull) >> shift_);
}

std::size_t VoxelHashMap::find(const Key& key) const {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t s = home(key);; s = (s + 1) & mask) {
    if (table_[s].block == kFree) return kAbsent;
    if (table_[s].key == key) return s;
  }
}

void VoxelHashMap::rehash(std::size_t table_size) {
  std::vector<Slot> old(table_size);
  old.swap(table_);
  shift_ = 64 - std::countr_zero(table_size);
  const std::size_t mask = table_size - 1;
  for (const Slot& slot : old) {
    if (slot.block == kFree) continue;
    std::size_t s = home(slot.key);
    while (table_[s].block != kFree) s = (s + 1) & mask;
    table_[s] = slot;
  }
}

std::size_t VoxelHashMap::add(const Key& key) {
  if (voxel_count_ >= static_cast<std::size_t>(config_.max_voxels)) evict_least_recent();
  if (2 * (voxel_count_ + 1) > table_.size()) rehash(2 * table_.size());
  std::uint32_t block;
  if (!free_blocks_.empty()) {
    block = free_blocks_.back();
    free_blocks_.pop_back();
  } else {
    block = static_cast<std::uint32_t>(pool_.size() / static_cast<std::size_t>(config_.max_points_per_voxel));
    pool_.resize(pool_offset(block + 1));
  }
  const std::size_t mask = table_.size() - 1;
  std::size_t s = home(key);
  while (table_[s].block != kFree) s = (s + 1) & mask;
  table_[s] = {key, block, 0, stamp_};
  ++voxel_count_;
  return s;
}

void VoxelHashMap::erase(const Key& key) {
  std::size_t i = find(key);
  if (i == kAbsent) return;
  free_blocks_.push_back(table_[i].block);
  point_count_ -= table_[i].count;
  --voxel_count_;
  // Backward-shift deletion: the entries after the freed slot that could not sit in their home
  // slot move back, so every lookup still meets its key before a free slot (no tombstones).
  const std::size_t mask = table_.size() - 1;
  for (std::size_t j = (i + 1) & mask; table_[j].block != kFree; j = (j + 1) & mask) {
    const std::size_t h = home(table_[j].key);
    // The entry at j stays unless i lies cyclically in [h, j): then it can move back to i.
    const bool stays = i <= j ? (i < h && h <= j) : (i < h || h <= j);
    if (stays) continue;
    table_[i] = table_[j];
    i = j;
  }
  table_[i] = Slot{};
}

template <class Drop>
void VoxelHashMap::erase_if(Drop drop) {
  // Keys first, then erasures: an erasure moves later entries back, past a running scan.
  std::vector<Key> keys;
  for (const Slot& slot : table_)
    if (slot.block != kFree && drop(slot)) keys.push_back(slot.key);
  for (const Key& key : keys) erase(key);
}

void VoxelHashMap::evict_least_recent() {
  // The least recently updated eighth (at least one voxel) at once: an O(map) pass every
  // max_voxels / 8 new voxels instead of a recency list touched on every insertion.
  std::vector<std::uint64_t> stamps;
  stamps.reserve(voxel_count_);
  for (const Slot& slot : table_)
    if (slot.block != kFree) stamps.push_back(slot.stamp);
  if (stamps.empty()) return;
  const std::size_t n = std::max<std::size_t>(1, stamps.size() / 8);
  std::nth_element(stamps.begin(), stamps.begin() + static_cast<std::ptrdiff_t>(n - 1), stamps.end());
  const std::uint64_t cutoff = stamps[n - 1];
  erase_if([cutoff](const Slot& slot) { return slot.stamp <= cutoff; });
}

std::size_t VoxelHashMap::insert(const Eigen::Vector3d& point) {
  if (!point.allFinite()) return 0;
  ++stamp_;
  const Key key = key_of(point);
  std::size_t s = find(key);
  if (s == kAbsent) s = add(key);
  Slot& slot = table_[s];
  slot.stamp = stamp_;
  if (slot.count >= static_cast<std::uint32_t>(config_.max_points_per_voxel)) return 0;
  const Eigen::Vector3f p = point.cast<float>();
  const float spacing2 = static_cast<float>(config_.min_point_spacing * config_.min_point_spacing);
  Eigen::Vector3f* pts = pool_.data() + pool_offset(slot.block);
  for (std::uint32_t k = 0; k < slot.count; ++k)
    if ((pts[k] - p).squaredNorm() < spacing2) return 0;
  pts[slot.count++] = p;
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
      // most face neighbours go this way (knn is the odometry's largest cost on a full map).
      // The slack covers the float rounding of the point distances below.
      const Eigen::Vector3d lo = key.cast<double>() * size;
      const Eigen::Vector3d gap = (lo - query).cwiseMax(query - (lo.array() + size).matrix()).cwiseMax(0.0);
      if (gap.squaredNorm() > out.back().squared_distance + 1e-6) continue;
    }
    const std::size_t s = find(key);
    if (s == kAbsent) continue;
    const Eigen::Vector3f* pts = pool_.data() + pool_offset(table_[s].block);
    for (std::uint32_t n = 0; n < table_[s].count; ++n) {
      const Eigen::Vector3f& p = pts[n];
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
  erase_if([&](const Slot& slot) {
    const Eigen::Vector3d c = (slot.key.cast<double>().array() + 0.5) * config_.voxel_size;
    return (c - center).squaredNorm() > r2;
  });
}

std::vector<Eigen::Vector3d> VoxelHashMap::points() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(point_count_);
  for (const Slot& slot : table_)
    for (std::uint32_t n = 0; n < slot.count; ++n) out.push_back(pool_[pool_offset(slot.block) + n].cast<double>());
  return out;
}

}  // namespace stepaside::lio
