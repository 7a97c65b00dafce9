#pragma once
// Axis-aligned bounding box of a cluster.

#include <Eigen/Core>
#include <limits>

namespace stepaside::perception {

struct BoundingBox {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f max = Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity());

  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Eigen::Vector3f& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const BoundingBox& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  Eigen::Vector3f size() const { return max - min; }
  /// Length of the diagonal, m (Dynablox's cluster "extent").
  float extent() const { return empty() ? 0.f : size().norm(); }
  /// Whether the boxes, each grown by `margin` on every side, overlap, testing each axis
  /// against the same axis (Dynablox compared min z with max x).
  bool intersects(const BoundingBox& o, float margin) const {
    for (int a = 0; a < 3; ++a)
      if (min[a] - margin > o.max[a] + margin || o.min[a] - margin > max[a] + margin) return false;
    return true;
  }
};

}  // namespace stepaside::perception
