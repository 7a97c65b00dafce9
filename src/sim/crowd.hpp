#pragma once
// The people in a scenario: social-force walkers that go to their goals and react to each other,
// to walls and to the robot (Helbing & Molnar 1995 driving term, Moussaid et al. 2009
// interaction force, as in pedsim/lightsfm; parameters in docs/simulator.md); scripted walkers
// that follow their path and react to nothing (the person who does not yield); and replays of
// recorded trajectories, interpolated in time.
//
// Randomness: each social-force walker has its own random stream (derived from the seed and its
// id) and draws from it exactly once per step whatever happens around it, so a run without the
// robot (the counterfactual) draws the same numbers as the run with it.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "core/random.hpp"
#include "core/time.hpp"
#include "sim/person_body.hpp"

namespace stepaside::sim {

struct SocialForceConfig {
  // The social weight is pedsim_ros's force_social and PySocialForce's social factor (5.1),
  // with the plain Helbing-Molnar driving term (weight 1). lightsfm's pair (desired 2.0,
  // social 2.1) lets the pull to the goal beat the push of a person at contact, and walkers
  // then ran into each other in crossing tests.
  double tau = 0.5;               ///< s, relaxation time of the driving term
  double desired_weight = 1.0;    ///< weight of the driving force
  double social_weight = 5.1;     ///< m/s^2, weight of the person-person force (Moussaid A)
  double lambda = 2.0;            ///< Moussaid: weight of the relative velocity in I
  double gamma = 0.35;            ///< Moussaid: B = gamma * |I|
  double n = 2.0;                 ///< Moussaid: angular width of the turn term
  double n_prime = 3.0;           ///< Moussaid: angular width of the speed term
  double body_weight = 25.0;      ///< m/s^2, short-range body repulsion (Helbing 2000 A/m)
  double body_sigma = 0.08;       ///< m, its range (Helbing 2000 B)
  double obstacle_weight = 10.0;  ///< weight of the wall force (forceFactorObstacle)
  double obstacle_sigma = 0.2;    ///< m, range of the wall force
  double robot_weight = 5.1;      ///< the robot repels people like a person of its radius
  double max_speed_factor = 1.3;  ///< speed cap as a multiple of the preferred speed
  double goal_tolerance = 0.3;    ///< m, a waypoint counts as reached within this distance
  /// rad, standard deviation of a slow random wander of the desired direction (an
  /// Ornstein-Uhlenbeck process), so that people do not walk perfectly straight lines and
  /// perfectly symmetric encounters do not deadlock. Small: over a 10 m walk the largest
  /// offset from the straight line is typically 0.08 m (0.2 m at worst in 200 seeds).
  double direction_noise = 0.03;
  double direction_noise_time = 1.0;  ///< s, correlation time of that wander
  /// m. A replayed person follows their recorded path and reacts to nothing, but does not step
  /// into the scene onto the robot: where their discs would be closer than this at the
  /// recorded entry, the person waits there (their whole path later by the wait) until the
  /// robot is clear, as someone leaving a doorway would. Without it a recording's entries
  /// (a shop door on a sidewalk) put people inside the robot with no time to react.
  double replay_entry_clearance = 0.5;

