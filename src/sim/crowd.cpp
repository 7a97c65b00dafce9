#include "sim/crowd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace stepaside::sim {
namespace {

// Gait of the LiDAR body. A gait cycle (2 pi of phase) is two steps of ~0.7 m, so at 1.3 m/s
// people take 1.86 steps/s, the usual ~110 steps/min of comfortable walking.
constexpr double kCycleLength = 1.4;       // m walked per gait cycle
constexpr double kStrideAtWalk = 0.3;      // m, foot swing amplitude at kWalkSpeed
constexpr double kWalkSpeed = 1.3;         // m/s
constexpr double kMaxStride = 0.4;         // m, amplitude cap for running people
constexpr double kHeadingMinSpeed = 0.05;  // m/s; slower than this the heading is held

// An interaction whose falloff exp(-d/B) is below exp(kNegligibleExponent) is skipped: it is far
// below rounding on any other force, and skipping it keeps far-away bodies (the robot across
// the map) from perturbing trajectories at all.
constexpr double kNegligibleExponent = -30.0;

double square(double x) {
  return x * x;
}

double heading_of(const Eigen::Vector2d& v, double fallback) {
  return v.norm() > kHeadingMinSpeed ? std::atan2(v.y(), v.x()) : fallback;
}

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

struct Disc {
  Eigen::Vector2d position;
  Eigen::Vector2d velocity;
  double radius;
};

// Moussaid, Helbing, Garnier, Johansson, Combe & Theraulaz, "Experimental study of the
// behavioural mechanisms underlying self-organization in human crowds", Proc. R. Soc. B 276
// (2009): the acceleration of walker `a` due to body `b`, per unit weight. The interaction
// direction t follows the relative velocity and the bearing of b; the first term slows a down
// along t, the second turns it away from the side b is on. d is the *surface* distance (centre
// distance minus both radii), so that bodies of different sizes (the robot) keep clear of each
// other's edges rather than centres; overlap counts as contact (d = 0).
Eigen::Vector2d moussaid(const Disc& a, const Disc& b, const SocialForceConfig& c) {
  const Eigen::Vector2d diff = b.position - a.position;
  const double centre = diff.norm();
  if (centre < 1e-9) return Eigen::Vector2d::Zero();  // coincident: no defined direction
  const Eigen::Vector2d e = diff / centre;
  const Eigen::Vector2d interaction = c.lambda * (a.velocity - b.velocity) + e;
  const double length = interaction.norm();
  if (length < 1e-9) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d t = interaction / length;
  const Eigen::Vector2d n(-t.y(), t.x());
  // Signed angle from t to the bearing of b: positive when b is on the left of t.
  const double theta = std::atan2(t.x() * e.y() - t.y() * e.x(), t.dot(e));
  const double range = c.gamma * length;  // B
  const double d = std::max(centre - a.radius - b.radius, 0.0);
  const double falloff = -d / range;
  if (falloff < kNegligibleExponent) return Eigen::Vector2d::Zero();
  const double slow = std::exp(falloff - square(c.n_prime * range * theta));
  const double turn = std::exp(falloff - square(c.n * range * theta));
  // theta == 0 (dead ahead) counts as "on the left", so a head-on pair both pass on the right.
  const double side = theta >= 0.0 ? 1.0 : -1.0;
  return -(slow * t + side * turn * n);
}

// Short-range isotropic repulsion between bodies (the exponential term of Helbing, Farkas &
// Vicsek 2000), per unit weight: exp(-d / sigma) away from b, d the surface distance. The
// Moussaid force fades for bodies beside a walker (it only looks along the interaction
// direction), so without this term two people passing shoulder to shoulder can be pushed
// into each other.
Eigen::Vector2d body_repulsion(const Disc& a, const Disc& b, double sigma) {
  const Eigen::Vector2d diff = a.position - b.position;
  const double centre = diff.norm();
  if (centre < 1e-9) return Eigen::Vector2d::Zero();
  const double falloff = -(centre - a.radius - b.radius) / sigma;
  if (falloff < kNegligibleExponent) return Eigen::Vector2d::Zero();
  return std::exp(falloff) * diff / centre;
}

}  // namespace

