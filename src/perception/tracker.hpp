#pragma once
// Object-level tracking of the dynamic clusters (the paper's equation 4 and the multi-frame
// linkage after it): each frame's clusters are paired with the tracks by centroid distance,
// within a gate, by a globally optimal assignment; a track is confirmed after a number of hits
// and deleted after a number of consecutive misses; ids are never reused. Every track keeps a
// constant-velocity EKF of its centroid on the ground plane, which gives its velocity and
// covariance to the prediction stage.
//
// The distance of equation 4 is taken from the track's centroid moved on by its estimated
// velocity to the frame's time (its z from the last centroid): two people who cross are then
// each nearer their own prediction than the other's.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/time.hpp"
#include "perception/bounding_box.hpp"
#include "perception/clusterer.hpp"
#include "perception/constant_velocity_ekf.hpp"

namespace stepaside::perception {

struct TrackerConfig {
  double gate = 1.0;              ///< m (Dynablox's max_tracking_distance)
  int hits_to_confirm = 2;        ///< frames (Dynablox: every cluster, see visit())
  int misses_to_delete = 5;       ///< consecutive frames
  double centroid_noise = 0.05;   ///< m
  /// The per-track filter. Its acceleration noise is three times the predictor's: a track must
  /// follow a person who swerves around the robot within a few frames, while the predictor's
  /// filter models how far a person strays over seconds (docs/perception.md has the search).
  ConstantVelocityConfig motion{.process_noise = 0.1};

  template <class V>
  void visit(V& v) {
    v("gate", gate,
      "largest distance from a track's predicted centroid to a cluster's centroid that can pair "
      "them (equation 4), m");
    v("hits_to_confirm", hits_to_confirm,
      "frames with a cluster before a track is confirmed. Dynablox reports every cluster at once "
      "(min_track_duration 0); one frame's spurious cluster (a person leaving, a patch of floor "
      "newly seen) then makes a false track, and a first-hit track has no velocity yet. 2 halves "
      "the delay of 3 with no false track on the paper's scenes (docs/perception.md)");
    v("misses_to_delete", misses_to_delete, "consecutive frames without a cluster that delete a track");
    v("centroid_noise", centroid_noise,
      "standard deviation of a cluster centre on each ground axis (partial views of a person "
      "move it; 0.02-0.03 m measured with true poses), m");
    v("motion", motion, "the constant-velocity EKF of each track");
  }
};

/// Throws std::invalid_argument for an inconsistent config.
void validate(const TrackerConfig& config);

struct Track {
  int id = 0;                                          ///< stable, from 1, never reused
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< of the last cluster, world, m
  Eigen::Vector3f center = Eigen::Vector3f::Zero();    ///< of the last cluster (what is tracked), m
  BoundingBox box;                                     ///< of the last cluster, world
  ConstantVelocityEkf filter;                          ///< ground-plane position and velocity
  int hits = 0;                                        ///< frames with a cluster
  int misses = 0;                                      ///< consecutive frames without
  bool confirmed = false;                              ///< hits reached hits_to_confirm once
  Time first_seen = 0.0, last_seen = 0.0;              ///< s
  int cluster = -1;  ///< index of this frame's cluster in the update's input, -1 on a miss

  Eigen::Vector2d position() const { return filter.position(); }  ///< filtered, m
  Eigen::Vector2d velocity() const { return filter.velocity(); }  ///< m/s
  /// Of (x, y, vx, vy), at last_seen.
  const ConstantVelocityEkf::Covariance& covariance() const { return filter.covariance(); }
};

/// Why an update() was not applied.
enum class TrackerStatus { kOk, kTimeNotIncreasing };

class Tracker {
 public:
  explicit Tracker(const TrackerConfig& config = {});
  const TrackerConfig& config() const { return config_; }

  /// Associates the clusters of the frame at time t (seconds, increasing) with the tracks and
  /// updates them. Clusters with a non-finite centroid are ignored and counted. A time not
  /// after the previous frame's leaves the tracks unchanged.
  TrackerStatus update(Time t, const std::vector<Cluster>& clusters);

  /// Every live track, tentative or confirmed, in order of id.
  const std::vector<Track>& tracks() const { return tracks_; }
  /// The confirmed live tracks (copies), in order of id.
  std::vector<Track> confirmed() const;

  long rejected_clusters() const { return rejected_clusters_; }
  long rejected_frames() const { return rejected_frames_; }

 private:
  TrackerConfig config_;
  Eigen::Matrix2d R_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  bool started_ = false;
  Time last_t_ = 0.0;
  long rejected_clusters_ = 0, rejected_frames_ = 0;
};

}  // namespace stepaside::perception
