#pragma once
// Clustering of the dynamic points (the paper's equation 3 at voxel level, with delta one voxel):
// region growing over the voxels hit this frame, expanding through ever-free ones, up and down
// through young ones (occupied only briefly, EverFreeConfig: a moving body where no ray ever
// showed the space free), and taking in one rim of other voxels (a person's feet, the part of
// them in voxels next to a surface). Clusters closer than a separation are merged; clusters
// wider on the ground than one person are split; clusters that are not person-sized (points,
// extent, height) are dropped.

#include <cstdint>
#include <vector>

#include "perception/bounding_box.hpp"
#include "perception/ever_free_map.hpp"
#include "perception/posed_cloud.hpp"
#include "perception/voxel_key_map.hpp"

namespace stepaside::perception {

/// Size filters default to Dynablox's C++ header values (25-2500 points, 0.25-2.5 m), which
/// keep person-sized objects; its YAML disables the extent filter. Growth follows both
/// (6-connectivity, a single rim); the separation is 0.3 m instead of their 0.2 m (see visit()).
struct ClusterConfig {
  int connectivity = 6;                 ///< voxel neighbourhood of region growing: 6, 18, 26
  double min_cluster_separation = 0.3;  ///< m, clusters with voxel centres this close merge
  int min_cluster_size = 15;            ///< points, see visit()
  int max_cluster_size = 2500;          ///< points
  double min_extent = 0.25;             ///< m, box diagonal
  double max_extent = 2.5;              ///< m, box diagonal
  double min_height = 0.3;              ///< m, see visit()
  double visible_side_depth = 0.1;      ///< m, see visit()
  double max_object_width = 0.9;        ///< m, see visit()

  template <class V>
  void visit(V& v) {
    v("connectivity", connectivity, "voxel neighbourhood of region growing: 6, 18 or 26");
    v("min_cluster_separation", min_cluster_separation,
      "clusters with any two voxel centres at most this far apart are merged, m. Dynablox: 0.2 "
      "(face neighbours only). Beyond about 8 m the MID360's points on a person are 0.15-0.3 m "
      "apart and their voxels often touch only along an edge (0.28 m): 0.3 joins those pieces "
      "(not corner neighbours, 0.35 m), so a person walking into view is one cluster of enough "
      "points a frame or more sooner");
    v("min_cluster_size", min_cluster_size,
      "fewest points of a kept cluster. The MID360 puts 12-30 points a frame on a person 9-10 m "
      "away (Dynablox's YAML has 20, for DOALS's Ouster OS1-64: up to 131k points a frame over "
      "33 deg, about 12 times the MID360's 20k over 59 deg per square degree): 15 "
      "tracks people walking into view from about 10 m instead of under 6 m (corridor_single "
      "seed 1: 10.0 m, was 5.7 m); 10 gives false tracks (1-4 a minute in the corridors)");
    v("max_cluster_size", max_cluster_size, "most points of a kept cluster");
    v("min_extent", min_extent, "smallest bounding-box diagonal of a kept cluster, m");
    v("max_extent", max_extent, "largest bounding-box diagonal of a kept cluster, m");
    v("min_height", min_height,
      "smallest vertical extent of a kept cluster, m. A person seen by the MID360 spans 0.7 m or "
      "more from its 0.5 m minimum range on (1.4 m at 1 m), and the head and shoulders of someone "
      "walking behind another about 0.3 m; a patch of floor seen at a grazing angle, whose "
      "points a small pose error lifts into the ever-free space above it, less. 0.5 m cost "
      "corridor_multi 5 % of its successes. 0 keeps every height");
    v("visible_side_depth", visible_side_depth,
      "how far the centre of an object lies behind the mean of its points, along the line of "
      "sight on the ground: the LiDAR sees only the side facing it (a round body of radius r "
      "seen by parallel rays: pi r / 4; a person's 0.17 m torso 0.13 m, head and legs less; "
      "0.09-0.12 m measured on simulated people), m");
    v("max_object_width", max_object_width,
      "a cluster whose points spread wider than this along their principal ground axis is split "
      "in two where that spread is least (exact 1-D 2-means), and each part again, while both "
      "parts keep min_cluster_size points: people walking side by side, under a voxel's rim "
      "apart, otherwise grow into one cluster tracked between them. One person spans 0.4-0.7 m, "
      "two side by side 1.0 m or more, m");
  }
};

struct Cluster {
  std::vector<VoxelIndex> voxels;    ///< the ever-free and young core and its rim
  std::vector<std::int32_t> points;  ///< indices into the cloud, ascending
  BoundingBox box;                   ///< of the points, world frame
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< mean of the points (equation 4's p-bar)
  /// The object's centre: the centroid moved `visible_side_depth` away from the mean sensor
  /// origin of its points on the ground plane (z stays the centroid's). The centroid of a
  /// partial view swings by twice that depth as the robot walks past a person and the visible
  /// side turns, which a tracker would read as motion; the centre does not.
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
};

class Clusterer {
 public:
  explicit Clusterer(const ClusterConfig& config = {});
  const ClusterConfig& config() const { return config_; }

  /// Every cluster of the frame, merged, before the size filters.
  std::vector<Cluster> cluster(const VoxelHits& hits, const PosedCloud& cloud, float voxel_size);
  /// Whether a cluster passes the size filters.
  bool keep(const Cluster& c) const;

 private:
  std::vector<std::vector<std::int32_t>> grow(const VoxelHits& hits);
  std::vector<std::vector<std::int32_t>> merge(std::vector<std::vector<std::int32_t>> groups,
                                               const VoxelHits& hits, float voxel_size) const;

  ClusterConfig config_;
  std::vector<VoxelIndex> neighbors_;
  VoxelKeyMap index_;
};

}  // namespace stepaside::perception
