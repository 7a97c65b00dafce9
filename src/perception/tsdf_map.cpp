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

  int idx[3], step[3];
  float t_max[3], t_delta[3];  // voxel units along the walk (direction -dir)
  for (int a = 0; a < 3; ++a) {
    idx[a] = static_cast<int>(std::floor(start[a]));
    const float w = -dir[a];
    if (w > 0.f) {
      step[a] = 1;
      t_delta[a] = 1.f / w;
      t_max[a] = (static_cast<float>(idx[a] + 1) - start[a]) / w;
    } else if (w < 0.f) {
      step[a] = -1;
      t_delta[a] = -1.f / w;
      t_max[a] = (static_cast<float>(idx[a]) - start[a]) / w;
    } else {
      step[a] = 0;
      t_delta[a] = t_max[a] = std::numeric_limits<float>::infinity();
    }
  }

  const int shift = 31 - __builtin_clz(static_cast<unsigned>(blocks_.voxels_per_side()));
  BlockIndex cached_index(std::numeric_limits<int>::min(), 0, 0);
  Block* block = nullptr;
  FrameStamp now = kNoStamp;  // `frame` as the current block stores it
  int collisions = 0;
  // Distance along the ray of the current voxel's centre's foot, kept up to date as the walk
  // steps (one add per step instead of a dot product).
  const float half = 0.5f * voxel_size_;
  float along = (static_cast<float>(idx[0]) * voxel_size_ + half - origin.x()) * dir.x() +
                (static_cast<float>(idx[1]) * voxel_size_ + half - origin.y()) * dir.y() +
                (static_cast<float>(idx[2]) * voxel_size_ + half - origin.z()) * dir.z();
  const float along_step[3] = {static_cast<float>(step[0]) * voxel_size_ * dir.x(),
                               static_cast<float>(step[1]) * voxel_size_ * dir.y(),
                               static_cast<float>(step[2]) * voxel_size_ * dir.z()};
  while (true) {
    const BlockIndex b(idx[0] >> shift, idx[1] >> shift, idx[2] >> shift);
    if (b != cached_index) {
      block = &block_for(b, frame);
      now = block->stamp(frame);
      cached_index = b;
    }
    Voxel& v = block->voxels[blocks_.local_index(VoxelIndex(idx[0], idx[1], idx[2]))];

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

    const int a = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[a] > length_vox) return;  // the next voxel lies beyond the sensor
    idx[a] += step[a];
    t_max[a] += t_delta[a];
    along += along_step[a];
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
