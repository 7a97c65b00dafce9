#pragma once
// The voxel and its integer address. A voxel index is floor(world / voxel_size) per axis; voxels
// are stored in cubic blocks of 2^k voxels a side, so the block of a voxel is an arithmetic
// right shift of its index (floor division, also for negative indices) and its place in the
// block the low bits.

#include <Eigen/Core>
#include <cstdint>
#include <limits>

namespace stepaside::perception {

using VoxelIndex = Eigen::Vector3i;
using BlockIndex = Eigen::Vector3i;

/// A frame number that no real frame has: "never" in the per-voxel frame fields.
inline constexpr std::int32_t kNeverFrame = std::numeric_limits<std::int32_t>::min() / 2;

/// A frame number as a voxel stores it: 16 bits relative to its block's `stamp_base`, 0 for
/// never (Block::stamp, Block::frame_of). Full int32 frames made a Voxel 24 bytes; the ray
/// walk's time is cache misses on first touching voxels, so a 16-byte voxel is a denser map.
using FrameStamp = std::uint16_t;
inline constexpr FrameStamp kNoStamp = 0;

/// One voxel of the map: the TSDF (equations 1-2) and the free-space history of EverFreeMap.
struct Voxel {
  float tsdf = 0.f;  ///< truncated signed distance, m, in [-truncation, truncation]
  /// Observations (each weighs 1) counted up to ceil(max_weight); 0 = never observed.
  /// Equation 2's weight is min(weight, max_weight).
  std::uint16_t weight = 0;
  FrameStamp last_update = kNoStamp;    ///< last frame whose integration changed this voxel
  FrameStamp last_occupied = kNoStamp;  ///< last frame it was occupied (or first observed)
  FrameStamp last_hit = kNoStamp;       ///< last frame a point fell in it
  std::uint16_t occ_counter = 0;        ///< consecutive occupied frames (temporal buffer)
  bool ever_free = false;               ///< free long enough that a point here means motion
};
static_assert(sizeof(Voxel) == 16);

/// static_cast<int>(std::floor(x)) for finite x within int range, exactly: truncation, one
/// down for a negative non-integer. The build targets baseline x86-64, without SSE4.1's
/// roundss, where std::floor is a dozen instructions; detection and integration take three
/// per point (124k a KITTI scan).
inline int floor_to_int(float x) {
  const int t = static_cast<int>(x);
  return t - (x < static_cast<float>(t) ? 1 : 0);
}

inline VoxelIndex voxel_index_of(const Eigen::Vector3f& p, float inv_voxel_size) {
  return {floor_to_int(p.x() * inv_voxel_size), floor_to_int(p.y() * inv_voxel_size),
          floor_to_int(p.z() * inv_voxel_size)};
}

inline Eigen::Vector3f voxel_center(const VoxelIndex& v, float voxel_size) {
  return (v.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * voxel_size;
}

/// Packs a voxel index (each coordinate within +-2^20) into one 64-bit key.
inline std::uint64_t pack_key(const VoxelIndex& v) {
  constexpr std::uint64_t kMask = (1ULL << 21) - 1;
  return ((static_cast<std::uint64_t>(v.x()) & kMask) << 42) |
         ((static_cast<std::uint64_t>(v.y()) & kMask) << 21) |
         (static_cast<std::uint64_t>(v.z()) & kMask);
}

}  // namespace stepaside::perception
