#include "perception/dynamic_object_detector.hpp"

namespace stepaside::perception {

DynamicObjectDetector::DynamicObjectDetector(const DetectorConfig& config)
    : map_(config.tsdf), ever_free_(map_, config.ever_free), clusterer_(config.clustering) {}

Detection DynamicObjectDetector::process(const PosedCloud& cloud) {
  const VoxelHits hits = ever_free_.detect(cloud, frame_);
  Detection out;
  out.dynamic.assign(cloud.size(), 0);
  for (Cluster& c : clusterer_.cluster(hits, cloud, map_.voxel_size())) {
    if (!clusterer_.keep(c)) continue;
    for (std::int32_t i : c.points) out.dynamic[static_cast<std::size_t>(i)] = 1;
    out.objects.push_back(std::move(c));
  }
  map_.integrate(cloud, frame_);
  ever_free_.update(map_.touched_blocks(), frame_);
  ++frame_;
  return out;
}

}  // namespace stepaside::perception
