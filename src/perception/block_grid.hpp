#pragma once
// Voxel storage: cubic blocks of voxels, allocated where rays pass, held in a robot-centred
// rolling (toroidal) grid of block slots. A block's slot is its index modulo the grid size, so
// finding a block is index arithmetic and one comparison (no hashing on the ray-casting hot
// path), and two blocks can only share a slot if they are a whole grid apart. The grid is sized
// so that every block within the keep radius of the robot has a slot of its own; blocks beyond
// that radius are dropped, which bounds memory around the robot. Dropped blocks are kept on a
// free list and handed out again, reset, as new blocks: a moving robot drops and allocates a
// strip of blocks every frame, and reusing their voxel arrays spares the allocator and the page
// faults of first touching fresh memory.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "perception/voxel.hpp"

namespace stepaside::perception {

/// Frames further back than this are all alike to every rule that reads a voxel's stamps
/// (EverFreeConfig's burn-in and temporal buffer are shorter), so a rebase may clamp them.
inline constexpr std::int32_t kStampHorizon = 1 << 15;

struct Block {
  BlockIndex index = BlockIndex::Zero();
  std::int32_t touched_frame = kNeverFrame;  ///< last frame in which a voxel of it changed
  /// Kept by EverFreeMap::update: whether a voxel of this block is observed, not ever-free and
  /// unoccupied for the burn-in period, i.e. may become ever-free in the current frame.
  bool has_ever_free_candidates = false;
  /// Kept by EverFreeMap::update: no voxel of this block can become ever-free before this frame
  /// (a lower bound), unless un-freeing clears a flag in it, which resets it.
  std::int32_t ever_free_recheck_frame = kNeverFrame;
  /// Its voxels' stamps count frames from here. After prepare_stamps(frame) it lies at least
  /// kStampHorizon frames before `frame`, and stays put until a frame 65535 past it.
  std::int32_t stamp_base = kNeverFrame;
  std::vector<Voxel> voxels;                 ///< voxels_per_side^3, x-major

  /// Must precede writing stamps of `frame` (frames never decrease): rebases when `frame` is
  /// out of 16-bit reach. A block may sit untouched for any number of frames (the robot stands
  /// still, the space is occluded); its stamps stay exact since they never wrap, only rebase.
  void prepare_stamps(std::int32_t frame) {
    if (static_cast<std::int64_t>(frame) - stamp_base > 0xFFFF) rebase(frame);
  }
  FrameStamp stamp(std::int32_t frame) const { return static_cast<FrameStamp>(frame - stamp_base); }
  std::int32_t frame_of(FrameStamp s) const { return s == kNoStamp ? kNeverFrame : stamp_base + s; }

 private:
  void rebase(std::int32_t frame);
};

class BlockGrid {
 public:
  /// `voxels_per_side` must be a power of two; the grid holds enough slots per axis to give
  /// every block within `keep_radius_blocks` (in block edge lengths) of any centre its own slot.
  BlockGrid(int voxels_per_side, double keep_radius_blocks);

  int voxels_per_side() const { return 1 << shift_; }
  int slots_per_axis() const { return slots_per_axis_; }
  std::size_t block_count() const { return count_; }
  /// Dropped blocks waiting on the free list to be reused.
  std::size_t spare_count() const { return spare_.size(); }

  BlockIndex block_of(const VoxelIndex& v) const {
    return {v.x() >> shift_, v.y() >> shift_, v.z() >> shift_};
  }
  /// Position of voxel `v` within its block's voxel array.
  int local_index(const VoxelIndex& v) const {
    const int m = (1 << shift_) - 1;
    return (((v.x() & m) << shift_ | (v.y() & m)) << shift_) | (v.z() & m);
  }
  /// The voxel index of entry `local` of block `b`.
  VoxelIndex voxel_of(const BlockIndex& b, int local) const {
    const int m = (1 << shift_) - 1;
    return {(b.x() << shift_) | (local >> (2 * shift_)), (b.y() << shift_) | ((local >> shift_) & m),
            (b.z() << shift_) | (local & m)};
  }

  Block* find(const BlockIndex& b) const {
    Block* block = slots_[slot(b)].get();
    return block != nullptr && block->index == b ? block : nullptr;
  }
  Voxel* find_voxel(const VoxelIndex& v) const {
    Block* block = find(block_of(v));
    return block != nullptr ? &block->voxels[local_index(v)] : nullptr;
  }
  /// The block, allocated (all voxels unobserved, as a Block{} with Voxel{}s) if absent, from
  /// the free list when it holds one; a block a whole grid away that held the slot is dropped.
  Block& get_or_allocate(const BlockIndex& b);

  /// Drops every block whose centre is farther than `radius` from `centre` (both in metres)
  /// onto the free list, so memory stays that of the most blocks ever held at once.
  void drop_beyond(const Eigen::Vector3f& centre, float radius, float block_size);

  template <class F>
  void for_each_block(F&& f) const {
    for (const auto& s : slots_)
      if (s) f(*s);
  }

 private:
  std::size_t wrap(int i) const {
    const int r = i % slots_per_axis_;
    return static_cast<std::size_t>(r < 0 ? r + slots_per_axis_ : r);
  }
  std::size_t slot(const BlockIndex& b) const {
    const std::size_t n = static_cast<std::size_t>(slots_per_axis_);
    return (wrap(b.x()) * n + wrap(b.y())) * n + wrap(b.z());
  }

  int shift_ = 3;            ///< log2(voxels_per_side)
  int slots_per_axis_ = 34;  ///< the toroidal grid is this many blocks wide on every axis
  std::vector<std::unique_ptr<Block>> slots_;
  std::vector<std::unique_ptr<Block>> spare_;  ///< the free list of dropped blocks
  std::size_t count_ = 0;
};

}  // namespace stepaside::perception
