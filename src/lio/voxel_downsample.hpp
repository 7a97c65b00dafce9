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

/// Indices of one point per occupied leaf of edge `leaf_size` (m), in input order; non-finite
/// points are skipped. Unlike the centroids, these are measured points, each with its own time
/// stamp `times[i]` (s), as the point-wise filter needs, and the choice spreads them over the
/// frame's time span: each leaf takes its point nearest to a target time of its own, a fixed
/// pseudo-random fraction (a hash of the leaf) of the way from the earliest to the latest time.
/// Taking the first point of each leaf instead would bunch the selection at the start of a
/// frame (a MID360 rosette revisits every leaf it has already hit) and leave the filter's late
/// point groups empty: tens of milliseconds with no LiDAR update. leaf_size <= 0 selects every
/// finite point. Throws std::invalid_argument if the sizes differ.
std::vector<std::size_t> voxel_select(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                                      double leaf_size);

}  // namespace stepaside::lio
