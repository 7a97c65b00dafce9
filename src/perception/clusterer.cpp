#include "perception/clusterer.hpp"

#include <numeric>
#include <stdexcept>

#include "perception/neighborhood.hpp"

namespace stepaside::perception {

namespace {

const ClusterConfig& checked(const ClusterConfig& c) {
  if (!(c.min_cluster_separation >= 0.0))
    throw std::invalid_argument("clustering.min_cluster_separation must be >= 0");
  if (c.min_cluster_size < 0 || c.max_cluster_size < c.min_cluster_size)
    throw std::invalid_argument("clustering: need 0 <= min_cluster_size <= max_cluster_size");
  if (!(c.min_extent >= 0.0 && c.max_extent >= c.min_extent))
    throw std::invalid_argument("clustering: need 0 <= min_extent <= max_extent");
  if (!(c.visible_side_depth >= 0.0 && c.visible_side_depth <= 1.0))
    throw std::invalid_argument("clustering.visible_side_depth must be in [0, 1] m");
  return c;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

Clusterer::Clusterer(const ClusterConfig& config)
    : config_(checked(config)), neighbors_(neighbor_offsets(config.connectivity)) {}

// Seeds are the ever-free voxels hit this frame. Growth continues through ever-free voxels and
// stops at the first voxel that is not: that voxel joins as the rim.
std::vector<std::vector<std::int32_t>> Clusterer::grow(const VoxelHits& hits) {
  const auto n = static_cast<std::int32_t>(hits.voxels.size());
  index_.reset(hits.voxels.size());
  for (std::int32_t i = 0; i < n; ++i) index_.try_emplace(pack_key(hits.voxels[i]), i);

  std::vector<std::int32_t> group_of(hits.voxels.size(), -1);
  std::vector<std::vector<std::int32_t>> groups;
  std::vector<std::int32_t> stack;
  for (std::int32_t seed = 0; seed < n; ++seed) {
    if (!hits.ever_free[seed] || group_of[seed] >= 0) continue;
    const auto g = static_cast<std::int32_t>(groups.size());
    groups.push_back({seed});
    group_of[seed] = g;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::int32_t j = stack.back();
      stack.pop_back();
      for (const VoxelIndex& d : neighbors_) {
        const std::int32_t k = index_.find(pack_key(hits.voxels[j] + d));
        if (k < 0 || group_of[k] >= 0) continue;
        group_of[k] = g;
        groups[g].push_back(k);
        if (hits.ever_free[k]) stack.push_back(k);
      }
    }
  }
  return groups;
}

// Merges groups with any two voxel centres within the separation. The voxel sets are merged
// along with the points (Dynablox merged only the points, so a merged cluster kept testing and
// boxing with its first part's voxels); union-find makes the result independent of the order.
std::vector<std::vector<std::int32_t>> Clusterer::merge(std::vector<std::vector<std::int32_t>> groups,
                                                        const VoxelHits& hits, float voxel_size) const {
  const int n = static_cast<int>(groups.size());
  const float sep = static_cast<float>(config_.min_cluster_separation);
  // Compared in voxel units, with a little slack so that a separation of exactly one voxel
  // includes face neighbours despite rounding.
  const float sep_vox = sep / voxel_size + 1e-4f;
  std::vector<BoundingBox> boxes(groups.size());
  for (int g = 0; g < n; ++g)
    for (std::int32_t v : groups[g]) boxes[g].extend(hits.voxels[v].cast<float>());

  std::vector<int> parent(groups.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (find_root(parent, a) == find_root(parent, b)) continue;
      if (!boxes[a].intersects(boxes[b], 0.5f * sep_vox)) continue;
      bool close = false;
      for (std::size_t i = 0; i < groups[a].size() && !close; ++i)
        for (std::int32_t vb : groups[b]) {
          const VoxelIndex d = hits.voxels[groups[a][i]] - hits.voxels[vb];
          if (d.cast<float>().squaredNorm() <= sep_vox * sep_vox) {
            close = true;
            break;
          }
        }
      if (close) parent[find_root(parent, b)] = find_root(parent, a);
    }

  std::vector<std::vector<std::int32_t>> merged;
  std::vector<int> slot(groups.size(), -1);
  for (int g = 0; g < n; ++g) {
    const int r = find_root(parent, g);
    if (slot[r] < 0) {
      slot[r] = static_cast<int>(merged.size());
      merged.emplace_back();
    }
    auto& into = merged[slot[r]];
    into.insert(into.end(), groups[g].begin(), groups[g].end());
  }
  return merged;
}

std::vector<Cluster> Clusterer::cluster(const VoxelHits& hits, const PosedCloud& cloud, float voxel_size) {
  const auto groups = merge(grow(hits), hits, voxel_size);
  std::vector<Cluster> clusters(groups.size());
  std::vector<std::int32_t> cluster_of(hits.voxels.size(), -1);
  std::vector<Eigen::Vector3f> origin_sum(groups.size(), Eigen::Vector3f::Zero());
  for (std::size_t c = 0; c < groups.size(); ++c)
    for (std::int32_t v : groups[c]) {
      cluster_of[v] = static_cast<std::int32_t>(c);
      clusters[c].voxels.push_back(hits.voxels[v]);
    }
  for (std::size_t i = 0; i < hits.point_voxel.size(); ++i) {
    const std::int32_t v = hits.point_voxel[i];
    if (v < 0 || cluster_of[v] < 0) continue;
    Cluster& c = clusters[cluster_of[v]];
    c.points.push_back(static_cast<std::int32_t>(i));
    c.box.extend(cloud.points[i]);
    c.centroid += cloud.points[i];
    origin_sum[cluster_of[v]] += cloud.origins[i];
  }
  const float depth = static_cast<float>(config_.visible_side_depth);
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    Cluster& c = clusters[k];
    if (c.points.empty()) continue;
    const float n = static_cast<float>(c.points.size());
    c.centroid /= n;
    c.center = c.centroid;
    const Eigen::Vector2f sight = c.centroid.head<2>() - origin_sum[k].head<2>() / n;
    const float distance = sight.norm();
    // Directly above or below the sensor there is no side facing it to correct for.
    if (distance > depth) c.center.head<2>() += (depth / distance) * sight;
  }
  return clusters;
}

bool Clusterer::keep(const Cluster& c) const {
  const auto n = static_cast<int>(c.points.size());
  const double extent = c.box.extent();
  return n >= config_.min_cluster_size && n <= config_.max_cluster_size &&
         extent >= config_.min_extent && extent <= config_.max_extent;
}

}  // namespace stepaside::perception
