#pragma once
// The incremental map of the LiDAR odometry: an iVox-like voxel hash map (the grid map of
// Point-LIO's current master, after Faster-LIO's iVox).
//
// Space is cut into cubic voxels; a hash table maps a voxel's integer coordinates to the few map
// points inside it. Insertion downsamples (a point closer than `min_point_spacing` to one already
// in its voxel is dropped, and a full voxel takes no more), so a static surface seen again and
// again does not grow the map. Nearest neighbours are searched in the query's voxel and its
// nearby voxels only (`nearby_type`, Point-LIO's ivox_nearby_type), which is exact within about
// one voxel and approximate beyond: enough for 5-point plane fitting. Memory is bounded twice:
// at most `max_voxels` voxels (the least recently updated is dropped first, as iVox's LRU does)
// and `remove_far` drops the voxels beyond a radius of the robot.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <list>
#include <unordered_map>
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
      "most voxels kept; the least recently updated goes first (bounds memory to max_voxels * "
      "max_points_per_voxel points)");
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

  std::size_t voxel_count() const { return index_.size(); }
  std::size_t point_count() const { return point_count_; }
  bool empty() const { return point_count_ == 0; }
  /// Every map point (for saving, drawing and tests; O(map size)).
  std::vector<Eigen::Vector3d> points() const;
  const VoxelHashMapConfig& config() const { return config_; }

 private:
  using Key = Eigen::Vector3i;
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  struct Voxel {
    Key key;
    std::vector<Eigen::Vector3f> points;  // float: millimetre-exact within kilometres, half the memory
  };

  Key key_of(const Eigen::Vector3d& p) const;

  VoxelHashMapConfig config_;
  double inv_voxel_size_;
  std::vector<Key> nearby_;    // offsets searched by knn, own voxel first
  std::list<Voxel> voxels_;    // most recently updated first
  std::unordered_map<Key, std::list<Voxel>::iterator, KeyHash> index_;
  std::size_t point_count_ = 0;
};

}  // namespace stepaside::lio
