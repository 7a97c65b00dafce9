#include "perception/ever_free_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "perception/neighborhood.hpp"

namespace stepaside::perception {

namespace {

const EverFreeConfig& checked(const EverFreeConfig& c) {
  if (c.counter_to_reset < 1 || c.counter_to_reset > 65535)
    throw std::invalid_argument("ever_free.counter_to_reset must be in [1, 65535]");
  // Both must lie within the horizon of the voxels' frame stamps (Block::prepare_stamps).
  if (c.temporal_buffer < 0 || c.temporal_buffer >= kStampHorizon - 1)
    throw std::invalid_argument("ever_free.temporal_buffer must be in [0, 32766]");
  if (c.burn_in_period < 1 || c.burn_in_period >= kStampHorizon)
    throw std::invalid_argument("ever_free.burn_in_period must be in [1, 32767]");
  if (c.young_occupied_frames < 0) throw std::invalid_argument("ever_free.young_occupied_frames must be >= 0");
  return c;
}

// The 27 blocks around (and including) `b`, nullptr where none is allocated, so that a voxel's
// neighbours are reached by index arithmetic even across block faces.
struct BlockNeighborhood {
  std::array<Block*, 27> blocks{};
  int side = 0, shift = 0;

  BlockNeighborhood(const BlockGrid& grid, const Block& b)
      : side(grid.voxels_per_side()), shift(31 - __builtin_clz(static_cast<unsigned>(side))) {
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          blocks[(x + 1) * 9 + (y + 1) * 3 + (z + 1)] = grid.find(b.index + BlockIndex(x, y, z));
  }
  /// The first frame at which the voxel at local coordinates (x, y, z), each in [-1, side], is
  /// or may be observed and unoccupied for `burn_in` frames, as known after frame `frame`'s
  /// counting: it is long free in `frame` if this is `frame` or earlier. Unobserved space can be
  /// seen at the earliest in the next frame, and is then occupied (first observed) in it.
  std::int32_t free_from(int x, int y, int z, std::int32_t frame, int burn_in) const {
    auto outer = [this](int c) { return c < 0 ? 0 : c >= side ? 2 : 1; };
    const Block* b = blocks[outer(x) * 9 + outer(y) * 3 + outer(z)];
    if (b == nullptr) return frame + 1 + burn_in;
    const int m = side - 1;
    const Voxel& v = b->voxels[(((x & m) << shift | (y & m)) << shift) | (z & m)];
    return v.weight > 0 ? b->frame_of(v.last_occupied) + burn_in : frame + 1 + burn_in;
  }
};

}  // namespace

EverFreeMap::EverFreeMap(TsdfMap& map, const EverFreeConfig& config)
    : map_(map), config_(checked(config)), neighbors_(neighbor_offsets(config.neighbor_connectivity)) {}

VoxelHits EverFreeMap::detect(const PosedCloud& cloud, std::int32_t frame) {
  VoxelHits hits;
  hits.point_voxel.assign(cloud.size(), -1);
  hit_index_.reset(cloud.size() / 2);
  const float min_range = static_cast<float>(map_.config().min_range);
  const float max_range = static_cast<float>(map_.config().max_range);
  const BlockGrid& grid = map_.blocks();
  // Consecutive points of a scan mostly fall in one block: look it up only when it changes.
  BlockIndex cached_index(std::numeric_limits<int>::min(), 0, 0);
  Block* block = nullptr;
  FrameStamp now = kNoStamp;  // `frame` as the current block stores it
  VoxelIndex last_voxel = VoxelIndex::Zero();
  std::int32_t last_index = -1;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float range = (cloud.points[i] - cloud.origins[i]).norm();
    if (!(range >= min_range && range <= max_range)) continue;
    const VoxelIndex vi = map_.index_of(cloud.points[i]);
    const BlockIndex b = grid.block_of(vi);
    if (b != cached_index) {
      block = grid.find(b);
      cached_index = b;
      if (block != nullptr) {
        block->prepare_stamps(frame);
        now = block->stamp(frame);
      }
    }
    if (block == nullptr) continue;  // space never reached by a ray cannot be known free
    // Neighbouring points of a scan line often share a voxel: then no lookup at all.
    if (!hits.voxels.empty() && vi == last_voxel) {
      hits.point_voxel[i] = last_index;
      continue;
    }
    Voxel* v = &block->voxels[grid.local_index(vi)];
    const auto [index, inserted] =
        hit_index_.try_emplace(pack_key(vi), static_cast<std::int32_t>(hits.voxels.size()));
    if (inserted) {
      hits.voxels.push_back(vi);
      hits.ever_free.push_back(v->ever_free ? 1 : 0);
      // The run of occupied frames goes on only from an occupancy within the temporal buffer
      // (count_occupancy); a voxel free before this frame is not young but maybe ever-free.
      const bool occupied = v->last_occupied != kNoStamp && v->last_occupied + config_.temporal_buffer >= now &&
                            v->occ_counter > 0;
      hits.young.push_back(occupied && v->occ_counter < config_.young_occupied_frames ? 1 : 0);
      v->last_hit = now;
    }
    hits.point_voxel[i] = index;
    last_voxel = vi;
    last_index = index;
  }
  return hits;
}

