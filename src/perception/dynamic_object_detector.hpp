#pragma once
// One frame of the paper's dynamic object detection (Fig. 3, after Dynablox): points that fall
// into ever-free space are dynamic; they are clustered into objects with a box and a centroid;
// then the frame is integrated into the TSDF and the free-space state updated, so the next
// frame is judged against this one.

#include <cstdint>
#include <vector>

#include "perception/clusterer.hpp"
#include "perception/ever_free_map.hpp"
#include "perception/posed_cloud.hpp"
#include "perception/tsdf_map.hpp"

namespace stepaside::perception {

struct DetectorConfig {
  TsdfConfig tsdf;
  EverFreeConfig ever_free;
  ClusterConfig clustering;

  template <class V>
  void visit(V& v) {
    v("tsdf", tsdf, "TSDF map (equations 1-2)");
    v("ever_free", ever_free, "Dynablox free-space test");
    v("clustering", clustering, "clustering of dynamic points (equation 3) and object filters");
  }
};

struct Detection {
  std::vector<Cluster> objects;        ///< clusters that passed the size filters
  std::vector<std::uint8_t> dynamic;   ///< per cloud point: 1 if it belongs to an object
};

class DynamicObjectDetector {
 public:
  explicit DynamicObjectDetector(const DetectorConfig& config = {});

  const TsdfMap& map() const { return map_; }
  std::int32_t frames() const { return frame_; }

  /// Detects in `cloud`, then learns from it.
  Detection process(const PosedCloud& cloud);

 private:
  TsdfMap map_;
  EverFreeMap ever_free_;
  Clusterer clusterer_;
  std::int32_t frame_ = 0;
};

}  // namespace stepaside::perception
