#include "perception/tsdf_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::perception {

namespace {

const TsdfConfig& checked(const TsdfConfig& c) {
  if (!(c.voxel_size >= 0.05 && c.voxel_size <= 1.0))
    throw std::invalid_argument("tsdf.voxel_size must be in [0.05, 1] m");
  if (!(c.truncation >= c.voxel_size)) throw std::invalid_argument("tsdf.truncation must be >= voxel_size");
  if (!(c.min_range >= 0.0 && c.max_range > c.min_range))
    throw std::invalid_argument("tsdf: need 0 <= min_range < max_range");
  // A voxel counts its observations in 16 bits.
  if (!(c.max_weight >= 1.0 && c.max_weight <= 65535.0))
    throw std::invalid_argument("tsdf.max_weight must be in [1, 65535]");
  if (c.max_ray_collisions < 1) throw std::invalid_argument("tsdf.max_ray_collisions must be >= 1");
  if (c.end_subsampling < 0 || c.end_subsampling > 16)
    throw std::invalid_argument("tsdf.end_subsampling must be in [0, 16]");
  // A ray's voxels (up to max_range + truncation away) must never be dropped or aliased.
  if (!(c.keep_radius > c.max_range + c.truncation + 2.0 * c.voxel_size * c.voxels_per_side))
    throw std::invalid_argument("tsdf.keep_radius must exceed max_range + truncation + 2 blocks");
  return c;
}

// One axis of the ray walk (Amanatides & Woo), in voxel units along the walk, which goes from
// the walk's start toward the sensor (direction -dir): the voxel coordinate and its step, the
// distance to the next boundary of this axis and between two of them, and what a step adds to
// the distance along the ray of the voxel centre's foot.
struct WalkAxis {
  int idx = 0, step = 0;
  float t_max = std::numeric_limits<float>::infinity(), t_delta = std::numeric_limits<float>::infinity();
  float along_step = 0.f;
};

WalkAxis walk_axis(float start, float dir, float voxel_size) {
  WalkAxis a;
  a.idx = static_cast<int>(std::floor(start));
  const float w = -dir;
  if (w > 0.f) {
    a.step = 1;
    a.t_delta = 1.f / w;
    a.t_max = (static_cast<float>(a.idx + 1) - start) / w;
  } else if (w < 0.f) {
    a.step = -1;
    a.t_delta = -1.f / w;
    a.t_max = (static_cast<float>(a.idx) - start) / w;
  }
  a.along_step = static_cast<float>(a.step) * voxel_size * dir;
  return a;
}

}  // namespace

TsdfMap::TsdfMap(const TsdfConfig& config)
    : config_(checked(config)),
      voxel_size_(static_cast<float>(config.voxel_size)),
      inv_voxel_size_(1.f / voxel_size_),
      truncation_(static_cast<float>(config.truncation)),
      max_weight_(static_cast<float>(config.max_weight)),
      count_cap_(static_cast<std::uint16_t>(std::ceil(config.max_weight))),
      blocks_(config.voxels_per_side, config.keep_radius / (config.voxel_size * config.voxels_per_side)) {}

void TsdfMap::integrate(const PosedCloud& cloud, std::int32_t frame) {
  touched_.clear();
  rays_cast_ = rays_subsampled_ = 0;
  if (cloud.size() == 0) return;
  const float block_size = voxel_size_ * static_cast<float>(blocks_.voxels_per_side());
  blocks_.drop_beyond(cloud.origins.back(), static_cast<float>(config_.keep_radius), block_size);

  const float min_range = static_cast<float>(config_.min_range);
  const float max_range = static_cast<float>(config_.max_range);
  const bool subsample = config_.end_subsampling > 0;
  const float inv_cell = inv_voxel_size_ * static_cast<float>(config_.end_subsampling);
  if (subsample) {
    surface_ends_.reset(cloud.size() / 4);
    clear_ends_.reset(cloud.size() / 16);
  }
  // The end cell of the previous ray of each kind (clear, surface): consecutive points of a scan
  // line mostly end in one cell, and a repeat is known to be in the map without looking it up.
  constexpr std::uint64_t kNoKey = ~0ULL;  // pack_key never sets the top bit
  std::uint64_t last_cell[2] = {kNoKey, kNoKey};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f d = cloud.points[i] - cloud.origins[i];
    const float range = d.norm();
    if (!std::isfinite(range) || range < min_range) continue;
    // Beyond max_range the return is not trusted as a surface, but the space in front of it
    // is still seen to be free (Dynablox's allow_clear).
    const bool surface = range <= max_range;
    const Eigen::Vector3f dir = d / range;
    const float length = surface ? range : max_range;
    if (subsample) {
      // Cells are whole fractions of a voxel, so rays ending in one cell end in one voxel and
      // walk back through the same voxels up to a cell's width apart.
      const Eigen::Vector3f end = cloud.origins[i] + length * dir;
      const std::uint64_t cell = pack_key(voxel_index_of(end, inv_cell));
      std::uint64_t& last = last_cell[surface ? 1 : 0];
      const bool repeat = cell == last;
      last = cell;
      if (repeat || !(surface ? surface_ends_ : clear_ends_).try_emplace(cell, 0).second) {
        ++rays_subsampled_;
        continue;
      }
    }
    ++rays_cast_;
    cast_ray(cloud.origins[i], dir, length, surface, frame);
  }
}

