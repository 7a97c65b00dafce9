#pragma once
// The figures of `stepaside eval perception` on a simulated scenario (issue 4), frame by frame
// against the simulator's truth:
// - point level: the points min_range-max_range from the sensor; truth "dynamic" = on a person
//   who is moving (faster than `moving_speed`); points of standing people and label -1 are not
//   scored (a standing person is static space to a free-space test); precision, recall, IoU
//   over all scored points of all frames from `score_from` on;
// - object level: each frame, moving people with at least `min_points_in_view` points in range
//   are paired with the confirmed tracks seen this frame by a gated assignment on ground-plane
//   distance (`match_distance`). detection_rate = paired / in view; a confirmed track that is
//   paired in fewer than half of the frames it is seen in is a false track (a frame in which it
//   lies within match_distance of a person with too few points to be in view counts as
//   paired: nothing could have paired it, yet it is on someone); id_switches counts the changes
//   of track id paired with a person; velocity_rmse_mps is over the pairs of people walking
//   steadily at a walking speed (the "people walking at 1-1.5 m/s": true speed in
//   [walking_speed_min, walking_speed_max] and true velocity within `steady_velocity_change` of
//   what it was `steady_window` ago, so a person pushed aside by a robot walking into them is
//   not "walking"); details.velocity_rmse_all_mps is over every pair;
//   first_detection_latency_s is, worst over people, the time from the first frame a person is
//   moving in view to their first pairing;
// - timing: the milliseconds given to add_time (median and 99th percentile).

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "core/time.hpp"
#include "eval/perception_eval.hpp"
#include "perception/perception_step.hpp"
#include "perception/posed_cloud.hpp"

namespace stepaside::eval {

/// One person as the scorer sees them in a frame (the truth at the frame's middle).
struct PersonInFrame {
  int id = 0;  ///< the label their LiDAR points carry (>= 1)
  Eigen::Vector2d position = Eigen::Vector2d::Zero(), velocity = Eigen::Vector2d::Zero();
  bool moving = false;  ///< faster than moving_speed
};

class PerceptionScorer {
 public:
  explicit PerceptionScorer(const PerceptionEvalConfig& config) : c_(config) {}

  /// Scores one frame stamped t (frames before score_from are ignored). `labels` holds each
  /// cloud point's truth label (-1 unscored, 0 static, >= 1 the person of that id); `out` is
  /// the perception step's result for this cloud. Throws std::invalid_argument unless labels
  /// and out.detection.dynamic have one entry per cloud point.
  void add(Time t, const perception::PosedCloud& cloud, const std::vector<std::int32_t>& labels,
           const std::vector<PersonInFrame>& people, const perception::PerceptionFrame& out);
  /// The perception step's time for one scored frame, ms.
  void add_time(double ms) { ms_.push_back(ms); }

  /// perception.json: precision, recall, iou, detection_rate, false_tracks_per_min,
  /// id_switches, velocity_rmse_mps, first_detection_latency_s, ms_per_frame_median,
  /// ms_per_frame_p99 (null where nothing was there to score).
  nlohmann::json summary() const;
  /// Point counts, per-person figures, confirmed and false tracks.
  nlohmann::json details() const;

 private:
  struct PersonScore {
    int last_track = 0;
    int id_switches = 0;
    double first_moving_in_view = std::numeric_limits<double>::quiet_NaN();
    double first_paired = std::numeric_limits<double>::quiet_NaN();
    int frames_moving_in_view = 0, frames_paired = 0, frames_walking_paired = 0;
    double velocity_sq_sum = 0.0, worst_velocity_error = 0.0, worst_velocity_error_t = 0.0;
    double walking_velocity_sq_sum = 0.0;
    std::deque<std::pair<double, Eigen::Vector2d>> velocities;  ///< true, over the steady window
  };
  struct TrackScore {
    int frames_seen = 0, frames_paired = 0;
  };

  /// Whether the person walks at a walking speed and has for the whole steady window (the
  /// history must reach back that far: a person who just appeared is not yet known to).
  bool walking_steadily(const PersonInFrame& p, const PersonScore& s) const;
  int false_tracks() const;

  PerceptionEvalConfig c_;
  long tp_ = 0, fp_ = 0, fn_ = 0;
  int frames_ = 0;
  double t_first_ = std::numeric_limits<double>::infinity(), t_last_ = -std::numeric_limits<double>::infinity();
  std::map<int, PersonScore> persons_;
  std::map<int, TrackScore> tracks_;
  std::vector<double> velocity_sq_, velocity_sq_all_, ms_;  ///< squared errors: walking, all
};

}  // namespace stepaside::eval
