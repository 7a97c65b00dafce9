#pragma once
// Scan downsampling before registration, as Point-LIO's filter_size_surf (a PCL VoxelGrid): one
// point per cubic leaf, the centroid of the points that fell in it. It evens out the density
// (a spinning or rosette LiDAR is far denser near the sensor) and bounds the work per scan.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace stepaside::lio {

/// The leaf of edge 1 / inv_leaf_size holding p, packed in 64 bits (21 bits per axis: leaves
/// within +-1e6 leaf sizes of the origin stay distinct, 10 km at 1 cm). p must be finite.
std::uint64_t leaf_key(const Eigen::Vector3d& p, double inv_leaf_size);

/// Centroids of the occupied leaves of edge `leaf_size` (m), in the order the leaves were first
/// hit; non-finite points are skipped. leaf_size <= 0 returns the finite points unchanged.
std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points, double leaf_size);

/// Indices of one point per occupied leaf of edge `leaf_size` (m), the first point that fell in
/// it, in input order; non-finite points are skipped. Unlike the centroids, these are measured
/// points, each with its own time stamp, as the point-wise filter needs. leaf_size <= 0 selects
/// every finite point.
std::vector<std::size_t> voxel_select(const std::vector<Eigen::Vector3d>& points, double leaf_size);

}  // namespace stepaside::lio
