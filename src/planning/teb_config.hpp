#pragma once
// Configuration of the TimedElasticBand. Names and defaults follow teb_local_planner
// (teb_config.h, ../shared/reference/planning.md section 1.2) where they apply; the values
// changed for a Go1 say why. Weights are the diagonal of the information matrix, as in TEB: a
// residual e with weight w costs w e^2.

#include <string>

namespace stepaside::planning {

struct TebConfig {
  /// "omnidirectional": the quadruped model, body-frame vx, vy and wz each bounded, walking
  /// backward or sideways costs nothing extra (the paper's relaxed front-back constraint,
  /// section IV-C). "differential": TEB's standard model, vy = 0 through the non-holonomic term
  /// and backward motion penalised by the forward-drive term, for comparison.
  std::string kinematics = "omnidirectional";

  // Band. TEB: dt_ref 0.3 s, hysteresis 0.1 s. A Go1 walks 1 m/s, three times TEB's default
  // speed, so a finer step keeps poses (and obstacle checks) about 0.2 m apart.
  double dt_ref = 0.2;
  double dt_hysteresis = 0.07;
  int min_samples = 3;
  int max_samples = 100;  ///< TEB 500; more than 100 poses would not fit a 5 ms cycle
  int no_inner_iterations = 5;
  int no_outer_iterations = 4;
  /// Levenberg-Marquardt's first trust region. Ceres' default (1e4, nearly Gauss-Newton) jumps
  /// across the hinges of the bounds and had every step of a cycle rejected; g2o, which TEB
  /// uses, starts with a damping scaled to the problem instead.
  double initial_trust_region_radius = 1.0;
  /// Smallest damping Levenberg-Marquardt puts on a parameter. Ceres scales its damping by each
  /// parameter's own curvature (1e-6 at least), and a heading or time step that no active term
  /// touches (every bound inside its hinge) then gets almost none: the step swings it by
  /// radians, lands across a dozen hinges and is rejected, and the band stalls. At 0.1 it still
  /// did, behind a goal that moves on along the path each cycle: the last segment grows with
  /// its time step fixed, every step of every round was rejected (cost unchanged) in 20% of the
  /// solves of non_yielding (seed 1, truth perception), the band froze for 4 s and the robot
  /// rocked in place 1 m short of its goal. At 1.0 one solve in 1200 stalled there.
  double min_lm_diagonal = 1.0;
  /// A new goal farther than this from the band's end discards the warm start (TEB's
  /// force_reinit_new_goal_dist).
  double force_reinit_new_goal_dist = 1.0;

  // Limits. TEB's 0.4 / 0.2 m/s and 0.3 rad/s suit a slow wheeled base. These are at most two
  // thirds of the simulated Go1's (sim::BaseLimits) so the lagged base can track the band. The
  // sideways ones are the full two thirds: stepping aside is how the robot leaves the way of
  // someone walking up from behind (docs/planning.md, "While the base speeds up, the band
  // starts at the last command").
  double max_vel_x = 1.0;            ///< m/s forward
  double max_vel_x_backwards = 0.8;  ///< m/s backward (positive)
  double max_vel_y = 0.65;           ///< m/s sideways; unused by the differential model
  double max_vel_theta = 1.5;        ///< rad/s
  double acc_lim_x = 1.0;            ///< m/s^2 (TEB 0.5)
  double acc_lim_y = 1.0;            ///< m/s^2
  double acc_lim_theta = 2.0;        ///< rad/s^2 (TEB 0.5)
  double penalty_epsilon = 0.05;     ///< safety margin inside every bound (TEB)
  /// While the base speeds up toward the last command (per axis: same sign, larger), the band
  /// starts at that command instead of teb_local_planner's measured velocity. The base follows
  /// a command with a lag (sim::BaseLimits::tau 0.2 s; a Go1's gait controller alike), so each
  /// cycle's band began where the base lagged behind, its first segment one acceleration step
  /// above that, and the robot sped up at about half its limits: stepping aside from someone
  /// walking up from behind, it went sideways at 0.2 m/s or less for 1.3 s and was walked into
  /// (crowd_replay, full perception, bench seed 21). Slowing down, the measured velocity is the
  /// higher one, and the band brakes from it: the base has not come down to the command yet.
  bool start_from_command = true;