Crowd::Crowd(std::vector<HumanSpec> humans, const DistanceField* obstacles,
             const SocialForceConfig& config, std::uint64_t seed)
    : specs_(std::move(humans)), obstacles_(obstacles), config_(config) {
  const std::size_t count = specs_.size();
  people_.resize(count);
  next_waypoint_.assign(count, 0);
  gait_phase_.assign(count, 0.0);
  direction_offset_.assign(count, 0.0);
  rngs_.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const HumanSpec& h = specs_[i];
    const std::string who = "person " + std::to_string(h.id) + ": ";
    if (h.radius <= 0.0) throw std::invalid_argument(who + "radius must be positive");
    rngs_.emplace_back(derive_seed(seed, "crowd.person", static_cast<std::uint64_t>(h.id)));
    PersonState& p = people_[i];
    p.id = h.id;
    p.radius = h.radius;
    if (h.model == HumanSpec::Model::kReplay) {
      if (h.samples.empty()) throw std::invalid_argument(who + "replay without samples");
      for (std::size_t k = 1; k < h.samples.size(); ++k)
        if (!(h.samples[k].first > h.samples[k - 1].first))
          throw std::invalid_argument(who + "replay sample times must strictly increase");
      p.heading = 0.0;
      for (std::size_t k = 1; k < h.samples.size(); ++k) {  // face along the first movement
        const Eigen::Vector2d move = h.samples[k].second - h.samples[k - 1].second;
        if (move.norm() > 1e-9) {
          p.heading = std::atan2(move.y(), move.x());
          break;
        }
      }
      place_replay(i, 0.0);
      continue;
    }
    if (h.waypoints.empty()) throw std::invalid_argument(who + "no waypoints");
    if (h.speed <= 0.0) throw std::invalid_argument(who + "speed must be positive");
    const Eigen::Vector2d first = h.waypoints.front() - h.start;
    p.heading = first.norm() > 1e-9 ? std::atan2(first.y(), first.x()) : 0.0;
    if (h.model == HumanSpec::Model::kScripted) {
      place_scripted(i, 0.0);
    } else {
      p.position = h.start;
      p.present = true;
      direction_offset_[i] = config_.direction_noise * rngs_[i].normal();
    }
  }
}

Eigen::Vector2d Crowd::social_acceleration(std::size_t i, const RobotDisc* robot) const {
  const HumanSpec& h = specs_[i];
  const PersonState& p = people_[i];
  const SocialForceConfig& c = config_;

  // Helbing & Molnar (1995) driving term: relax towards the preferred velocity within tau.
  // Walking, the preferred velocity points at the current waypoint (turned by the wander);
  // once arrived (remain_at_goal) it is zero, so the person stands but still makes way.
  Eigen::Vector2d desired = Eigen::Vector2d::Zero();
  if (!p.arrived) {
    const Eigen::Vector2d to = h.waypoints[next_waypoint_[i]] - p.position;
    if (to.norm() > 1e-9) desired = h.speed * rotate(to.normalized(), direction_offset_[i]);
  }
  Eigen::Vector2d a = c.desired_weight * (desired - p.velocity) / c.tau;

  const Disc self{p.position, p.velocity, p.radius};
  for (std::size_t j = 0; j < people_.size(); ++j) {
    const PersonState& o = people_[j];
    if (j == i || !o.present) continue;
    const Disc other{o.position, o.velocity, o.radius};
    a += c.social_weight * moussaid(self, other, c) +
         c.body_weight * body_repulsion(self, other, c.body_sigma);
  }
  if (robot != nullptr) {
    const Disc other{robot->position, robot->velocity, robot->radius};
    a += c.robot_weight * moussaid(self, other, c) +
         c.body_weight * body_repulsion(self, other, c.body_sigma);
  }

  // Wall force (the obstacle term of lightsfm): exponential in the clearance, away from the
  // nearest obstacle. The distance field measures to occupied cell centres; half a cell less is
  // the distance to the cell's face.
  if (obstacles_ != nullptr) {
    const double centre_distance = obstacles_->distance(p.position);
    if (std::isfinite(centre_distance)) {
      const Eigen::Vector2d g = obstacles_->gradient(p.position);
      const double clearance = centre_distance - 0.5 * obstacles_->grid().resolution - p.radius;
      if (g.norm() > 1e-6)
        a += c.obstacle_weight * std::exp(-clearance / c.obstacle_sigma) * g.normalized();
    }
  }
  return a;
}

void Crowd::step_social(std::size_t i, Time t, double dt, const Eigen::Vector2d& acceleration) {
  const HumanSpec& h = specs_[i];
  PersonState& p = people_[i];
  // Semi-implicit Euler: the new velocity (capped) moves the person.
  p.velocity += acceleration * dt;
  const double cap = config_.max_speed_factor * h.speed;
  if (p.velocity.norm() > cap) p.velocity *= cap / p.velocity.norm();
  p.position += p.velocity * dt;
  if (p.arrived) return;
  while ((h.waypoints[next_waypoint_[i]] - p.position).norm() < config_.goal_tolerance) {
    if (next_waypoint_[i] + 1 == h.waypoints.size()) {
      p.arrived = true;
      p.arrival_time = t + dt;
      if (!h.remain_at_goal) {
        p.present = false;
        p.velocity.setZero();
      }
      return;
    }
    ++next_waypoint_[i];
  }
}

