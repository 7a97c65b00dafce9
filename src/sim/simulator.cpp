#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/random.hpp"

namespace stepaside::sim {

namespace {

std::int64_t steps_for(double seconds, double step) { return std::llround(seconds / step); }

}  // namespace

Simulator::Simulator(const Scenario& scenario, const SimOptions& options)
    : scenario_(scenario),
      options_(options),
      world_(scenario.world.map, scenario.world.wall_height, scenario.world.boxes,
             scenario.world.cylinders, scenario.world.ceiling_height),
      crowd_(scenario.humans, &world_.distance_field(), scenario.social_force,
             derive_seed(scenario.seed, "crowd")),
      min_clearance_(std::numeric_limits<double>::infinity()) {
  const double dt = scenario.sim.physics_step;
  end_step_ = steps_for(scenario.duration, dt);
  steps_per_crowd_ = static_cast<int>(steps_for(scenario.sim.crowd_step, dt));
  frame_steps_ = std::max<std::int64_t>(1, steps_for(1.0 / scenario.lidar.frame_rate, dt));
  imu_every_ = std::max<std::int64_t>(1, steps_for(1.0 / scenario.imu.rate, dt));
  in_contact_.assign(scenario.humans.size(), false);
  if (options.robot_present) {
    base_.emplace(scenario.robot.limits, scenario.robot.gait, scenario.robot.start, 0.0);
    if (options.sensors) {
      lidar_.emplace(scenario.lidar, derive_seed(scenario.seed, "lidar"));
      const Pose3 T_base_imu = lidar_->T_base_lidar() * Pose3(Eigen::Quaterniond::Identity(), scenario.imu.lidar_to_imu);
      imu_.emplace(scenario.imu, T_base_imu, derive_seed(scenario.seed, "imu"));
    }
  }
  bodies_t1_ = crowd_.bodies();
  frame_.stamp = 0.0;
  check_collisions();
}

Time Simulator::time() const { return static_cast<double>(step_) * scenario_.sim.physics_step; }

const SensorData& Simulator::advance(const Command& cmd) {
  out_.lidar_frames.clear();
  out_.imu.clear();
  out_.truth_poses.clear();
  if (base_) base_->set_command(cmd);
  const std::int64_t period_end = std::min(end_step_, (step_ / frame_steps_ + 1) * frame_steps_);
  while (step_ < period_end) {
    const int sub = static_cast<int>(step_ % steps_per_crowd_);
    if (sub == 0) crowd_step();
    physics_step(static_cast<std::size_t>(sub));
    if (step_ % frame_steps_ == 0 && lidar_) {
      out_.lidar_frames.push_back(std::move(frame_));
      frame_ = PointFrame{};
      frame_.stamp = time();
    }
  }
  out_.time = time();
  out_.truth = truth();
  return out_;
}

void Simulator::crowd_step() {
  // People move from t to t + crowd_step seeing the robot where it is now; the LiDAR then
  // interpolates them between the two snapshots.
  bodies_t0_ = bodies_t1_;
  RobotDisc disc;
  const RobotDisc* robot = nullptr;
  if (base_) {
    const Pose2 p = base_->planar_pose();
    const Command v = base_->velocity();
    disc.position = p.t;
    disc.velocity = p.rotation() * Eigen::Vector2d(v.vx, v.vy);
    disc.radius = 0.5 * scenario_.robot.footprint.x();
    robot = &disc;
  }
  crowd_.step(time(), scenario_.sim.crowd_step, robot);
  bodies_t1_ = crowd_.bodies();
}

void Simulator::physics_step(std::size_t sub) {
  const double dt = scenario_.sim.physics_step;
  const Time t0 = time();
  Pose3 T_world_lidar_t0;
  if (lidar_) T_world_lidar_t0 = base_->state().T_world_base * lidar_->T_base_lidar();
  if (base_) base_->step(dt);
  ++step_;
  if (lidar_) {
    const Pose3 T_world_lidar_t1 = base_->state().T_world_base * lidar_->T_base_lidar();
    const double s0 = static_cast<double>(sub) / steps_per_crowd_;
    const double s1 = static_cast<double>(sub + 1) / steps_per_crowd_;
    step_t0_.resize(bodies_t0_.size());
    step_t1_.resize(bodies_t0_.size());
    for (std::size_t i = 0; i < bodies_t0_.size(); ++i) {
      step_t0_[i] = interpolate(bodies_t0_[i], bodies_t1_[i], s0);
      step_t1_[i] = interpolate(bodies_t0_[i], bodies_t1_[i], s1);
    }
    const LidarScene scene{&world_, t0, time(), &step_t0_, &step_t1_};
    lidar_->scan(scene, T_world_lidar_t0, T_world_lidar_t1, frame_);
  }
  if (imu_ && step_ % imu_every_ == 0) {
    const KinematicState state = base_->state();
    out_.imu.push_back(imu_->measure(state));
    out_.truth_poses.push_back({state.t, state.T_world_base});
  }
  if (step_ % steps_per_crowd_ == 0) check_collisions();
}

double Simulator::footprint_clearance(const Pose2& base, const Eigen::Vector2d& p, double radius) const {
  // Distance from the disc centre to the footprint rectangle, minus the disc radius.
  const Eigen::Vector2d local = base.inverse() * p;
  const Eigen::Vector2d half = 0.5 * scenario_.robot.footprint;
  const Eigen::Vector2d outside = (local.cwiseAbs() - half).cwiseMax(0.0);
  const double inside = std::min(0.0, (local.cwiseAbs() - half).maxCoeff());
  return outside.norm() + inside - radius;
}

double Simulator::static_clearance(const Pose2& base) const {
  // Walls are the faces of occupied cells: half a cell from the centres the field measures to.
  const DistanceField& field = world_.distance_field();
  const double res = field.grid().empty() ? 0.05 : field.grid().resolution;
  const Eigen::Vector2d half = 0.5 * scenario_.robot.footprint;
  double best = std::numeric_limits<double>::infinity();
  const int n = std::max(2, static_cast<int>(std::ceil(2.0 * half.maxCoeff() / res)));
  for (int i = 0; i <= n; ++i) {
    const double s = -1.0 + 2.0 * i / n;
    for (const Eigen::Vector2d& q : {Eigen::Vector2d(s * half.x(), half.y()), Eigen::Vector2d(s * half.x(), -half.y()),
                                     Eigen::Vector2d(half.x(), s * half.y()), Eigen::Vector2d(-half.x(), s * half.y())})
      best = std::min(best, field.distance(base * q) - 0.5 * res);
  }
  return best;
}

double Simulator::static_clearance() const {
  return base_ ? static_clearance(base_->planar_pose()) : std::numeric_limits<double>::infinity();
}

std::vector<double> Simulator::person_clearances() const {
  std::vector<double> out(crowd_.people().size(), std::numeric_limits<double>::infinity());
  if (!base_) return out;
  const Pose2 pose = base_->planar_pose();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const PersonState& p = crowd_.people()[i];
    if (p.present) out[i] = footprint_clearance(pose, p.position, p.radius);
  }
  return out;
}

void Simulator::check_collisions() {
  if (!base_) return;
  const std::vector<double> gaps = person_clearances();
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    min_clearance_ = std::min(min_clearance_, gaps[i]);
    const bool contact = gaps[i] < 0.0;
    if (contact && !in_contact_[i])
      collisions_.push_back({CollisionEvent::Kind::kPerson, time(), crowd_.people()[i].id, crowd_.people()[i].position});
    in_contact_[i] = contact;
  }
  const Pose2 pose = base_->planar_pose();
  const bool contact = static_clearance(pose) < 0.0;
  if (contact && !static_contact_) collisions_.push_back({CollisionEvent::Kind::kStatic, time(), 0, pose.t});
  static_contact_ = contact;
}

GroundTruth Simulator::truth() const {
  GroundTruth g;
  g.t = time();
  if (base_) {
    g.T_world_base = base_->state().T_world_base;
    g.base = base_->planar_pose();
    g.velocity = base_->velocity();
  }
  g.people = crowd_.people();
  return g;
}

}  // namespace stepaside::sim
