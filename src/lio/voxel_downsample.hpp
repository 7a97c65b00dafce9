#pragma once
// Scan downsampling before registration, as Point-LIO's filter_size_surf (a PCL VoxelGrid): one
// point per cubic leaf, the centroid of the points that fell in it. It evens out the density
// (a spinning or rosette LiDAR is far denser near the sensor) and bounds the work per scan.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace stepaside::lio {

/// The leaf of edge 1 / inv_leaf_size holding p, packed in 64 bits (21 bits per axis: leaves
/// within +-1e6 leaf sizes of the origin stay distinct, 10 km at 1 cm). p must be finite.
std::uint64_t leaf_key(const Eigen::Vector3d& p, double inv_leaf_size);

/// Centroids of the occupied leaves of edge `leaf_size` (m), in the order the leaves were first
/// hit; non-finite points are skipped. leaf_size <= 0 returns the finite points unchanged.
std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points, double leaf_size);

/// One point per occupied leaf of edge `leaf_size` (m), for the point-wise filter's updates.
/// Unlike the centroids, these are measured points, each with its own time stamp, and the choice
/// spreads them over the frame's time span: each leaf takes its point nearest to a target time of
/// its own, a fixed pseudo-random fraction (a hash of the leaf) of the way from the earliest to
/// the latest time. Taking the first point of each leaf instead would bunch the selection at the
/// start of a frame (a MID360 rosette revisits every leaf it has already hit) and leave the
/// filter's late point groups empty: tens of milliseconds with no LiDAR update.
///
/// A selector is meant to live as long as its odometry: its open-addressing table and output
/// are kept from frame to frame, so a 20k-point frame costs no allocation (fresh pages of a
/// per-frame table cost more than the selection itself).
class LeafSelector {
 public:
  /// Indices into `points` of the selected points, in input order, into `out` (cleared first:
  /// the caller reuses it); non-finite points (or times) are skipped. leaf_size <= 0 selects
  /// every finite point. Throws std::invalid_argument if the sizes differ.
  void select(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times, double leaf_size,
              std::vector<std::size_t>& out);

 private:
  struct Slot {
    std::uint64_t key;
    std::uint32_t generation;  // the slot is in use in this call when equal to generation_
    std::uint32_t best;        // index of the leaf's point nearest its target time so far
  };
  /// The slot of `key` (whose mixed hash is `hash`): its own, or the free one where it goes.
  std::size_t find(std::uint64_t key, std::uint64_t hash) const;
  /// Doubles the table and re-inserts this call's leaves.
  void grow();

  // Open addressing with linear probing, kept under half full: a power-of-two size that grows
  // with the most leaves seen in a frame (16-byte slots: a frame's leaves stay in cache).
  std::vector<Slot> table_ = std::vector<Slot>(1024, Slot{0, 0, 0});
  std::vector<std::uint32_t> used_;  // slots in use this call
  std::uint32_t generation_ = 0;
};

}  // namespace stepaside::lio
