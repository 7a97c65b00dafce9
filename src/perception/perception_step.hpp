#pragma once
// The whole perception step of one LiDAR frame (the paper's Fig. 3): dynamic points by the
// free-space test, clusters, then tracks with velocities. This is what the pipeline and the
// prediction stage call once per frame.

#include <cstdint>
#include <vector>

#include "core/time.hpp"
#include "perception/dynamic_object_detector.hpp"
#include "perception/posed_cloud.hpp"
#include "perception/tracker.hpp"

namespace stepaside::perception {

struct PerceptionConfig {
  DetectorConfig detection;
  TrackerConfig tracking;

  template <class V>
  void visit(V& v) {
    v("detection", detection, "dynamic points and clusters (TSDF, ever-free map, clustering)");
    v("tracking", tracking, "clusters to tracks (equation 4) with a constant-velocity EKF each");
  }
};

struct PerceptionFrame {
  bool accepted = false;       ///< false: the frame was rejected, see `rejection`
  const char* rejection = "";  ///< why it was rejected
  Detection detection;         ///< dynamic points and the kept clusters
  std::vector<Track> tracks;   ///< confirmed tracks after this frame, in order of id
};

class PerceptionStep {
 public:
  /// Throws std::invalid_argument for an inconsistent config.
  explicit PerceptionStep(const PerceptionConfig& config = {});

  /// One frame stamped t (seconds, increasing). A frame whose time is not after the previous
  /// accepted one, or whose points and origins differ in number, is rejected whole (the map is
  /// not changed) and counted. Points with a non-finite coordinate are ignored by the map.
  PerceptionFrame process(Time t, const PosedCloud& cloud);

  const DynamicObjectDetector& detector() const { return detector_; }
  const Tracker& tracker() const { return tracker_; }
  long rejected_frames() const { return rejected_frames_; }

 private:
  DynamicObjectDetector detector_;
  Tracker tracker_;
  bool started_ = false;
  Time last_t_ = 0.0;
  long rejected_frames_ = 0;
};

}  // namespace stepaside::perception
