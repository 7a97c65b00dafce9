#pragma once
// Dynablox's free-space test. A voxel that has been observed and unoccupied for a burn-in period,
// with every neighbour observed and unoccupied as well, becomes "ever-free": high-confidence
// free space. A point that later falls into an ever-free voxel can only be there because
// something moved in. Space that stays occupied for long (a parked object, a person who has
// stopped for good) loses the flag, with its neighbours. The rules live in the TSDF's voxels.
//
// Order within a frame k: detect(k) reads the flags left by frames < k; update(k) then applies
// frame k's evidence (its points and its integrated TSDF), so frame k is never judged against
// itself.

#include <cstdint>
#include <vector>

#include "perception/posed_cloud.hpp"
#include "perception/tsdf_map.hpp"
#include "perception/voxel_key_map.hpp"

namespace stepaside::perception {

/// Defaults are those of Dynablox's shipped YAML (dynablox_ros/config/motion_detector/
/// default.yaml), not of its C++ headers: the YAML is what the authors ran and evaluated.
/// Frames are LiDAR frames (0.1 s at the MID360's 10 Hz).
struct EverFreeConfig {
  double occupancy_threshold = 0.3;  ///< m (1.5 voxels)
  int counter_to_reset = 150;        ///< frames (header: 50)
  int temporal_buffer = 2;           ///< frames
  int burn_in_period = 5;            ///< frames
  int neighbor_connectivity = 26;    ///< 6, 18 or 26 (header: 18)
  int young_occupied_frames = 10;    ///< frames, see visit()

  template <class V>
  void visit(V& v) {
    v("occupancy_threshold", occupancy_threshold,
      "a voxel is occupied in a frame if its TSDF is below this or a point fell in it, m");
    v("counter_to_reset", counter_to_reset,
      "consecutive occupied frames after which an ever-free voxel and its neighbours lose the "
      "flag (Dynablox YAML 150 = 15 s at 10 Hz; header 50)");
    v("temporal_buffer", temporal_buffer,
      "occupied frames up to this many frames apart still count as consecutive; a voxel's "
      "dynamic mark lasts as long");
    v("burn_in_period", burn_in_period,
      "frames a voxel and all its neighbours must be observed and unoccupied to become ever-free");
    v("young_occupied_frames", young_occupied_frames,
      "a hit voxel occupied for fewer than this many consecutive frames before this one is "
      "young: the clustering grows from the ever-free voxels up and down through it (0: no "
      "voxel is young). A voxel is seen free only by a ray returning from behind it; against "
      "an open background (nothing within the MID360's 40 m) only a person's legs, in front of "
      "the floor, fall in ever-free space, and their body is space first seen when it arrived, "
      "occupied for the few frames it takes to walk through (Clusterer): 4 at 1.3 m/s through a "
      "0.2 m voxel and a 0.3 m deep body, 10 at 0.5 m/s. A surface seen for a second is no "
      "longer young");
    v("neighbor_connectivity", neighbor_connectivity,
      "neighbourhood of the ever-free test and of un-freeing: 6, 18 or 26 (Dynablox YAML 26; "
      "header 18)");
  }
};

/// The voxels the points of one frame fell in, with the ever-free flag each had at detection.
struct VoxelHits {
  std::vector<VoxelIndex> voxels;         ///< each voxel once
  std::vector<std::uint8_t> ever_free;    ///< per voxel: 1 if ever-free before this frame
  /// Per voxel: 1 if its occupancy is young (EverFreeConfig::young_occupied_frames): the
  /// clustering grows up and down through it as through ever-free space.
  std::vector<std::uint8_t> young;
  std::vector<std::int32_t> point_voxel;  ///< per cloud point: index into voxels, -1 if ignored
};

class EverFreeMap {
 public:
  /// Works on `map`'s voxels; the map must outlive this object.
  EverFreeMap(TsdfMap& map, const EverFreeConfig& config = {});

  const EverFreeConfig& config() const { return config_; }

  /// Detection of frame `frame`: marks the voxel every point within the map's range gate
  /// falls in as hit, and reports whether it is ever-free (so the point is dynamic). Points in
  /// space never observed are ignored.
  VoxelHits detect(const PosedCloud& cloud, std::int32_t frame);

  /// Applies frame `frame`'s occupancy to the voxels of `blocks` (those its integration
  /// touched): counters, un-freeing, then becoming ever-free.
  void update(const std::vector<Block*>& blocks, std::int32_t frame);

 private:
  void count_occupancy(Block& block, std::int32_t frame);
  void make_ever_free(Block& block, std::int32_t frame);
  void unfree_with_neighbors(const VoxelIndex& v);

  TsdfMap& map_;
  EverFreeConfig config_;
  std::vector<VoxelIndex> neighbors_;
  VoxelKeyMap hit_index_;
  std::vector<VoxelIndex> to_unfree_;
};

}  // namespace stepaside::perception