  // Static obstacles, with the robot as a row of circles on its body axis (teb_obstacle_term.hpp),
  // each distance from the circles' surface (TEB). The Go1's 0.65 x 0.30 m trunk in four circles
  // of radius 0.17 m, which stick out 0.02 m beyond its sides. With TEB's two (0.22 m, 0.07 m
  // beyond the sides) the band, held min_obstacle_dist + penalty_epsilon from a wall, kept the
  // robot's side 0.16 m from it, and in the 2.2 m corridor that came off the passing person's
  // clearance (docs/planning.md).
  double footprint_length = 0.65;  ///< m
  double footprint_width = 0.30;   ///< m
  int footprint_circles = 4;
  /// Half a 0.05 m map cell (the field measures to cell centres) and 1.5 cm; the band keeps
  /// penalty_epsilon more.
  double min_obstacle_dist = 0.04;
  /// TEB 0.6 m for its point robot. Here 0.04 m beyond min_obstacle_dist: in the 2.2 m corridor
  /// a wider band held the robot 0.1 m further from the wall than the avoidance point, and that
  /// 0.1 m came off the passing person's clearance (corridor_single, bench seeds 1-4: min
  /// clearance 0.41-0.51 m with 0.18 m here, 0.44-0.56 m with 0.08 m; no wall contact in the suite).
  double inflation_dist = 0.08;

  // People (TEB's dynamic obstacles, at each pose's own time stamp along the band).
  /// Robot centre to person centre: the Go1's 0.36 m plus a 0.25 m body and 0.09 m of margin.
  double min_person_dist = 0.7;
  /// Below this the band pays a little (TEB dynamic_obstacle_inflation_dist 0.6 m, measured from
  /// the obstacle's surface there; 1.2 m from the centre is a personal-space margin).
  double person_inflation_dist = 1.2;
  /// The prediction's uncertainty widens a person by this many standard deviations along the
  /// line to the pose.
  double person_uncertainty_sigmas = 1.0;
  /// Pose-person pairs farther apart than this when the problem is built get no term (they
  /// cannot come into range within one outer iteration's few steps).
  double person_cutoff_dist = 4.0;
  /// Seconds past the end of a moving person's prediction that its last velocity is still
  /// trusted; band poses later than that keep no distance from the person (predicted_until()).
  double person_prediction_extension = 0.0;

  // Global path.
  /// Via-points every this many metres along the given path (TEB global_plan_viapoint_sep,
  /// which is off by default there; here a path is only given when there is one to follow).
  double viapoint_separation = 1.0;

  // Weights (TEB defaults).
  double weight_max_vel_x = 2.0;
  double weight_max_vel_y = 2.0;
  double weight_max_vel_theta = 1.0;
  double weight_acc_lim_x = 1.0;
  double weight_acc_lim_y = 1.0;
  double weight_acc_lim_theta = 1.0;
  double weight_kinematics_nh = 1000.0;
  double weight_kinematics_forward_drive = 1.0;
  double weight_optimaltime = 1.0;
  /// Omnidirectional model only (not in TEB): the squared yaw rate's cost (teb_terms.hpp
  /// TurningTerm), which keeps headings from drifting where no bound holds them.
  double weight_turning = 1.0;
  double weight_obstacle = 50.0;
  double weight_inflation = 0.1;
  double weight_dynamic_obstacle = 50.0;
  double weight_dynamic_obstacle_inflation = 0.1;
  double weight_viapoint = 1.0;
  /// Obstacle weights are multiplied by this after every outer iteration (TEB).
  double weight_adapt_factor = 2.0;

  // Control.
  /// The command holds for this long (one LiDAR frame): its change from the measured velocity
  /// is limited to what the acceleration limits allow in that time.
  double control_period = 0.1;
  /// The base follows a command with this lag (the Go1 and the simulated base: a first-order
  /// lag of 0.2 s), so the command is the band's velocity this far ahead of the middle of the
  /// control period: a base that needs tau to reach a velocity then moves as the band does.
  /// Commanded the band's first segment, the base still moved at the speed it had while the band
  /// braked, and a sideways step at 0.6 m/s carried the robot 0.13 m past its avoidance point,
  /// toward the corridor's wall (corridor_multi, bench seed 20). 0: the first segment's velocity
  /// (TEB).
  double command_lead = 0.2;
  /// The goal counts as reached within these (TEB 0.2 m / 0.2 rad; a Go1 stops precisely).
  /// Half of what regaining the remembered pose needs (0.1 m and 5 deg, issue 7), so that the
  /// base's lag when it stops does not carry it back outside.
  double xy_goal_tolerance = 0.05;
  double yaw_goal_tolerance = 0.045;

