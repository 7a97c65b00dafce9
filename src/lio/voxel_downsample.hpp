#pragma once
// Scan downsampling before registration, as Point-LIO's filter_size_surf (a PCL VoxelGrid): one
// point per cubic leaf, the centroid of the points that fell in it. It evens out the density
// (a spinning or rosette LiDAR is far denser near the sensor) and bounds the work per scan.

#include <Eigen/Core>
#include <vector>

namespace stepaside::lio {

/// Centroids of the occupied leaves of edge `leaf_size` (m), in the order the leaves were first
/// hit; non-finite points are skipped. leaf_size <= 0 returns the finite points unchanged.
std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points, double leaf_size);

}  // namespace stepaside::lio
