#include "perception/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "perception/assignment.hpp"

namespace stepaside::perception {

void validate(const TrackerConfig& c) {
  if (!(std::isfinite(c.gate) && c.gate > 0.0)) throw std::invalid_argument("tracking.gate must be > 0");
  if (c.hits_to_confirm < 1) throw std::invalid_argument("tracking.hits_to_confirm must be >= 1");
  if (c.misses_to_delete < 1) throw std::invalid_argument("tracking.misses_to_delete must be >= 1");
  if (!(std::isfinite(c.centroid_noise) && c.centroid_noise > 0.0))
    throw std::invalid_argument("tracking.centroid_noise must be > 0");
  validate(c.motion);
}

Tracker::Tracker(const TrackerConfig& config) : config_(config) {
  validate(config_);
  R_ = config_.centroid_noise * config_.centroid_noise * Eigen::Matrix2d::Identity();
}

TrackerStatus Tracker::update(Time t, const std::vector<Cluster>& clusters) {
  if (!std::isfinite(t) || (started_ && t <= last_t_)) {
    ++rejected_frames_;
    return TrackerStatus::kTimeNotIncreasing;
  }
  started_ = true;
  last_t_ = t;

  std::vector<int> valid;  // clusters with a usable centroid
  for (int c = 0; c < static_cast<int>(clusters.size()); ++c) {
    if (clusters[c].centroid.allFinite() && clusters[c].center.allFinite())
      valid.push_back(c);
    else
      ++rejected_clusters_;
  }

  // Equation 4 from each track's centroid carried to t by its velocity.
  Eigen::MatrixXd cost(tracks_.size(), valid.size());
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    const Track& track = tracks_[k];
    const Eigen::Vector2d p = track.filter.predict(t).mean;
    const Eigen::Vector3d predicted(p.x(), p.y(), track.center.z());
    for (std::size_t j = 0; j < valid.size(); ++j)
      cost(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) =
          (clusters[valid[j]].center.cast<double>() - predicted).norm();
  }
  const std::vector<int> match = assign_min_cost(cost, config_.gate);

  std::vector<char> used(valid.size(), 0);
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    Track& track = tracks_[k];
    if (match[k] < 0) {
      ++track.misses;
      track.cluster = -1;
      continue;
    }
    used[match[k]] = 1;
    const Cluster& c = clusters[valid[match[k]]];
    track.filter.update(t, c.center.head<2>().cast<double>(), R_);
    track.centroid = c.centroid;
    track.center = c.center;
    track.box = c.box;
    ++track.hits;
    track.misses = 0;
    track.last_seen = t;
    track.cluster = valid[match[k]];
    track.confirmed = track.confirmed || track.hits >= config_.hits_to_confirm;
  }
  std::erase_if(tracks_, [this](const Track& tr) { return tr.misses >= config_.misses_to_delete; });

  for (std::size_t j = 0; j < valid.size(); ++j) {
    if (used[j]) continue;
    const Cluster& c = clusters[valid[j]];
    Track track{next_id_++, c.centroid, c.center, c.box,
                ConstantVelocityEkf(config_.motion, t, c.center.head<2>().cast<double>(), R_)};
    track.hits = 1;
    track.confirmed = config_.hits_to_confirm <= 1;
    track.first_seen = track.last_seen = t;
    track.cluster = valid[j];
    tracks_.push_back(std::move(track));
  }
  return TrackerStatus::kOk;
}

std::vector<Track> Tracker::confirmed() const {
  std::vector<Track> out;
  for (const Track& t : tracks_)
    if (t.confirmed) out.push_back(t);
  return out;
}

}  // namespace stepaside::perception
