#pragma once
// The incremental map of the LiDAR odometry: an iVox-like voxel hash map (the grid map of
// Point-LIO's current master, after Faster-LIO's iVox).
//
// Space is cut into cubic voxels; a hash table maps a voxel's integer coordinates to the few map
// points inside it. The table is open addressing (linear probing, at most half full) and every
// voxel's points sit in one pool, so a lookup is one probe of a flat array and one read of the
// points: no bucket chains, list nodes or per-voxel allocations, which made the node-based
// table's lookups most of the nearest-neighbour search's time. Insertion downsamples (a point closer than `min_point_spacing` to one already
// in its voxel is dropped, and a full voxel takes no more), so a static surface seen again and
// again does not grow the map. Nearest neighbours are searched in the query's voxel and its
// nearby voxels only (`nearby_type`, Point-LIO's ivox_nearby_type), which is exact within about
// one voxel and approximate beyond: enough for 5-point plane fitting. Memory is bounded twice:
// at most `max_voxels` voxels (when full, the least recently updated eighth is dropped, iVox's
// LRU done in batches) and `remove_far` drops the voxels beyond a radius of the robot.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace stepaside::lio {

struct VoxelHashMapConfig {
  double voxel_size = 0.5;
  int max_points_per_voxel = 20;
  double min_point_spacing = 0.1;
  int nearby_type = 6;
  int max_voxels = 200000;

  template <class V>
  void visit(V& v) {
    v("voxel_size", voxel_size, "edge of a map voxel, m (about the size of a 5-point plane patch)");
    v("max_points_per_voxel", max_points_per_voxel,
      "points a voxel keeps; later points in a full voxel are dropped");
    v("min_point_spacing", min_point_spacing,
      "a new point closer than this to a point of its voxel is dropped (map downsampling), m");
    v("nearby_type", nearby_type,
      "voxels searched for neighbours besides the query's own: 0, 6 (faces), 18 (+ edges) or 26 "
      "(+ corners), as Point-LIO's ivox_nearby_type");
    v("max_voxels", max_voxels,
      "most voxels kept; when full, the least recently updated eighth goes first (bounds memory "
      "to max_voxels * max_points_per_voxel points)");
  }
};

/// A map point found by `VoxelHashMap::knn`.
struct Neighbor {
  Eigen::Vector3d point;
  double squared_distance = 0.0;
};

class VoxelHashMap {
 public:
  /// Throws std::invalid_argument on a config it cannot work with (non-positive sizes, a
  /// nearby_type other than 0, 6, 18, 26).
  explicit VoxelHashMap(const VoxelHashMapConfig& config = {});

  /// Adds points (map frame, m), downsampling as described above. Returns how many were kept.
  std::size_t insert(const std::vector<Eigen::Vector3d>& points);
  std::size_t insert(const Eigen::Vector3d& point);

  /// The up to k map points nearest to `query` among its voxel and the nearby voxels, nearest
  /// first, in `out` (cleared first; reuse it across calls to avoid allocations).
  void knn(const Eigen::Vector3d& query, int k, std::vector<Neighbor>& out) const;

  /// Drops every voxel whose centre is farther than `radius` from `center` (m).
  void remove_far(const Eigen::Vector3d& center, double radius);

  std::size_t voxel_count() const { return voxel_count_; }
  std::size_t point_count() const { return point_count_; }
  bool empty() const { return point_count_ == 0; }
  /// Every map point (for saving, drawing and tests; O(map size)).
  std::vector<Eigen::Vector3d> points() const;
  const VoxelHashMapConfig& config() const { return config_; }

 private:
  using Key = Eigen::Vector3i;
  static constexpr std::uint32_t kFree = 0xffffffffu;
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);
  /// A voxel, held in the table itself: a lookup reads one slot, then the voxel's points.
  struct Slot {
    Key key = Key::Zero();
    std::uint32_t block = kFree;  // its points: pool_[block * max_points_per_voxel, + count); kFree: no voxel
    std::uint32_t count = 0;
    std::uint64_t stamp = 0;      // the insertion that last reached it, for the LRU
  };

  Key key_of(const Eigen::Vector3d& p) const;
  std::size_t home(const Key& key) const;
  /// The slot of `key`, or kAbsent.
  std::size_t find(const Key& key) const;
  /// Adds an empty voxel (evicting and growing as needed); returns its slot.
  std::size_t add(const Key& key);
  void erase(const Key& key);
  /// Erases every voxel for which `drop(slot)` holds.
  template <class Drop>
  void erase_if(Drop drop);
  void evict_least_recent();
  void rehash(std::size_t table_size);
  std::size_t pool_offset(std::uint32_t block) const {
    return static_cast<std::size_t>(block) * static_cast<std::size_t>(config_.max_points_per_voxel);
  }

  VoxelHashMapConfig config_;
  double inv_voxel_size_;
  std::vector<Key> nearby_;            // offsets searched by knn, own voxel first
  std::vector<Slot> table_;            // power-of-two size, at most half full
  int shift_ = 0;                      // 64 - log2(table size), for Fibonacci hashing
  std::vector<Eigen::Vector3f> pool_;  // fixed-size point blocks; float: millimetre-exact
                                       // within kilometres, half the memory
  std::vector<std::uint32_t> free_blocks_;
  std::uint64_t stamp_ = 0;
  std::size_t voxel_count_ = 0, point_count_ = 0;
};

}  // namespace stepaside::lio
