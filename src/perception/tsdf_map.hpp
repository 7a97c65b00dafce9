#pragma once
// The TSDF map of the paper's equations 1-2, integrated by casting each point's ray through the
// voxel grid. Ray casting (not projection into a range image) makes no assumption about the
// sensor's pattern, so the MID360's non-repetitive, asymmetric (-7..+52 deg) field of view needs
// nothing special, and every point may come from its own sensor origin.

#include <cstdint>
#include <vector>

#include "perception/block_grid.hpp"
#include "perception/posed_cloud.hpp"
#include "perception/voxel.hpp"
#include "perception/voxel_key_map.hpp"

namespace stepaside::perception {

struct TsdfConfig {
  double voxel_size = 0.2;         ///< m (Dynablox's tsdf_voxel_size)
  double truncation = 0.4;         ///< m, tau of equation 1 (Dynablox: 2 voxels)
  int voxels_per_side = 8;         ///< block edge in voxels, a power of two
  double min_range = 0.5;          ///< m, closer points (the robot itself) are ignored
  double max_range = 20.0;         ///< m, farther points only carve free space up to here
  double max_weight = 1000.0;      ///< cap on a voxel's weight (Dynablox's max_weight), <= 65535
  int max_ray_collisions = 2;      ///< see visit()
  double keep_radius = 25.0;       ///< m, blocks farther from the sensor are dropped
  int end_subsampling = 1;         ///< see visit()

  template <class V>
  void visit(V& v) {
    v("voxel_size", voxel_size, "voxel edge, m (0.1 to 0.4)");
    v("truncation", truncation, "truncation distance tau of equation 1, m");
    v("voxels_per_side", voxels_per_side, "voxels per block edge, a power of two");
    v("min_range", min_range, "points closer to the sensor are ignored, m");
    v("max_range", max_range,
      "points within it are integrated as surfaces; farther ones carve free space up to it, m");
    v("max_weight", max_weight,
      "cap on a voxel's accumulated weight (each observation weighs 1), at most 65535");
    v("max_ray_collisions", max_ray_collisions,
      "a ray walking back to the sensor stops after this many consecutive voxels already carved "
      "free in the same frame (rays converge near the sensor; each voxel is carved once a frame)");
    v("keep_radius", keep_radius, "blocks farther than this from the sensor are dropped, m");
    v("end_subsampling", end_subsampling,
      "a ray is cast only if no earlier ray of the frame ended in the same cell of "
      "voxel_size / end_subsampling (Voxblox's start_voxel_subsampling_factor): the rays it "
      "drops would update the same voxels; 0 casts every ray");
  }
};

class TsdfMap {
 public:
  /// Throws std::invalid_argument for an inconsistent config.
  explicit TsdfMap(const TsdfConfig& config = {});

  const TsdfConfig& config() const { return config_; }
  float voxel_size() const { return voxel_size_; }
  VoxelIndex index_of(const Eigen::Vector3f& p) const { return voxel_index_of(p, inv_voxel_size_); }
  /// nullptr where no block is allocated.
  const Voxel* voxel(const VoxelIndex& v) const { return blocks_.find_voxel(v); }
  Voxel* voxel(const VoxelIndex& v) { return blocks_.find_voxel(v); }

  BlockGrid& blocks() { return blocks_; }
  const BlockGrid& blocks() const { return blocks_; }
  /// Blocks a ray of the last integrate() passed through (valid until the next integrate()).
  const std::vector<Block*>& touched_blocks() const { return touched_; }

  /// Integrates one frame; `frame` numbers must increase from call to call. Blocks beyond the
  /// keep radius of the frame's last sensor origin are dropped first.
  void integrate(const PosedCloud& cloud, std::int32_t frame);

  /// Rays of the last integrate() that were cast, and those dropped by end_subsampling.
  std::size_t rays_cast() const { return rays_cast_; }
  std::size_t rays_subsampled() const { return rays_subsampled_; }

 private:
  void cast_ray(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float range,
                bool surface, std::int32_t frame);
  Block& block_for(const BlockIndex& b, std::int32_t frame);
  void update(Voxel& v, float sdf, FrameStamp now) const;

  TsdfConfig config_;
  float voxel_size_, inv_voxel_size_, truncation_, max_weight_;
  std::uint16_t count_cap_;  ///< ceil(max_weight): where a voxel's observation count stops
  BlockGrid blocks_;
  std::vector<Block*> touched_;
  VoxelKeyMap surface_ends_, clear_ends_;  ///< end cells of this frame's rays, by kind
  std::size_t rays_cast_ = 0, rays_subsampled_ = 0;
};

}  // namespace stepaside::perception
