#pragma once
// Configuration of the ORCA baseline controller (orca.hpp, orca_planner.hpp). The ORCA
// parameters follow CrowdNav's ORCA policy (../shared/reference/planning.md section 2.1: time
// horizons 5 s, neighbour distance 10 m, 10 neighbours, speed 1 m/s), which is the baseline the
// social-navigation literature reports; the robot's geometry is the Go1's.

namespace stepaside::planning {

struct OrcaConfig {
  // Velocity obstacles (van den Berg et al. 2011, section 4).
  /// tau for people: velocities that collide within this time are excluded (CrowdNav 5 s).
  double time_horizon = 5.0;
  /// tau for static obstacles (CrowdNav 5 s).
  double time_horizon_obstacles = 5.0;
  /// The robot as a disc: the Go1's circumscribed radius (ORCA needs one disc; the TEB covers the
  /// trunk with a row of smaller circles, TebConfig footprint_circles).
  double robot_radius = 0.36;
  /// A person as a disc (CrowdNav's human radius, LocalCostmapConfig person_radius).
  double person_radius = 0.3;
  /// Added to every combined radius so that a velocity on the boundary of a velocity obstacle
  /// still leaves a gap (CrowdNav inflates each radius by 0.01 m; a walking person sways more).
  double safety_margin = 0.05;
  /// Share of the avoidance the robot takes on for a person who is assumed to reciprocate
  /// (the paper's 1/2 u, eq. for ORCA_A|B); static obstacles always get all of it (1).
  double responsibility = 0.5;
  /// Only people within this distance are considered (CrowdNav neighbor_dist 10 m) ...
  double neighbour_distance = 10.0;
  /// ... and of those the nearest this many (CrowdNav max_neighbors 10).
  int max_neighbours = 10;
  /// Speed disc of the linear program, m/s (TebConfig max_vel_x: the Go1's usable speed).
  double max_speed = 1.0;
  /// The constraints are added to the incremental linear program in an order drawn from this
  /// seed (the randomised algorithm's expected linear time), the same order every call.
  int seed = 1;

  // Static obstacles taken from the local costmap (orca_planner.hpp).
  /// The occupied cells around the robot are reduced to the nearest one in each of this many
  /// equal angular sectors: a wall at 1 m then gives points 0.17 m apart, much closer than the
  /// robot's diameter, so the robot cannot slip between them, and the program stays small.
  int obstacle_sectors = 48;

  // Toward the goal.
  /// The preferred velocity points at the goal at max_speed and slows linearly within this
  /// distance of it, so the robot arrives instead of overshooting.
  double goal_slowdown_distance = 1.0;
  /// Farther than this from the goal the robot faces the way to the goal (walking sideways
  /// around people as needed); closer, it turns to the goal's own heading.
  double face_goal_distance = 0.5;
  /// Yaw rate per radian of heading error, 1/s (within TebConfig max_vel_theta).
  double heading_gain = 1.5;

  template <class V>
  void visit(V& v) {
    v("time_horizon", time_horizon, "time horizon of the velocity obstacles of people, s");
    v("time_horizon_obstacles", time_horizon_obstacles, "time horizon of the velocity obstacles of static obstacles, s");
    v("robot_radius", robot_radius, "radius of the robot's disc, m");
    v("person_radius", person_radius, "radius of a person's disc, m");
    v("safety_margin", safety_margin, "added to every combined radius, m");
    v("responsibility", responsibility, "share of the avoidance the robot takes on for a person (0.5: reciprocal)");
    v("neighbour_distance", neighbour_distance, "people farther than this are ignored, m");
    v("max_neighbours", max_neighbours, "most people considered (the nearest)");
    v("max_speed", max_speed, "radius of the speed disc, m/s");
    v("seed", seed, "seed of the constraint order of the randomised linear program");
    v("obstacle_sectors", obstacle_sectors, "angular sectors; the nearest occupied cell of each is an obstacle");
    v("goal_slowdown_distance", goal_slowdown_distance, "the preferred speed falls linearly within this of the goal, m");
    v("face_goal_distance", face_goal_distance, "closer than this the robot turns to the goal's heading, m");
    v("heading_gain", heading_gain, "yaw rate per radian of heading error, 1/s");
  }
};

}  // namespace stepaside::planning
