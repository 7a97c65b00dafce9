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