  template <class V>
  void visit(V& v) {
    v("tau", tau, "relaxation time of the driving term, s");
    v("desired_weight", desired_weight, "weight of the driving force");
    v("social_weight", social_weight, "weight of the person-person interaction force");
    v("lambda", lambda, "weight of relative velocity in the interaction vector");
    v("gamma", gamma, "interaction range scale: B = gamma * |I|");
    v("n", n, "angular width of the turning term");
    v("n_prime", n_prime, "angular width of the deceleration term");
    v("body_weight", body_weight, "short-range body repulsion between people at contact, m/s^2");
    v("body_sigma", body_sigma, "range of the body repulsion, m");
    v("obstacle_weight", obstacle_weight, "weight of the wall force");
    v("obstacle_sigma", obstacle_sigma, "range of the wall force, m");
    v("robot_weight", robot_weight, "weight of the robot's interaction force on people");
    v("max_speed_factor", max_speed_factor, "speed cap as a multiple of the preferred speed");
    v("goal_tolerance", goal_tolerance, "distance at which a waypoint counts as reached, m");
    v("direction_noise", direction_noise,
      "standard deviation of the random wander of the desired direction, rad");
    v("direction_noise_time", direction_noise_time, "correlation time of that wander, s");
    v("replay_entry_clearance", replay_entry_clearance,
      "a replayed person steps into the scene only with this gap between their disc and the robot's, else waits, m");
  }
};

/// One person of a scenario, as the scenario loader resolved it.
struct HumanSpec {
  enum class Model { kSocialForce, kScripted, kReplay };
  Model model = Model::kSocialForce;
  std::int32_t id = 1;   ///< 1-based, unique in the scenario
  double height = 1.75;  ///< m
  double radius = 0.25;  ///< m, footprint for collisions and social force
  // kSocialForce and kScripted:
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> waypoints;  ///< the last one is the goal
  double speed = 1.3;                      ///< preferred walking speed, m/s
  double start_time = 0.0;                 ///< s; stands at `start` until then
  bool remain_at_goal = false;             ///< stay standing at the goal (else leave the scene)
  // kReplay: positions at times (already in the scenario's frame and clock), linearly
  // interpolated; the person is in the scene only between the first and last sample.
  std::vector<std::pair<Time, Eigen::Vector2d>> samples;
};

/// What the simulator knows about a person at an instant.
struct PersonState {
  std::int32_t id = 1;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double heading = 0.0;
  double radius = 0.25;
  bool present = false;  ///< in the scene now (not yet started counts as present, standing)
  bool arrived = false;  ///< reached the goal (or the replay ended)
  double entry_delay = 0.0;  ///< s a replayed person waited to step in clear of the robot
  Time arrival_time = std::numeric_limits<double>::quiet_NaN();
  double path_length = 0.0;  ///< m walked so far
};

/// The robot as people see it: a disc that moves.
struct RobotDisc {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double radius = 0.4;
};

class Crowd {
 public:
  /// `obstacles`: distance to static obstacles (walls, boxes, pillars) for the wall force; may
  /// be null (open floor). It must outlive the crowd. Throws std::invalid_argument for a walker
  /// without waypoints or with a non-positive speed or radius, or a replay whose sample times
  /// are empty or not strictly increasing.
  Crowd(std::vector<HumanSpec> humans, const DistanceField* obstacles,
        const SocialForceConfig& config, std::uint64_t seed);

  /// Advances every person from t to t + dt. `robot` is null when the robot is absent
  /// (the counterfactual run) or invisible to people; a replayed person then enters on time. A social-force walker starts walking at
  /// the first step with t >= start_time.
  void step(Time t, double dt, const RobotDisc* robot);

  /// The state at time 0 after construction, at t + dt after step(t, dt).
  const std::vector<PersonState>& people() const { return people_; }
  /// Shapes for the LiDAR, one per person in people() order (absent people flagged).
  std::vector<PersonBody> bodies() const;

 private:
  Eigen::Vector2d social_acceleration(std::size_t i, const RobotDisc* robot) const;
  void step_social(std::size_t i, Time t, double dt, const Eigen::Vector2d& acceleration);
  void place_scripted(std::size_t i, Time t);
  void place_replay(std::size_t i, Time t);

  std::vector<HumanSpec> specs_;
  const DistanceField* obstacles_;
  SocialForceConfig config_;
  std::vector<Rng> rngs_;  ///< one stream per person (used by social-force walkers)
  std::vector<PersonState> people_;
  std::vector<std::size_t> next_waypoint_;  ///< index into waypoints of the current target
  std::vector<double> gait_phase_;          ///< rad, unwrapped
  std::vector<double> direction_offset_;    ///< rad, current wander of the desired direction
};

}  // namespace stepaside::sim