void EverFreeMap::update(const std::vector<Block*>& blocks, std::int32_t frame) {
  to_unfree_.clear();
  for (Block* b : blocks) count_occupancy(*b, frame);
  for (const VoxelIndex& v : to_unfree_) unfree_with_neighbors(v);
  for (Block* b : blocks) make_ever_free(*b, frame);
}

// Also finds whether the block has a voxel that make_ever_free could flag this frame, so that
// blocks without one (all new space during its burn-in, all ever-free, all occupied) skip that
// second pass. Only this pass changes last_occupied and weight, and only unfreeing clears flags
// in between (unfree_with_neighbors marks the blocks it changes), so the answer holds.
void EverFreeMap::count_occupancy(Block& block, std::int32_t frame) {
  const float threshold = static_cast<float>(config_.occupancy_threshold);
  block.prepare_stamps(frame);
  // Stamps are compared as they are stored: every last_occupied is set (not kNoStamp) by the
  // time it is compared, and the frames below lie within 16 bits of the base.
  const FrameStamp now = block.stamp(frame);
  const int free_since = now - config_.burn_in_period;
  const int recent = now - config_.temporal_buffer;
  const int n = static_cast<int>(block.voxels.size());
  bool candidates = false;
  for (int i = 0; i < n; ++i) {
    Voxel& v = block.voxels[i];
    if (v.weight == 0) continue;
    // Burn-in counts from a voxel's first observation: space seen for the first time is not yet
    // known to be free (Dynablox starts every voxel as if free since frame 0, which would let
    // newly seen space skip the burn-in).
    if (v.last_occupied == kNoStamp) v.last_occupied = now;
    if (!(v.tsdf < threshold || v.last_hit == now)) {
      candidates = candidates || (!v.ever_free && v.last_occupied <= free_since);
      continue;
    }
    v.occ_counter = v.last_occupied >= recent
                        ? static_cast<std::uint16_t>(std::min<int>(v.occ_counter + 1, config_.counter_to_reset))
                        : std::uint16_t{1};
    v.last_occupied = now;
    if (v.ever_free && v.occ_counter >= config_.counter_to_reset)
      to_unfree_.push_back(map_.blocks().voxel_of(block.index, i));
  }
  block.has_ever_free_candidates = candidates;
}

void EverFreeMap::unfree_with_neighbors(const VoxelIndex& v) {
  const BlockGrid& grid = map_.blocks();
  auto unfree = [&grid](const VoxelIndex& u) {
    if (Block* b = grid.find(grid.block_of(u))) {
      b->voxels[grid.local_index(u)].ever_free = false;
      b->has_ever_free_candidates = true;  // it may become ever-free again
      b->ever_free_recheck_frame = kNeverFrame;
    }
  };
  unfree(v);
  for (const VoxelIndex& d : neighbors_) unfree(v + d);
}

// A voxel can become ever-free only once its own and every neighbour's last occupancy is
// burn_in frames old, at a frame known now (free_from). The block remembers the earliest such
// frame among its voxels that fail, and is skipped until then: most fail on a neighbour that
// stays occupied or unseen (the floor below, a wall, the edge of the seen space), and were
// tested again every frame. Later frames' counting can only move a free_from later (a new
// occupancy, a first observation), so the bound holds; un-freeing makes voxels that were
// skipped as ever-free candidates again, and resets it.
void EverFreeMap::make_ever_free(Block& block, std::int32_t frame) {
  if (!block.has_ever_free_candidates || frame < block.ever_free_recheck_frame) return;
  const BlockNeighborhood around(map_.blocks(), block);
  const int side = around.side, burn_in = config_.burn_in_period;
  std::int32_t recheck = std::numeric_limits<std::int32_t>::max();
  int i = 0;
  for (int x = 0; x < side; ++x)
    for (int y = 0; y < side; ++y)
      for (int z = 0; z < side; ++z, ++i) {
        Voxel& v = block.voxels[i];
        if (v.ever_free) continue;
        std::int32_t from = around.free_from(x, y, z, frame, burn_in);
        for (auto d = neighbors_.begin(); from <= frame && d != neighbors_.end(); ++d)
          from = around.free_from(x + d->x(), y + d->y(), z + d->z(), frame, burn_in);
        if (from <= frame) v.ever_free = true;
        else recheck = std::min(recheck, from);  // an unknown or recently occupied voxel vetoes
      }
  block.ever_free_recheck_frame = recheck;
}

}  // namespace stepaside::perception
