#include "sim/mid360.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

namespace stepaside::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A closed 12 m x 12 m room whose walls are tall enough that no beam escapes.
StaticWorld closed_room() {
  OccupancyGrid map(120, 120, 0.1, {0.0, 0.0});
  for (int i = 0; i < 120; ++i)
    map.at(i, 0) = map.at(i, 119) = map.at(0, i) = map.at(119, i) = OccupancyGrid::kOccupied;
  return StaticWorld(map, 20.0, {}, {});
}

Mid360Config noiseless() {
  Mid360Config config;
  config.range_noise_sigma = 0.0;
  config.angular_noise_sigma_deg = 0.0;
  return config;
}

PointFrame scan_frame(Mid360& lidar, const StaticWorld& world, double t0, const Pose3& T0,
                      const Pose3& T1, const std::vector<PersonBody>* people_t0 = nullptr,
                      const std::vector<PersonBody>* people_t1 = nullptr) {
  LidarScene scene;
  scene.world = &world;
  scene.t0 = t0;
  scene.t1 = t0 + 1.0 / lidar.config().frame_rate;
  scene.people_t0 = people_t0;
  scene.people_t1 = people_t1 ? people_t1 : people_t0;
  PointFrame frame;
  frame.stamp = t0;
  lidar.scan(scene, T0, T1, frame);
  return frame;
}

double elevation_of(const Eigen::Vector3d& d) { return std::atan2(d.z(), d.head<2>().norm()); }
int sector_of(const Eigen::Vector3d& d) {  // 8 sectors of 45 deg
  return static_cast<int>(std::floor((std::atan2(d.y(), d.x()) + M_PI) / (M_PI / 4))) % 8;
}

TEST(Mid360, BeamsStayInTheFieldOfViewAndCoverAllAzimuthsInOneFrame) {
  const Mid360 lidar(Mid360Config{});
  double el_min = 1e9, el_max = -1e9;
  std::set<int> sectors;
  int per_line[4] = {0, 0, 0, 0};
  for (std::uint64_t k = 0; k < 20000; ++k) {
    std::uint8_t line = 255;
    const Eigen::Vector3d d = lidar.beam_direction(k, &line);
    ASSERT_NEAR(d.norm(), 1.0, 1e-12);
    ASSERT_LT(line, 4);
    ++per_line[line];
    el_min = std::min(el_min, elevation_of(d));
    el_max = std::max(el_max, elevation_of(d));
    sectors.insert(sector_of(d));
  }
  EXPECT_GE(el_min, -7.0 * kDeg - 1e-12);
  EXPECT_LE(el_max, 52.0 * kDeg + 1e-12);
  EXPECT_LT(el_min, -6.9 * kDeg);  // and the whole range is used
  EXPECT_GT(el_max, 51.9 * kDeg);
  EXPECT_EQ(sectors.size(), 8u);
  for (int n : per_line) EXPECT_EQ(n, 5000);
}

TEST(Mid360, FrameHasTheRatedPointCountAndOrderedTimes) {
  const StaticWorld room = closed_room();
  Mid360 lidar(Mid360Config{}, 5);  // default noise
  const Pose3 pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(6.0, 6.0, 0.5));
  for (const double t0 : {0.0, 0.1, 0.2}) {
    const PointFrame frame = scan_frame(lidar, room, t0, pose, pose);
    EXPECT_NEAR(static_cast<double>(frame.points.size()), 20000.0, 200.0);
    std::set<int> sectors;
    float last_dt = 0.0f;
    for (const LidarPoint& p : frame.points) {
      ASSERT_GE(p.dt, 0.0f);
      ASSERT_LT(p.dt, 0.1f);
      ASSERT_GE(p.dt, last_dt);
      last_dt = p.dt;
      const Eigen::Vector3d d(p.x, p.y, p.z);
      ASSERT_GT(elevation_of(d), -8.0 * kDeg);  // 1 deg = more than 6 sigma of beam noise
      ASSERT_LT(elevation_of(d), 53.0 * kDeg);
      ASSERT_EQ(p.label, kLabelStatic);
      ASSERT_GE(p.intensity, 0.0f);
      ASSERT_LE(p.intensity, 255.0f);
      sectors.insert(sector_of(d));
    }
    EXPECT_EQ(sectors.size(), 8u);
    EXPECT_LT(frame.points.front().dt, 1.0f / 200000.0f + 1e-7f);  // starts at ceil(t0 * pps)
  }
}

