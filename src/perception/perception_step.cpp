#include "perception/perception_step.hpp"

#include <cmath>

namespace stepaside::perception {

PerceptionStep::PerceptionStep(const PerceptionConfig& config)
    : detector_(config.detection), tracker_(config.tracking) {}

PerceptionFrame PerceptionStep::process(Time t, const PosedCloud& cloud) {
  PerceptionFrame out;
  if (!std::isfinite(t) || (started_ && t <= last_t_)) {
    ++rejected_frames_;
    out.rejection = "frame time is not after the previous frame's";
    return out;
  }
  if (cloud.points.size() != cloud.origins.size()) {
    ++rejected_frames_;
    out.rejection = "cloud has a different number of points and sensor origins";
    return out;
  }
  started_ = true;
  last_t_ = t;
  out.accepted = true;
  out.detection = detector_.process(cloud);
  tracker_.update(t, out.detection.objects);
  out.tracks = tracker_.confirmed();
  return out;
}

}  // namespace stepaside::perception