Block& TsdfMap::block_for(const BlockIndex& b, std::int32_t frame) {
  Block* found = blocks_.find(b);
  Block& block = found != nullptr ? *found : blocks_.get_or_allocate(b);
  if (block.touched_frame != frame) {
    block.touched_frame = frame;
    block.prepare_stamps(frame);
    touched_.push_back(&block);
  }
  return block;
}

// Walks the ray backwards, from tau behind the surface to the sensor, one voxel at a time
// (Amanatides & Woo integer stepping). Starting at the surface end keeps the truncation band
// of every point exact, and lets a ray stop once it runs into space another ray of the same
// frame already carved: near the sensor all rays converge, and carving those voxels once per
// frame instead of once per ray is where most of the time would otherwise go.
void TsdfMap::cast_ray(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float range,
                       bool surface, std::int32_t frame) {
  const float tau = truncation_;
  const float length = surface ? range + tau : range;  // m from the origin to the walk's start
  const Eigen::Vector3f start = (origin + length * dir) * inv_voxel_size_;  // voxel units
  const float length_vox = length * inv_voxel_size_;

  const float voxel = voxel_size_;
  WalkAxis x = walk_axis(start.x(), dir.x(), voxel), y = walk_axis(start.y(), dir.y(), voxel),
           z = walk_axis(start.z(), dir.z(), voxel);

  const int shift = 31 - __builtin_clz(static_cast<unsigned>(blocks_.voxels_per_side()));
  BlockIndex cached_index(std::numeric_limits<int>::min(), 0, 0);
  Block* block = nullptr;
  FrameStamp now = kNoStamp;  // `frame` as the current block stores it
  int collisions = 0;
  // Distance along the ray of the current voxel's centre's foot, kept up to date as the walk
  // steps (one add per step instead of a dot product).
  const float half = 0.5f * voxel_size_;
  float along = (static_cast<float>(x.idx) * voxel + half - origin.x()) * dir.x() +
                (static_cast<float>(y.idx) * voxel + half - origin.y()) * dir.y() +
                (static_cast<float>(z.idx) * voxel + half - origin.z()) * dir.z();
  // One step across the boundary of axis `a`, or false if the next voxel lies beyond the sensor.
  auto advance = [&along, length_vox](WalkAxis& a) {
    if (a.t_max > length_vox) return false;
    a.idx += a.step;
    a.t_max += a.t_delta;
    along += a.along_step;
    return true;
  };
  while (true) {
    const BlockIndex b(x.idx >> shift, y.idx >> shift, z.idx >> shift);
    if (b != cached_index) {
      block = &block_for(b, frame);
      now = block->stamp(frame);
      cached_index = b;
    }
    Voxel& v = block->voxels[blocks_.local_index(VoxelIndex(x.idx, y.idx, z.idx))];

    // Projective signed distance: from the voxel centre's foot on the ray to the surface point.
    const float sdf = surface ? range - along : tau;
    if (sdf >= tau) {
      if (v.last_update == now) {
        if (++collisions >= config_.max_ray_collisions) return;
      } else {
        collisions = 0;
        update(v, tau, now);
      }
    } else if (sdf >= -tau) {
      update(v, sdf, now);  // within the band: equation 1 leaves the distance as it is
    }  // else: more than tau behind the surface, unknown

    // The nearest boundary (ties to z, then y). Each axis a named variable, not an array
    // indexed by the chosen axis: that kept the walk's state in memory, every step waiting on
    // reloading what the previous one stored.
    const bool more = x.t_max < y.t_max ? (x.t_max < z.t_max ? advance(x) : advance(z))
                                        : (y.t_max < z.t_max ? advance(y) : advance(z));
    if (!more) return;
  }
}

// Equation 2 with unit observation weight (Dynablox's use_const_weight), the weight capped so
// that a long-static voxel can still follow a change. The voxel counts observations up to
// ceil(max_weight); capped at max_weight that is the weight a float sum of ones would have.
void TsdfMap::update(Voxel& v, float sdf, FrameStamp now) const {
  const float weight = std::min(static_cast<float>(v.weight), max_weight_);
  v.tsdf = (v.tsdf * weight + sdf) / (weight + 1.f);
  if (v.weight < count_cap_) ++v.weight;
  v.last_update = now;
}

}  // namespace stepaside::perception