  // Robustness.
  /// Also optimise bands passing the nearest obstacle or person on its other side when the band
  /// comes within this margin of min_obstacle_dist (min_person_dist) of it (TEB's homotopy class
  /// planning, restricted to the one obstacle that matters; TEB explores up to 5 classes in
  /// parallel threads, which users find too slow).
  double homotopy_trigger_margin = 0.5;
  /// A detour band starts through a point this far beyond min_obstacle_dist (min_person_dist).
  double homotopy_detour_margin = 0.15;
  /// How far a detour may swing out sideways to find room beside that obstacle, m.
  double homotopy_max_offset = 3.0;
  /// A band of another class replaces the current one only when its cost is below this
  /// fraction of the current band's (TEB selection_cost_hysteresis; < 1 damps the left-right
  /// oscillation TEB users report).
  double selection_cost_hysteresis = 0.9;
  /// Seconds of band cost per m^2 of squared violation of min_obstacle_dist / min_person_dist
  /// when candidates are compared (TEB selection_obst_cost_scale).
  double selection_obst_cost_scale = 100.0;
  /// The first poses checked against the costmap before a band is used (TEB).
  int feasibility_check_no_poses = 5;
  /// A checked pose's footprint circles must be this far from static obstacles, or, for a robot
  /// that already stands closer, come no closer than it is. 0.22 m from the circles' centres, as
  /// TEB's two circles' radius was: the four stick out 0.02 m beyond the trunk's sides, and with
  /// 0.05 m more its sides stay clear of a wall whose cell centre lies half a cell inside it.
  double feasibility_min_obstacle_dist = 0.05;
  /// ... and this far from each predicted person (robot radius plus a person's body).
  double feasibility_min_person_dist = 0.6;
  /// With no feasible band and someone predicted to come within min_person_dist, constant
  /// velocities are rolled out this long and the one keeping farthest from the people is taken
  /// instead of braking (escape_velocity.hpp). 3 s, the predictions' horizon: over 1.5 s,
  /// backing away from a person walking at the robot looked best, and they caught up with it.
  /// 0 brakes as teb_local_planner does.
  double escape_horizon = 3.0;
  /// Directions tried (evenly around the robot; the differential model tries ahead and back).
  int escape_directions = 16;
  /// An escape must keep the nearest person this much farther than braking, m.
  double escape_min_gain = 0.1;

