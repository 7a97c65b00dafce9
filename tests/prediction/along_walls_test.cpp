#include "prediction/along_walls.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace stepaside::prediction {
namespace {

// A 2.2 m corridor along x from -2 to 22 m: walls 0.2 m thick beyond y = +-1.1, closed at
// x = 22 m; open hall beyond x < -2 is not mapped.
OccupancyGrid corridor() {
  const double res = 0.05;
  OccupancyGrid map(static_cast<int>(std::lround(26.0 / res)), static_cast<int>(std::lround(2.8 / res)), res,
                    {-2.0, -1.4});
  for (int r = 0; r < map.height; ++r)
    for (int c = 0; c < map.width; ++c) {
      const Eigen::Vector2d p = map.center_of(c, r);
      if (std::abs(p.y()) > 1.1 || p.x() > 22.0) map.at(c, r) = OccupancyGrid::kOccupied;
    }
  return map;
}

double heading(const PredictedPerson& p) { return std::atan2(p.velocity.y(), p.velocity.x()); }

TEST(AlongWalls, TurnsACorridorWalkersSlightlyOffHeadingOntoTheCorridor) {
  const DistanceField walls(corridor());
  const AlongWallsConfig config;
  // Full perception's estimate of someone walking 0.19 m right of the centre line: 1.5 degrees
  // toward it (non_yielding, bench seed 11), which puts them on it 7 m ahead.
  const std::vector<PredictedPerson> people = {{1, {12.7, -0.19}, {-1.18, 0.03}},
                                               // near the centre line, heading across it
                                               {2, {10.0, 0.05}, {-1.3, -1.3 * std::tan(0.02)}},
                                               // by the wall, walking the other way
                                               {3, {0.0, 0.8}, {1.0, std::tan(-0.05)}}};
  const Eigen::Vector2d robot(5.6, -0.11);
  const std::vector<PredictedPerson> out = along_walls(people, robot, walls, config);
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].id, people[i].id);
    EXPECT_EQ(out[i].position, people[i].position);
    EXPECT_NEAR(out[i].velocity.norm(), people[i].velocity.norm(), 1e-12) << "speed kept";
  }
  EXPECT_NEAR(std::abs(heading(out[0])), M_PI, 2e-3);
  EXPECT_NEAR(std::abs(heading(out[1])), M_PI, 2e-3);
  EXPECT_NEAR(heading(out[2]), 0.0, 2e-3);
}

TEST(AlongWalls, LeavesCrossersTheOpenAndTheSlowAsEstimated) {
  const DistanceField walls(corridor());
  const AlongWallsConfig config;
  const std::vector<PredictedPerson> people = {
      // turning across the corridor by more than max_angle
      {1, {10.0, -0.5}, {-1.2, 1.2 * std::tan(0.1)}},
      // walking toward the corridor's closed end, 2 m ahead: no heading keeps the distance
      {2, {20.5, 0.0}, {1.2, 0.01}},
      // standing (sway)
      {3, {8.0, 0.3}, {0.1, 0.02}},
      // not finite
      {4, {std::numeric_limits<double>::quiet_NaN(), 0.0}, {-1.0, 0.02}},
      // within min_distance of the robot: perhaps swerving round it
      {5, {4.0, -0.1}, {1.3, 0.03}}};
  const Eigen::Vector2d robot(6.0, -0.5);
  const std::vector<PredictedPerson> out = along_walls(people, robot, walls, config);
  ASSERT_EQ(out.size(), people.size());
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].velocity, people[i].velocity) << "person " << people[i].id;
  // ... the same person 4 m further back is corrected.
  const std::vector<PredictedPerson> further = {{5, {0.0, -0.1}, {1.3, 0.03}}};
  EXPECT_NEAR(heading(along_walls(further, robot, walls, config)[0]), 0.0, 2e-3);
  // In an open hall, farther than reach from any wall.
  OccupancyGrid hall(200, 200, 0.05, {-5.0, -5.0});
  for (int c = 0; c < hall.width; ++c) hall.at(c, 0) = OccupancyGrid::kOccupied;  // a wall at y = -5
  const std::vector<PredictedPerson> far = {{1, {0.0, 0.0}, {-1.2, 0.03}}};
  const Eigen::Vector2d away(0.0, 4.5);
  EXPECT_EQ(along_walls(far, away, DistanceField(hall), config)[0].velocity, far[0].velocity);
  // ... but beside that wall, walking along it, yes.
  const std::vector<PredictedPerson> near = {{1, {0.0, -4.0}, {-1.2, 0.03}}};
  EXPECT_NEAR(std::abs(heading(along_walls(near, away, DistanceField(hall), config)[0])), M_PI, 2e-3);
  // max_angle 0: off.
  AlongWallsConfig off;
  off.max_angle = 0.0;
  const std::vector<PredictedPerson> one = {{1, {12.7, -0.19}, {-1.18, 0.03}}};
  EXPECT_EQ(along_walls(one, robot, walls, off)[0].velocity, one[0].velocity);
}

TEST(AlongWalls, RejectsConfigsThatCannotWork) {
  const auto bad = [](auto mutate) {
    AlongWallsConfig c;
    mutate(c);
    return c;
  };
  EXPECT_THROW(validate(bad([](AlongWallsConfig& c) { c.max_angle = -0.01; })), std::invalid_argument);
  EXPECT_THROW(validate(bad([](AlongWallsConfig& c) { c.max_angle = 1.0; })), std::invalid_argument);
  EXPECT_THROW(validate(bad([](AlongWallsConfig& c) { c.reach = 0.0; })), std::invalid_argument);
  EXPECT_THROW(validate(bad([](AlongWallsConfig& c) { c.lookahead = std::nan(""); })), std::invalid_argument);
  EXPECT_THROW(validate(bad([](AlongWallsConfig& c) { c.tolerance = -1.0; })), std::invalid_argument);
  EXPECT_THROW(validate(bad([](AlongWallsConfig& c) { c.min_speed = -1.0; })), std::invalid_argument);
  EXPECT_THROW(validate(bad([](AlongWallsConfig& c) { c.min_distance = -1.0; })), std::invalid_argument);
  EXPECT_NO_THROW(validate(AlongWallsConfig{}));
}

}  // namespace
}  // namespace stepaside::prediction