TEST(Mid360, ScannedBeamsFollowThePatternExactly) {
  // Noiseless in a closed room every beam returns, so point i is beam k = k0 + i.
  const StaticWorld room = closed_room();
  Mid360 lidar(noiseless());
  const Pose3 pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(6.0, 6.0, 0.5));
  const double t0 = 12.3;  // far into the pattern, where phases are large
  const PointFrame frame = scan_frame(lidar, room, t0, pose, pose);
  ASSERT_EQ(frame.points.size(), 20000u);
  const auto k0 = static_cast<std::uint64_t>(std::ceil(t0 * 200000.0));
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const LidarPoint& p = frame.points[i];
    std::uint8_t line = 0;
    const Eigen::Vector3d expected = lidar.beam_direction(k0 + i, &line);
    ASSERT_LT((Eigen::Vector3d(p.x, p.y, p.z).normalized() - expected).norm(), 1e-6) << i;
    ASSERT_EQ(p.line, line);
  }
}

// Fraction of a grid of `cell_deg` cells over the field of view that beams 0 .. n-1 fall in.
double coverage(const Mid360& lidar, std::uint64_t n, double cell_deg) {
  const int cols = static_cast<int>(std::lround(360.0 / cell_deg));
  const int rows = static_cast<int>(std::lround(59.0 / cell_deg));
  std::vector<bool> seen(static_cast<size_t>(cols) * rows, false);
  for (std::uint64_t k = 0; k < n; ++k) {
    const Eigen::Vector3d d = lidar.beam_direction(k);
    const int c = std::min(cols - 1, static_cast<int>((std::atan2(d.y(), d.x()) + M_PI) / (cell_deg * kDeg)));
    const int r = std::clamp(static_cast<int>((elevation_of(d) / kDeg + 7.0) / cell_deg), 0, rows - 1);
    seen[static_cast<size_t>(r) * cols + c] = true;
  }
  return static_cast<double>(std::count(seen.begin(), seen.end(), true)) / seen.size();
}

TEST(Mid360, CoverageGrowsWithIntegrationTime) {
  const Mid360 lidar(Mid360Config{});
  // On a 0.25 deg grid (340k cells, more than a second of points) coverage keeps growing ...
  const double c01 = coverage(lidar, 20000, 0.25), c05 = coverage(lidar, 100000, 0.25),
               c10 = coverage(lidar, 200000, 0.25);
  EXPECT_GT(c05, 3.0 * c01) << c01 << " " << c05;
  EXPECT_GT(c10, 1.5 * c05) << c05 << " " << c10;
  // ... and a 0.5 deg grid is nearly filled in a second: the points spread evenly.
  EXPECT_GT(coverage(lidar, 200000, 0.5), 0.9);
  // Non-repetitive: the next frame's beams are new directions.
  int repeated = 0;
  for (std::uint64_t k = 0; k < 20000; ++k)
    if ((lidar.beam_direction(k) - lidar.beam_direction(k + 20000)).norm() < 1e-3) ++repeated;
  EXPECT_LT(repeated, 20);
}

// One wall, the plane x = 10, tall and wide, and the floor.
StaticWorld wall_at_x10() {
  OccupancyGrid map(20, 400, 0.1, {9.0, -20.0});
  for (int r = 0; r < 400; ++r) map.at(10, r) = OccupancyGrid::kOccupied;
  return StaticWorld(map, 30.0, {}, {});
}

TEST(Mid360, RangesShrinkWithTimeWhenDrivingTowardsAWall) {
  const StaticWorld world = wall_at_x10();
  Mid360 lidar(noiseless());
  const Pose3 T0(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.0, 1.0));
  const Pose3 T1(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1, 0.0, 1.0));  // 1 m/s
  const PointFrame frame = scan_frame(lidar, world, 0.0, T0, T1);
  int n = 0;
  double sum_t = 0, sum_x = 0, sum_tt = 0, sum_tx = 0;
  for (const LidarPoint& p : frame.points) {
    if (std::abs(p.z + 1.0f) < 1e-4f) continue;  // floor points (1 m below the sensor)
    // In the LiDAR frame of its own instant, the wall is 10 m - (distance driven) ahead.
    ASSERT_NEAR(p.x, 10.0 - 1.0 * p.dt, 1e-4) << "dt " << p.dt;
    ++n;
    sum_t += p.dt;
    sum_x += p.x;
    sum_tt += double(p.dt) * p.dt;
    sum_tx += double(p.dt) * p.x;
  }
  ASSERT_GT(n, 3000);
  const double slope = (n * sum_tx - sum_t * sum_x) / (n * sum_tt - sum_t * sum_t);
  EXPECT_NEAR(slope, -1.0, 1e-3);  // m/s
}