void Crowd::place_scripted(std::size_t i, Time t) {
  const HumanSpec& h = specs_[i];
  PersonState& p = people_[i];
  const double target = h.speed * std::max(t - h.start_time, 0.0);  // arc length by now
  double walked = 0.0;  // arc length at the start of the segment [from, to]
  Eigen::Vector2d from = h.start;
  for (const Eigen::Vector2d& to : h.waypoints) {
    const double length = (to - from).norm();
    if (target < walked + length) {
      const Eigen::Vector2d dir = (to - from) / length;
      p.position = from + (target - walked) * dir;
      p.velocity = t >= h.start_time ? Eigen::Vector2d(h.speed * dir) : Eigen::Vector2d::Zero();
      p.present = true;
      return;
    }
    walked += length;
    from = to;
  }
  // Past the end of the polyline: at the goal since start_time + length / speed.
  p.position = h.waypoints.back();
  p.velocity.setZero();
  p.present = h.remain_at_goal;
  p.arrived = true;
  p.arrival_time = h.start_time + walked / h.speed;
}

void Crowd::place_replay(std::size_t i, Time t) {
  const auto& samples = specs_[i].samples;
  PersonState& p = people_[i];
  const Time first = samples.front().first, last = samples.back().first;
  p.present = t >= first && t <= last;
  p.arrived = t >= last;
  p.arrival_time = p.arrived ? last + p.entry_delay : std::numeric_limits<double>::quiet_NaN();
  if (samples.size() == 1) {
    p.position = samples.front().second;
    p.velocity.setZero();
    return;
  }
  // The segment [k - 1, k] holding t; before the first and after the last sample the first
  // and last segment, clamped to their ends.
  const auto after = std::upper_bound(samples.begin(), samples.end(), t,
                                      [](Time s, const auto& sample) { return s < sample.first; });
  const std::size_t k = std::clamp<std::size_t>(after - samples.begin(), 1, samples.size() - 1);
  const auto& [t0, p0] = samples[k - 1];
  const auto& [t1, p1] = samples[k];
  p.position = p0 + std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) * (p1 - p0);
  p.velocity = p.present ? Eigen::Vector2d((p1 - p0) / (t1 - t0)) : Eigen::Vector2d::Zero();
}

void Crowd::step(Time t, double dt, const RobotDisc* robot) {
  const std::size_t count = specs_.size();
  // The wander advances for every walker every step (exact OU update for any dt), whatever
  // the walker is doing, so the draws never depend on the robot.
  const double keep = std::exp(-dt / config_.direction_noise_time);
  const double kick = config_.direction_noise * std::sqrt(1.0 - keep * keep);
  for (std::size_t i = 0; i < count; ++i) {
    if (specs_[i].model != HumanSpec::Model::kSocialForce) continue;
    direction_offset_[i] = keep * direction_offset_[i] + kick * rngs_[i].normal();
  }

  // Forces from the state at t for everyone, then everyone moves (synchronous update).
  std::vector<Eigen::Vector2d> acceleration(count, Eigen::Vector2d::Zero());
  std::vector<bool> moves(count, false);
  for (std::size_t i = 0; i < count; ++i) {
    const PersonState& p = people_[i];
    moves[i] =
        specs_[i].model == HumanSpec::Model::kSocialForce && p.present && t >= specs_[i].start_time;
    if (moves[i]) acceleration[i] = social_acceleration(i, robot);
  }

  for (std::size_t i = 0; i < count; ++i) {
    PersonState& p = people_[i];
    const Eigen::Vector2d before = p.position;
    const bool was_present = p.present;
    switch (specs_[i].model) {
      case HumanSpec::Model::kSocialForce:
        if (moves[i]) step_social(i, t, dt, acceleration[i]);
        break;
      case HumanSpec::Model::kScripted:
        place_scripted(i, t + dt);
        break;
      case HumanSpec::Model::kReplay:
        place_replay(i, t + dt - p.entry_delay);
        if (!was_present && p.present && robot != nullptr &&
            (p.position - robot->position).norm() < p.radius + robot->radius + config_.replay_entry_clearance) {
          p.entry_delay += dt;  // waits at the entry, not yet in the scene
          p.present = false;
          p.velocity.setZero();
        }
        break;
    }
    if (!was_present) continue;  // appearing is not walking
    const double walked = (p.position - before).norm();
    p.path_length += walked;
    gait_phase_[i] += 2.0 * M_PI * walked / kCycleLength;
    p.heading = heading_of(p.velocity, p.heading);
  }
}

std::vector<PersonBody> Crowd::bodies() const {
  std::vector<PersonBody> out;
  out.reserve(people_.size());
  for (std::size_t i = 0; i < people_.size(); ++i) {
    const PersonState& p = people_[i];
    PersonBody b;
    b.id = p.id;
    b.position = p.position;
    b.heading = p.heading;
    b.height = specs_[i].height;
    b.gait_phase = gait_phase_[i];
    b.stride = std::min(kStrideAtWalk * p.velocity.norm() / kWalkSpeed, kMaxStride);
    b.present = p.present;
    out.push_back(b);
  }
  return out;
}

}  // namespace stepaside::sim
