#include "pipeline/full_perception.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string>

#include "pipeline/pipeline.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace stepaside::pipeline {
namespace {

// The paper's first experiment, shortened: the robot stands at the origin of the hall and one
// person walks at 1.3 m/s straight at it from x = 6 m, starting at t = 2 s. The simulator runs
// once; every test replays its sensor data (the robot never moves, so commands do not matter).
struct Recording {
  sim::Scenario scenario;
  std::vector<sim::SensorData> periods;
};

const Recording& recording() {
  static const Recording r = [] {
    Recording rec;
    rec.scenario = sim::load_scenario(std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios" / "stationary_single.yaml");
    rec.scenario.duration = 5.5;  // the person is then 1.5 m from the robot
    sim::Simulator sim(rec.scenario);
    while (!sim.done()) rec.periods.push_back(sim.advance({}));
    return rec;
  }();
  return r;
}

Pose3 start_pose(const sim::Scenario& sc) { return Pose3::from_pose2(sc.robot.start, sc.robot.gait.body_height); }

// The true person at time t, from the period that ends at or after it.
std::optional<sim::PersonState> person_at(const Recording& rec, Time t) {
  for (const sim::SensorData& d : rec.periods) {
    if (d.time + 1e-9 < t) continue;
    for (const sim::PersonState& p : d.truth.people) {
      if (!p.present) continue;
      sim::PersonState at = p;
      at.position -= (d.time - t) * p.velocity;
      return at;
    }
    return std::nullopt;
  }
  return std::nullopt;
}

// The true base pose at the IMU sample of the period nearest t.
Pose3 true_pose(const sim::SensorData& d, Time t) {
  Pose3 best = d.truth.T_world_base;
  double best_dt = std::abs(d.time - t);
  for (const StampedPose& s : d.truth_poses)
    if (std::abs(s.t - t) < best_dt) best_dt = std::abs(s.t - t), best = s.pose;
  return best;
}

TEST(FullPerception, TracksThePersonWalkingAtTheStandingRobotWithOneIdAndKeepsThePose) {
  const Recording& rec = recording();
  FullPerception fp(PipelineConfig{}, 7.0);
  fp.set_initial_pose(start_pose(rec.scenario), 0.0);
  std::vector<PersonObservation> seen;
  double worst_pose_error = 0.0;
  for (const sim::SensorData& d : rec.periods) {
    for (const ImuSample& s : d.imu) EXPECT_TRUE(fp.push_imu(s));
    for (const PointFrame& f : d.lidar_frames) EXPECT_TRUE(fp.push_points(f));
    fp.update(d.time);
    // With the initial pose given, the odometry tracks from the first frame (it ends at 0.1 s):
    // nothing stops the robot (the Pipeline's warm-up is not the front end's).
    if (d.time > 0.15) {
      ASSERT_TRUE(fp.stop_reason().empty()) << "at " << d.time << ": " << fp.stop_reason();
    }
    ASSERT_FALSE(fp.trajectory().empty());
    const StampedPose& newest = fp.trajectory().back();
    worst_pose_error = std::max(worst_pose_error, (newest.pose.t - true_pose(d, newest.t).t).norm());
    for (const PersonObservation& o : fp.take_people()) seen.push_back(o);
  }
  EXPECT_LT(worst_pose_error, 0.05);
  ASSERT_FALSE(seen.empty()) << "the walking person was never tracked";
  // One person, one id, from the first confirmation to the end.
  std::set<prediction::TrackId> ids;
  for (const PersonObservation& o : seen) ids.insert(o.person.id);
  EXPECT_EQ(ids.size(), 1u);
  // Confirmed within 1.5 s of starting to walk (t = 2 s), and then where the person is.
  EXPECT_LT(seen.front().t, 3.5);
  for (const PersonObservation& o : seen) {
    const auto truth = person_at(rec, o.t);
    ASSERT_TRUE(truth);
    EXPECT_LT((o.person.position - truth->position).norm(), 0.3) << "at " << o.t;
  }
}

TEST(FullPerception, StaticPointsHoldTheWallsAndNotThePerson) {
  const Recording& rec = recording();
  FullPerception fp(PipelineConfig{}, 7.0);
  fp.set_initial_pose(start_pose(rec.scenario), 0.0);
  int frames_checked = 0, person_total = 0, on_person_total = 0;
  for (const sim::SensorData& d : rec.periods) {
    for (const ImuSample& s : d.imu) fp.push_imu(s);
    for (const PointFrame& f : d.lidar_frames) fp.push_points(f);
    fp.update(d.time);
    if (d.time < 3.5) continue;  // the free-space map has seen the floor in front of the person
    const auto person = person_at(rec, d.time - 0.05);
    ASSERT_TRUE(person);
    // The person's points in the robot's height band, from the simulator's labels.
    const PipelineConfig defaults;
    const Pose3 T_world_lidar = d.truth.T_world_base * defaults.lio.extrinsics.T_base_lidar();
    int person_points = 0;
    for (const PointFrame& f : d.lidar_frames)
      for (const LidarPoint& lp : f.points) {
        const double z = (T_world_lidar * Eigen::Vector3d(lp.x, lp.y, lp.z)).z();
        person_points += lp.label > 0 && z >= defaults.costmap.min_obstacle_height &&
                         z <= defaults.costmap.max_obstacle_height;
      }
    int wall = 0, on_person = 0;
    for (const Eigen::Vector3d& p : fp.static_points()) {
      wall += std::abs(p.y()) > 5.7;  // the hall's north and south walls
      on_person += (p.head<2>() - person->position).norm() < 0.35;
      EXPECT_GE(p.z(), PipelineConfig{}.costmap.min_obstacle_height);
      EXPECT_LE(p.z(), PipelineConfig{}.costmap.max_obstacle_height);
    }
    EXPECT_GT(wall, 50) << "at " << d.time;
    person_total += person_points;
    on_person_total += on_person;
    ++frames_checked;
  }
  EXPECT_GT(frames_checked, 10);
  // The free-space test misses some leg points near the floor (12 % measured); the rest are
  // dynamic and stay out of the static obstacles.
  ASSERT_GT(person_total, 100);
  EXPECT_LT(on_person_total, person_total / 5) << on_person_total << " of " << person_total;
}

TEST(FullPerception, PipelineTracksThePersonVelocityAndStopsOnAStaleImu) {
  const Recording& rec = recording();
  PipelineConfig config;
  config.perception = "full";
  Pipeline p(config);
  p.set_task(Task::stay(rec.scenario.robot.start), 0.0);
  p.set_initial_pose(start_pose(rec.scenario), 0.0);
  int compared = 0;
  for (const sim::SensorData& d : rec.periods) {
    for (const ImuSample& s : d.imu) p.push_imu(s);
    for (const PointFrame& f : d.lidar_frames) p.push_points(f);
    const Command c = p.step(d.time);
    if (d.time < config.perception_warm_up) {
      EXPECT_EQ(c.vx, 0.0);
      EXPECT_NE(p.diagnostics().stop_reason.find("perception warming up"), std::string::npos) << "at " << d.time;
    } else if (d.time > config.perception_warm_up + 0.15) {
      EXPECT_TRUE(p.diagnostics().stop_reason.empty()) << "at " << d.time << ": " << p.diagnostics().stop_reason;
    }
    EXPECT_LT((p.diagnostics().robot.t - rec.scenario.robot.start.t).norm(), 0.05);
    if (d.time < 4.0) continue;  // a second after confirmation
    ASSERT_EQ(p.diagnostics().tracks.size(), 1u) << "at " << d.time;
    const TrackDiagnostics& track = p.diagnostics().tracks.front();
    for (const sim::PersonState& person : d.truth.people) {
      if (!person.present) continue;
      EXPECT_LT((track.velocity - person.velocity).norm(), 0.2) << "at " << d.time;
      ++compared;
    }
  }
  EXPECT_GT(compared, 10);

  // The IMU falls silent while the LiDAR goes on: the robot stops and says why.
  const sim::SensorData& last = rec.periods.back();
  for (int k = 1; k <= 5; ++k) {
    PointFrame f = last.lidar_frames.front();
    f.stamp += 0.1 * k;
    p.push_points(f);
    const Command c = p.step(last.time + 0.1 * k);
    if (k >= 4) {
      EXPECT_EQ(c.vx, 0.0);
      EXPECT_EQ(c.vy, 0.0);
      EXPECT_EQ(c.wz, 0.0);
      EXPECT_NE(p.diagnostics().stop_reason.find("imu"), std::string::npos) << p.diagnostics().stop_reason;
    }
  }
}

TEST(FullPerception, BadInputIsRefusedOrCountedNeverACrash) {
  const Recording& rec = recording();
  FullPerception fp(PipelineConfig{}, 7.0);
  // A frame before any IMU and before any pose: the robot must wait, saying why.
  PointFrame early = rec.periods[1].lidar_frames.front();
  EXPECT_TRUE(fp.push_points(early));
  fp.update(early.stamp + 0.1);
  EXPECT_TRUE(fp.trajectory().empty());
  EXPECT_NE(fp.stop_reason().find("initialising"), std::string::npos) << fp.stop_reason();
  // Time going backwards and non-finite stamps are refused.
  EXPECT_FALSE(fp.push_points(early));
  PointFrame nan_stamp = early;
  nan_stamp.stamp = std::nan("");
  EXPECT_FALSE(fp.push_points(nan_stamp));
  ImuSample bad_imu = rec.periods[2].imu.front();
  bad_imu.gyro.x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(fp.push_imu(bad_imu));
  fp.set_initial_pose(Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Constant(std::nan(""))), 0.0);
  EXPECT_EQ(fp.counters().initial_pose_rejected, 1u);

  fp.set_initial_pose(start_pose(rec.scenario), rec.periods[1].time);
  for (std::size_t k = 2; k < 25; ++k) {
    const sim::SensorData& d = rec.periods[k];
    // An IMU dropout of 0.3 s (periods 10-12), an empty frame (period 15), NaN points (16).
    if (k < 10 || k > 12)
      for (const ImuSample& s : d.imu) fp.push_imu(s);
    for (PointFrame f : d.lidar_frames) {
      if (k == 15) f.points.clear();
      if (k == 16)
        for (std::size_t i = 0; i < f.points.size(); i += 7) f.points[i].x = std::nanf("");
      fp.push_points(f);
    }
    fp.update(d.time);
    for (const StampedPose& s : fp.trajectory()) {
      ASSERT_TRUE(s.pose.t.allFinite());
      ASSERT_TRUE(s.pose.q.coeffs().allFinite());
    }
    for (const Eigen::Vector3d& pt : fp.static_points()) ASSERT_TRUE(pt.allFinite());
  }
  EXPECT_GT(fp.odometry_counters().points_nonfinite, 0u);
  EXPECT_GT(fp.odometry_counters().imu_gaps, 0u);
  // After the dropout and the bad frames the pose is still where the robot stands.
  ASSERT_FALSE(fp.trajectory().empty());
  EXPECT_LT((fp.trajectory().back().pose.t - start_pose(rec.scenario).t).norm(), 0.05);
  EXPECT_EQ(fp.counters().imu_rejected, 1u);
  EXPECT_EQ(fp.counters().frames_rejected, 2u);
  // What a run's summary lists (perception_input): every count above, by name.
  std::map<std::string, std::uint64_t> counts;
  for (const auto& [reason, count] : fp.input_counts()) EXPECT_TRUE(counts.emplace(reason, count).second) << reason;
  EXPECT_EQ(counts.at("imu_rejected"), 1u);
  EXPECT_EQ(counts.at("frames_rejected"), 2u);
  EXPECT_EQ(counts.at("initial_pose_rejected"), 1u);
  EXPECT_EQ(counts.at("odometry.points_nonfinite"), fp.odometry_counters().points_nonfinite);
  EXPECT_EQ(counts.at("odometry.imu_gaps"), fp.odometry_counters().imu_gaps);
}

}  // namespace
}  // namespace stepaside::pipeline