TEST(Mid360, EveryPointIsCastFromThePoseOfItsOwnInstant) {
  const StaticWorld world = wall_at_x10();
  Mid360 lidar(noiseless());
  const Pose3 T0(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.0, 1.0));
  const Pose3 T1(Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ())),
                 Eigen::Vector3d(0.1, 0.05, 1.0));
  const PointFrame frame = scan_frame(lidar, world, 0.0, T0, T1);
  int on_wall = 0, skewed = 0;
  for (const LidarPoint& p : frame.points) {
    // Back into the world with the pose of the point's instant, it lies on the wall or the
    // floor; with the frame's start pose it would be off by up to 0.1 m plus 0.05 rad of yaw.
    const Eigen::Vector3d local(p.x, p.y, p.z);
    const Eigen::Vector3d w = Pose3::interpolate(T0, T1, p.dt / 0.1) * local;
    const bool wall = std::abs(w.x() - 10.0) < 1e-4, floor = std::abs(w.z()) < 1e-4;
    ASSERT_TRUE(wall || floor) << w.transpose() << " dt " << p.dt;
    on_wall += wall;
    skewed += wall && std::abs((T0 * local).x() - 10.0) > 0.01;
  }
  EXPECT_GT(on_wall, 3000);
  EXPECT_GT(skewed, on_wall / 2);
}

TEST(Mid360, PersonPointsCarryThePersonId) {
  const StaticWorld room = closed_room();
  Mid360 lidar(Mid360Config{}, 9);
  std::vector<PersonBody> t0(1), t1(1);
  t0[0].id = 4;
  t0[0].position = {9.0, 6.0};
  t0[0].stride = 0.3;
  t1[0] = t0[0];
  t1[0].position = {9.0, 6.13};  // walking across at 1.3 m/s
  t1[0].heading = M_PI / 2;
  t0[0].heading = M_PI / 2;
  t1[0].gait_phase = 0.6;
  const Pose3 pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(6.0, 6.0, 0.5));
  const PointFrame frame = scan_frame(lidar, room, 0.0, pose, pose, &t0, &t1);
  int on_person = 0;
  for (const LidarPoint& p : frame.points) {
    ASSERT_TRUE(p.label == kLabelStatic || p.label == 4);
    const Eigen::Vector3d w = pose * Eigen::Vector3d(p.x, p.y, p.z);
    const double from_axis = (w.head<2>() - Eigen::Vector2d(9.0, 6.0 + 1.3 * p.dt)).norm();
    if (p.label == 4) {
      ++on_person;
      EXPECT_LT(from_axis, t0[0].bounding_radius() + 0.1);
    } else if (w.z() > 1.0 && w.z() < 1.4) {
      EXPECT_GT(from_axis, 0.1);  // nothing static at torso height where the person is
    }
  }
  EXPECT_GT(on_person, 50);
}