  template <class V>
  void visit(V& v) {
    v("kinematics", kinematics, "\"omnidirectional\" (relaxed front-back) or \"differential\"");
    v("dt_ref", dt_ref, "desired time between band poses, s");
    v("dt_hysteresis", dt_hysteresis, "band resizing hysteresis around dt_ref, s");
    v("min_samples", min_samples, "fewest band poses");
    v("max_samples", max_samples, "most band poses");
    v("no_inner_iterations", no_inner_iterations, "solver iterations per outer iteration");
    v("no_outer_iterations", no_outer_iterations, "resize-and-solve rounds per cycle");
    v("initial_trust_region_radius", initial_trust_region_radius, "first Levenberg-Marquardt trust region");
    v("min_lm_diagonal", min_lm_diagonal, "smallest Levenberg-Marquardt damping per parameter");
    v("force_reinit_new_goal_dist", force_reinit_new_goal_dist, "goal jump that restarts the band, m");
    v("max_vel_x", max_vel_x, "forward speed limit, m/s");
    v("max_vel_x_backwards", max_vel_x_backwards, "backward speed limit (positive), m/s");
    v("max_vel_y", max_vel_y, "sideways speed limit (omnidirectional), m/s");
    v("max_vel_theta", max_vel_theta, "yaw rate limit, rad/s");
    v("acc_lim_x", acc_lim_x, "forward/backward acceleration limit, m/s^2");
    v("acc_lim_y", acc_lim_y, "sideways acceleration limit (omnidirectional), m/s^2");
    v("acc_lim_theta", acc_lim_theta, "yaw acceleration limit, rad/s^2");
    v("penalty_epsilon", penalty_epsilon, "margin inside every bound");
    v("start_from_command", start_from_command,
      "while the base speeds up toward the last command, the band starts at it (the base lags it) instead of at the "
      "measured velocity");
    v("footprint_length", footprint_length, "length of the rectangle the footprint circles cover, m");
    v("footprint_width", footprint_width, "width of the rectangle the footprint circles cover, m");
    v("footprint_circles", footprint_circles, "equal circles along the body axis that cover the footprint");
    v("min_obstacle_dist", min_obstacle_dist, "minimum distance of the footprint circles to obstacles, m");
    v("inflation_dist", inflation_dist, "distance of the footprint circles below which obstacles cost a little, m");
    v("min_person_dist", min_person_dist, "minimum robot-person centre distance along the band, m");
    v("person_inflation_dist", person_inflation_dist, "distance below which people cost a little, m");
    v("person_uncertainty_sigmas", person_uncertainty_sigmas, "standard deviations a prediction widens a person");
    v("person_cutoff_dist", person_cutoff_dist, "pose-person distance beyond which no term is added, m");
    v("person_prediction_extension", person_prediction_extension,
      "time past a moving person's last predicted sample that the band still avoids them, s");
    v("viapoint_separation", viapoint_separation, "via-point spacing along the global path, m");
    v("weight_max_vel_x", weight_max_vel_x, "weight of the vx limit");
    v("weight_max_vel_y", weight_max_vel_y, "weight of the vy limit");
    v("weight_max_vel_theta", weight_max_vel_theta, "weight of the yaw rate limit");
    v("weight_acc_lim_x", weight_acc_lim_x, "weight of the x acceleration limit");
    v("weight_acc_lim_y", weight_acc_lim_y, "weight of the y acceleration limit");
    v("weight_acc_lim_theta", weight_acc_lim_theta, "weight of the yaw acceleration limit");
    v("weight_kinematics_nh", weight_kinematics_nh, "weight of the non-holonomic term (differential)");
    v("weight_kinematics_forward_drive", weight_kinematics_forward_drive,
      "weight of the backward-motion penalty (differential)");
    v("weight_optimaltime", weight_optimaltime, "weight of the total time");
    v("weight_turning", weight_turning, "weight of the squared yaw rate (omnidirectional model)");
    v("weight_obstacle", weight_obstacle, "weight of the min_obstacle_dist hinge");
    v("weight_inflation", weight_inflation, "weight of the inflation_dist hinge");
    v("weight_dynamic_obstacle", weight_dynamic_obstacle, "weight of the min_person_dist hinge");
    v("weight_dynamic_obstacle_inflation", weight_dynamic_obstacle_inflation,
      "weight of the person_inflation_dist hinge");
    v("weight_viapoint", weight_viapoint, "weight of the pull toward each via-point");
    v("weight_adapt_factor", weight_adapt_factor, "obstacle weight growth per outer iteration");
    v("control_period", control_period, "time one command holds, s");
    v("command_lead", command_lead,
      "the command is the band's velocity this long after the middle of the control period (the base's lag), s");
    v("xy_goal_tolerance", xy_goal_tolerance, "distance at which the goal counts as reached, m");
    v("yaw_goal_tolerance", yaw_goal_tolerance, "heading error at which the goal counts as reached, rad");
    v("homotopy_trigger_margin", homotopy_trigger_margin,
      "clearance margin below which bands on the nearest obstacle's other side are tried, m");
    v("homotopy_detour_margin", homotopy_detour_margin, "clearance margin of a detour band's start point, m");
    v("homotopy_max_offset", homotopy_max_offset, "farthest sideways swing of a detour band, m");
    v("selection_cost_hysteresis", selection_cost_hysteresis, "cost fraction a new class must beat");
    v("selection_obst_cost_scale", selection_obst_cost_scale, "selection cost per m^2 of clearance violation, s");
    v("feasibility_check_no_poses", feasibility_check_no_poses, "leading poses checked before a band is used");
    v("feasibility_min_obstacle_dist", feasibility_min_obstacle_dist, "clearance each footprint circle of a checked pose needs, m");
    v("feasibility_min_person_dist", feasibility_min_person_dist, "person clearance a checked pose needs, m");
    v("escape_horizon", escape_horizon,
      "with no feasible band, how long escape velocities are rolled out (0: brake to a stop), s");
    v("escape_directions", escape_directions, "directions an escape tries");
    v("escape_min_gain", escape_min_gain, "how much farther from the people an escape must keep than braking, m");
  }
};

}  // namespace stepaside::planning
