#include "perception/block_grid.hpp"

#include <cmath>
#include <stdexcept>

namespace stepaside::perception {

namespace {

int log2_exact(int n) {
  int bits = 0;
  while ((1 << bits) < n) ++bits;
  return bits;
}

}  // namespace

// Moves the base to kStampHorizon frames before `frame`: stamps of the last kStampHorizon
// frames keep their frame, older ones become the oldest the new base can hold, which no rule
// tells apart from their true frame (both more than the burn-in and the temporal buffer ago,
// neither "never" nor the current frame).
void Block::rebase(std::int32_t frame) {
  const std::int32_t base = frame - kStampHorizon;
  auto moved = [this, base](FrameStamp s) -> FrameStamp {
    if (s == kNoStamp) return kNoStamp;
    const std::int32_t f = frame_of(s);
    return f > base ? static_cast<FrameStamp>(f - base) : FrameStamp{1};
  };
  for (Voxel& v : voxels) {
    v.last_update = moved(v.last_update);
    v.last_occupied = moved(v.last_occupied);
    v.last_hit = moved(v.last_hit);
  }
  stamp_base = base;
}

BlockGrid::BlockGrid(int voxels_per_side, double keep_radius_blocks) {
  if (voxels_per_side < 1 || (voxels_per_side & (voxels_per_side - 1)) != 0)
    throw std::invalid_argument("voxels_per_side must be a power of two");
  if (!(keep_radius_blocks > 0.0)) throw std::invalid_argument("keep radius must be positive");
  shift_ = log2_exact(voxels_per_side);
  // Blocks within the radius span at most 2 * radius + 1 block indices per axis (+1 for the
  // block the centre is in); a grid at least that wide never aliases two of them.
  slots_per_axis_ = static_cast<int>(std::ceil(2.0 * keep_radius_blocks)) + 2;
  const auto n = static_cast<std::size_t>(slots_per_axis_);
  slots_.resize(n * n * n);
}

Block& BlockGrid::get_or_allocate(const BlockIndex& b) {
  std::unique_ptr<Block>& s = slots_[slot(b)];
  if (s && s->index == b) return *s;
  if (!s) {
    if (spare_.empty()) {
      s = std::make_unique<Block>();
    } else {
      s = std::move(spare_.back());
      spare_.pop_back();
    }
    ++count_;
  }
  // Every field back to a fresh Block's; assign() keeps a reused array's memory.
  s->index = b;
  s->touched_frame = kNeverFrame;
  s->has_ever_free_candidates = false;
  s->ever_free_recheck_frame = kNeverFrame;
  s->stamp_base = kNeverFrame;
  s->voxels.assign(std::size_t{1} << (3 * shift_), Voxel{});
  return *s;
}

void BlockGrid::drop_beyond(const Eigen::Vector3f& centre, float radius, float block_size) {
  const float r2 = radius * radius;
  for (auto& s : slots_) {
    if (!s) continue;
    const Eigen::Vector3f c = (s->index.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * block_size;
    if ((c - centre).squaredNorm() > r2) {
      spare_.push_back(std::move(s));
      --count_;
    }
  }
}

}  // namespace stepaside::perception