TEST(Mid360, EveryPointMatchesCastingItsBeamByHand) {
  // People all around a sensor that drives and turns: eight straddle the borders of the
  // ground-plane octants the LiDAR culls people by, two stand close enough to surround it.
  const StaticWorld room = closed_room();
  std::vector<PersonBody> t0, t1;
  for (int i = 0; i < 12; ++i) {
    PersonBody p;
    p.id = i + 1;
    const double bearings[4] = {1.96, 5.1, 0.4, 3.5};  // between the others, not behind them
    const double bearing = i < 8 ? i * M_PI / 4 : bearings[i - 8];
    const double distance = i < 8 ? 1.5 + 0.4 * i : i < 10 ? 0.5 : 4.5;
    p.position = Eigen::Vector2d(6.0, 6.0) + distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    p.heading = bearing + 1.0;
    p.stride = 0.3;
    p.gait_phase = i;
    t0.push_back(p);
    p.position += 0.13 * Eigen::Vector2d(std::cos(p.heading), std::sin(p.heading));
    p.gait_phase += 0.6;
    t1.push_back(p);
  }
  const Pose3 T0(Eigen::Quaterniond::Identity(), Eigen::Vector3d(5.9, 6.0, 0.5));
  const Pose3 T1(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
                 Eigen::Vector3d(6.05, 6.02, 0.52));
  Mid360 lidar(noiseless());
  const PointFrame frame = scan_frame(lidar, room, 0.0, T0, T1, &t0, &t1);
  ASSERT_EQ(frame.points.size(), 20000u);  // closed room: every beam returns
  std::map<int, int> seen;
  for (const LidarPoint& p : frame.points) {
    const double s = p.dt / 0.1;
    const Pose3 T = Pose3::interpolate(T0, T1, s);
    const Eigen::Vector3d local(p.x, p.y, p.z);
    const Eigen::Vector3d dir = T.q * local.normalized();
    auto expected = room.cast(T.t, dir, 40.0);
    for (std::size_t i = 0; i < t0.size(); ++i) {
      const auto person = intersect(interpolate(t0[i], t1[i], s), T.t, dir, expected->range);
      if (person) expected = person;
    }
    ASSERT_NEAR(local.norm(), expected->range, 1e-4) << "dt " << p.dt;
    ASSERT_EQ(p.label, expected->label) << "dt " << p.dt;
    ++seen[p.label];
  }
  EXPECT_EQ(seen.size(), 13u);  // the room and all twelve people
}

TEST(Mid360, DeterministicForASeedAndContinuousAcrossCalls) {
  const StaticWorld room = closed_room();
  const Pose3 pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(6.0, 5.0, 0.5));
  Mid360 a(Mid360Config{}, 11), b(Mid360Config{}, 11), c(Mid360Config{}, 12);
  const PointFrame fa = scan_frame(a, room, 0.0, pose, pose);
  const PointFrame fc = scan_frame(c, room, 0.0, pose, pose);
  // b scans the same 0.1 s in two halves into one frame: the same points, none twice or lost.
  PointFrame fb;
  LidarScene scene;
  scene.world = &room;
  scene.t0 = 0.0;
  scene.t1 = 0.05;
  b.scan(scene, pose, pose, fb);
  scene.t0 = 0.05;
  scene.t1 = 0.1;
  b.scan(scene, pose, pose, fb);
  ASSERT_EQ(fa.points.size(), fb.points.size());
  for (size_t i = 0; i < fa.points.size(); ++i) {
    ASSERT_EQ(fa.points[i].x, fb.points[i].x) << i;
    ASSERT_EQ(fa.points[i].y, fb.points[i].y) << i;
    ASSERT_EQ(fa.points[i].z, fb.points[i].z) << i;
    ASSERT_EQ(fa.points[i].dt, fb.points[i].dt) << i;
    ASSERT_EQ(fa.points[i].intensity, fb.points[i].intensity) << i;
  }
  ASSERT_EQ(fa.points.size(), fc.points.size());  // no dropout: the same beams, other noise
  int differ = 0;
  for (size_t i = 0; i < fa.points.size(); ++i) differ += fa.points[i].x != fc.points[i].x;
  EXPECT_GT(differ, 19000);
}

TEST(Mid360, DropoutAndBlindZoneRemovePoints) {
  const StaticWorld room = closed_room();
  const Pose3 pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(6.0, 6.0, 0.5));
  Mid360Config config = noiseless();
  config.dropout_probability = 0.3;
  Mid360 lossy(config);
  EXPECT_NEAR(static_cast<double>(scan_frame(lossy, room, 0.0, pose, pose).points.size()), 14000.0, 300.0);
  // 5 cm above the floor, the steepest beams (-7 deg) meet the floor 0.41 m away: inside a
  // 0.5 m blind zone.
  config = noiseless();
  config.range_min = 0.5;
  Mid360 low(config);
  const Pose3 near_floor(Eigen::Quaterniond::Identity(), Eigen::Vector3d(6.0, 6.0, 0.05));
  const PointFrame frame = scan_frame(low, room, 0.0, near_floor, near_floor);
  EXPECT_LT(frame.points.size(), 19900u);
  EXPECT_GT(frame.points.size(), 15000u);
  for (const LidarPoint& p : frame.points)
    ASSERT_GE(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 0.5 - 1e-5);
}

}  // namespace
}  // namespace stepaside::sim
