#include "perception/clusterer.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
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
  if (!(c.min_height >= 0.0)) throw std::invalid_argument("clustering.min_height must be >= 0");
  if (!(c.visible_side_depth >= 0.0 && c.visible_side_depth <= 1.0))
    throw std::invalid_argument("clustering.visible_side_depth must be in [0, 1] m");
  if (!(c.max_object_width > 0.0)) throw std::invalid_argument("clustering.max_object_width must be positive");
  return c;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Splits `points` (indices into the cloud) while wider than max_object_width (see ClusterConfig)
// and appends the parts to `out`. The cut is the exact 2-means of the points' positions along
// their principal ground axis: sorted, the split that leaves the least summed squared spread.
void split_wide(std::vector<std::int32_t> points, const PosedCloud& cloud, const ClusterConfig& config,
                std::vector<std::vector<std::int32_t>>& out) {
  const auto n = static_cast<std::ptrdiff_t>(points.size());
  const auto min_part = static_cast<std::ptrdiff_t>(std::max(config.min_cluster_size, 1));
  if (n >= 2 * min_part) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::int32_t i : points) mean += cloud.points[i].head<2>().cast<double>();
    mean /= static_cast<double>(n);
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (std::int32_t i : points) {
      const Eigen::Vector2d d = cloud.points[i].head<2>().cast<double>() - mean;
      scatter += d * d.transpose();
    }
    const Eigen::Vector2d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(1);
    std::vector<std::pair<double, std::int32_t>> along(points.size());
    for (std::size_t k = 0; k < points.size(); ++k)
      along[k] = {axis.dot(cloud.points[points[k]].head<2>().cast<double>() - mean), points[k]};
    std::sort(along.begin(), along.end());
    if (along.back().first - along.front().first > config.max_object_width) {
      // Prefix sums give each split's spread in O(1): sum (s - mean)^2 = sum s^2 - (sum s)^2 / m.
      std::vector<double> sum(along.size() + 1, 0.0), sum_sq(along.size() + 1, 0.0);
      for (std::size_t k = 0; k < along.size(); ++k) {
        sum[k + 1] = sum[k] + along[k].first;
        sum_sq[k + 1] = sum_sq[k] + along[k].first * along[k].first;
      }
      const auto spread = [&](std::ptrdiff_t from, std::ptrdiff_t to) {
        const double s = sum[to] - sum[from];
        return sum_sq[to] - sum_sq[from] - s * s / static_cast<double>(to - from);
      };
      std::ptrdiff_t best = min_part;
      double best_spread = std::numeric_limits<double>::infinity();
      for (std::ptrdiff_t cut = min_part; cut <= n - min_part; ++cut) {
        const double total = spread(0, cut) + spread(cut, n);
        if (total < best_spread) best_spread = total, best = cut;
      }
      std::vector<std::int32_t> left, right;
      for (std::ptrdiff_t k = 0; k < n; ++k) (k < best ? left : right).push_back(along[k].second);
      std::sort(left.begin(), left.end());
      std::sort(right.begin(), right.end());
      split_wide(std::move(left), cloud, config, out);
      split_wide(std::move(right), cloud, config, out);
      return;
    }
  }
  out.push_back(std::move(points));
}

}  // namespace

Clusterer::Clusterer(const ClusterConfig& config)
    : config_(checked(config)), neighbors_(neighbor_offsets(config.connectivity)) {}

// Seeds are the ever-free voxels hit this frame. Growth continues through ever-free voxels and
// up and down through young ones, and stops at the first voxel it cannot go on through: that
// voxel joins as the rim.
std::vector<std::vector<std::int32_t>> Clusterer::grow(const VoxelHits& hits) {
  const auto n = static_cast<std::int32_t>(hits.voxels.size());
  index_.reset(hits.voxels.size());
  for (std::int32_t i = 0; i < n; ++i) index_.try_emplace(pack_key(hits.voxels[i]), i);

  // Young voxels are grown through only up and down: a body stands on its legs, while static
  // space that a person hid from view reappears young and spreads along the ground (the floor
  // and wall in their shadow). Grown sideways too, clusters took in the shadowed floor and the
  // wall behind (precision 0.966 in corridor_multi). Hand-built hits may leave `young` empty:
  // then none is young.
  const auto grows = [&](std::int32_t k, const VoxelIndex& step) {
    return hits.ever_free[k] ||
           (step.x() == 0 && step.y() == 0 && k < static_cast<std::int32_t>(hits.young.size()) && hits.young[k]);
  };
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
        if (grows(k, d)) stack.push_back(k);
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
  // The points of each merged group, in ascending order, then the groups split where too wide.
  std::vector<std::int32_t> group_of(hits.voxels.size(), -1);
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (std::int32_t v : groups[g]) group_of[v] = static_cast<std::int32_t>(g);
  std::vector<std::vector<std::int32_t>> group_points(groups.size());
  for (std::size_t i = 0; i < hits.point_voxel.size(); ++i) {
    const std::int32_t v = hits.point_voxel[i];
    if (v >= 0 && group_of[v] >= 0) group_points[group_of[v]].push_back(static_cast<std::int32_t>(i));
  }
  std::vector<std::vector<std::int32_t>> parts;
  for (auto& points : group_points) split_wide(std::move(points), cloud, config_, parts);

  std::vector<Cluster> clusters(parts.size());
  std::vector<std::int32_t> voxel_cluster(hits.voxels.size(), -1);
  const float depth = static_cast<float>(config_.visible_side_depth);
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    Cluster& c = clusters[k];
    c.points = std::move(parts[k]);
    Eigen::Vector3f origin_sum = Eigen::Vector3f::Zero();
    for (std::int32_t i : c.points) {
      const std::int32_t v = hits.point_voxel[static_cast<std::size_t>(i)];
      if (voxel_cluster[v] != static_cast<std::int32_t>(k)) {  // a voxel split between parts joins each
        voxel_cluster[v] = static_cast<std::int32_t>(k);
        c.voxels.push_back(hits.voxels[v]);
      }
      c.box.extend(cloud.points[i]);
      c.centroid += cloud.points[i];
      origin_sum += cloud.origins[i];
    }
    if (c.points.empty()) continue;
    const float n = static_cast<float>(c.points.size());
    c.centroid /= n;
    c.center = c.centroid;
    const Eigen::Vector2f sight = c.centroid.head<2>() - origin_sum.head<2>() / n;
    const float distance = sight.norm();
    // Directly above or below the sensor there is no side facing it to correct for.
    if (distance > depth) c.center.head<2>() += (depth / distance) * sight;
  }
  return clusters;
}

bool Clusterer::keep(const Cluster& c) const {
  const auto n = static_cast<int>(c.points.size());
  const double extent = c.box.extent();
  const double height = c.box.empty() ? 0.0 : c.box.size().z();
  return n >= config_.min_cluster_size && n <= config_.max_cluster_size &&
         extent >= config_.min_extent && extent <= config_.max_extent && height >= config_.min_height;
}

}  // namespace stepaside::perception
