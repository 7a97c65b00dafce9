#include "sim/crowd.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace stepaside::sim {
namespace {

constexpr double kDt = 0.01;  // the simulator's 100 Hz
// Bodies must never overlap; walkers that anticipate each other (the Moussaid term) also leave
// room when they pass, where the short-range body force alone lets them brush past (~0 m).
constexpr double kPassingGap = 0.1;  // m

using History = std::vector<std::vector<PersonState>>;  // people() after every step

History simulate(Crowd& crowd, double duration, const RobotDisc* robot = nullptr) {
  History history;
  const int steps = static_cast<int>(std::lround(duration / kDt));
  for (int k = 0; k < steps; ++k) {
    crowd.step(k * kDt, kDt, robot);
    history.push_back(crowd.people());
  }
  return history;
}

HumanSpec walker(std::int32_t id, Eigen::Vector2d start, std::vector<Eigen::Vector2d> waypoints,
                 HumanSpec::Model model = HumanSpec::Model::kSocialForce) {
  HumanSpec h;
  h.model = model;
  h.id = id;
  h.start = start;
  h.waypoints = std::move(waypoints);
  return h;
}

// Smallest centre distance minus the sum of radii over all pairs present at the same time.
double min_gap(const History& history) {
  double gap = std::numeric_limits<double>::infinity();
  for (const auto& people : history)
    for (std::size_t i = 0; i < people.size(); ++i)
      for (std::size_t j = i + 1; j < people.size(); ++j)
        if (people[i].present && people[j].present)
          gap = std::min(gap, (people[i].position - people[j].position).norm() - people[i].radius -
                                  people[j].radius);
  return gap;
}

// Exact distance from p to the nearest occupied cell (as a square), looked up near p.
double wall_clearance(const OccupancyGrid& grid, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  const int window = static_cast<int>(std::ceil(1.5 / grid.resolution));
  const Eigen::Vector2d c = (p - grid.origin) / grid.resolution;
  const int col = static_cast<int>(std::floor(c.x())), row = static_cast<int>(std::floor(c.y()));
  for (int r = row - window; r <= row + window; ++r) {
    for (int q = col - window; q <= col + window; ++q) {
      if (!grid.occupied(q, r)) continue;
      const Eigen::Vector2d lo = grid.origin + grid.resolution * Eigen::Vector2d(q, r);
      const Eigen::Vector2d hi = lo + Eigen::Vector2d::Constant(grid.resolution);
      best = std::min(best, (p - p.cwiseMax(lo).cwiseMin(hi)).norm());
    }
  }
  return best;
}

// Occupied everywhere except where `free` says so.
template <class Free>
OccupancyGrid carve(Eigen::Vector2d lo, Eigen::Vector2d hi, Free free) {
  constexpr double kRes = 0.05;
  const Eigen::Vector2i size = ((hi - lo) / kRes).array().round().cast<int>();
  OccupancyGrid grid(size.x(), size.y(), kRes, lo, OccupancyGrid::kOccupied);
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c)
      if (free(grid.center_of(c, r))) grid.at(c, r) = OccupancyGrid::kFree;
  return grid;
}

// A straight corridor along x with its walls' faces at y = +-half_width, open at both ends.
OccupancyGrid corridor(double x0, double x1, double half_width) {
  return carve({x0, -half_width - 0.2}, {x1, half_width + 0.2},
               [&](const Eigen::Vector2d& p) { return std::abs(p.y()) < half_width; });
}

// L-shaped corridor, 2 m wide: along +x to x = 10, then up +y to y = 8.5.
OccupancyGrid l_corridor() {
  return carve({-1, -1.5}, {11, 9}, [](const Eigen::Vector2d& p) {
    return (std::abs(p.y()) < 1.0 && p.x() < 10.0) || (p.x() > 8.0 && p.x() < 10.0 && p.y() < 8.5);
  });
}

void expect_all_arrived(const History& history, double by) {
  for (const PersonState& p : history.back()) {
    EXPECT_TRUE(p.arrived) << "person " << p.id << " at " << p.position.transpose();
    EXPECT_LT(p.arrival_time, by) << "person " << p.id;
  }
}

// y of person `index` where it first crosses x = `x` (linear between steps).
double y_at_x(const History& history, std::size_t index, double x) {
  for (std::size_t k = 1; k < history.size(); ++k) {
    const Eigen::Vector2d a = history[k - 1][index].position, b = history[k][index].position;
    if ((a.x() - x) * (b.x() - x) <= 0.0 && a.x() != b.x())
      return a.y() + (x - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
  }
  ADD_FAILURE() << "never crossed x = " << x;
  return 0.0;
}

TEST(CrowdSocialForce, ReachesGoalInOpenHallAndLeaves) {
  Crowd crowd({walker(1, {0, 0}, {{10, 0}})}, nullptr, {}, 1);
  const History h = simulate(crowd, 15.0);
  const PersonState& p = h.back()[0];
  ASSERT_TRUE(p.arrived);
  // 9.7 m (goal tolerance 0.3) at 1.3 m/s after a ~0.25 s speed-up.
  EXPECT_NEAR(p.arrival_time, 9.7 / 1.3 + 0.25, 0.3);
  EXPECT_FALSE(p.present);
  EXPECT_NEAR(p.path_length, 9.7, 0.1);
  for (const auto& people : h)
    EXPECT_LE(people[0].velocity.norm(), 1.3 * 1.3 + 1e-9);  // max_speed_factor
}

TEST(CrowdSocialForce, RemainsStandingAtGoal) {
  HumanSpec h = walker(1, {0, 0}, {{5, 0}});
  h.remain_at_goal = true;
  Crowd crowd({h}, nullptr, {}, 1);
  const History history = simulate(crowd, 10.0);
  const PersonState& p = history.back()[0];
  EXPECT_TRUE(p.arrived);
  EXPECT_TRUE(p.present);
  EXPECT_LT(p.velocity.norm(), 1e-3);
  EXPECT_LT((p.position - Eigen::Vector2d(5, 0)).norm(), 0.6);  // stopped near the goal
}

TEST(CrowdSocialForce, StandsAtStartUntilStartTime) {
  HumanSpec h = walker(1, {1, 2}, {{6, 2}});
  h.start_time = 2.0;
  Crowd crowd({h}, nullptr, {}, 1);
  const History history = simulate(crowd, 4.0);
  for (int k = 0; k < 199; ++k) {  // steps ending at 0.01 ... 1.99 s
    ASSERT_TRUE(history[k][0].present);
    ASSERT_EQ(history[k][0].position, Eigen::Vector2d(1, 2)) << k;
    ASSERT_EQ(history[k][0].velocity, Eigen::Vector2d::Zero());
  }
  EXPECT_GT(history.back()[0].position.x(), 2.5);
}

TEST(CrowdSocialForce, FollowsWaypointsRoundACorner) {
  const OccupancyGrid grid = l_corridor();
  const DistanceField field(grid);
  Crowd crowd({walker(1, {0, 0}, {{9, 0}, {9, 8}})}, &field, {}, 3);
  const History h = simulate(crowd, 20.0);
  expect_all_arrived(h, 16.0);
  for (const auto& people : h) {
    if (people[0].present) {
      ASSERT_GE(wall_clearance(grid, people[0].position), 0.25);
    }
  }
}

TEST(CrowdSocialForce, SlidesAlongAWallItsPathCuts) {
  // The straight line to the first waypoint runs through the wall of the first leg: the
  // walker is pressed against it all along, then rounds the inner corner.
  const OccupancyGrid grid = l_corridor();
  const DistanceField field(grid);
  Crowd crowd({walker(1, {0, 0}, {{9.2, 2.5}, {9, 8}})}, &field, {}, 5);
  const History h = simulate(crowd, 20.0);
  expect_all_arrived(h, 16.0);
  double closest = std::numeric_limits<double>::infinity();
  for (const auto& people : h) {
    if (!people[0].present) continue;
    closest = std::min(closest, wall_clearance(grid, people[0].position));
    ASSERT_GE(closest, 0.25);
  }
  EXPECT_LT(closest, 0.75);  // it was held off by the wall force (1 m in the middle)
}

TEST(CrowdSocialForce, FourPeopleSwapSidesOfACircleWithoutTouching) {
  std::vector<HumanSpec> specs;
  for (int k = 0; k < 4; ++k) {
    const double a = k * M_PI / 2;
    const Eigen::Vector2d at(4 * std::cos(a), 4 * std::sin(a));
    specs.push_back(walker(k + 1, at, {-at}));
  }
  Crowd crowd(specs, nullptr, {}, 7);
  const History h = simulate(crowd, 20.0);
  expect_all_arrived(h, 12.0);
  EXPECT_GE(min_gap(h), kPassingGap);
}

TEST(CrowdSocialForce, EightPeopleSwapSidesOfACircleWithoutTouching) {
  std::vector<HumanSpec> specs;
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 4;
    const Eigen::Vector2d at(5 * std::cos(a), 5 * std::sin(a));
    specs.push_back(walker(k + 1, at, {-at}));
  }
  Crowd crowd(specs, nullptr, {}, 8);
  const History h = simulate(crowd, 30.0);
  expect_all_arrived(h, 20.0);
  EXPECT_GE(min_gap(h), kPassingGap);
}

TEST(CrowdSocialForce, TwoGroupsPassInACorridor) {
  const OccupancyGrid grid = corridor(-3, 15, 1.25);
  const DistanceField field(grid);
  std::vector<HumanSpec> specs;
  const double ys[] = {-0.6, 0.0, 0.6};
  for (int k = 0; k < 3; ++k) {
    specs.push_back(walker(k + 1, {0, ys[k]}, {{12, ys[k]}}));
    specs.push_back(walker(k + 4, {12, ys[k]}, {{0, ys[k]}}));
  }
  // The middle person of each group a little behind, as groups walk.
  specs[2].start = {-0.8, 0.0};
  specs[3].start = {12.8, 0.0};
  Crowd crowd(specs, &field, {}, 11);
  const History h = simulate(crowd, 30.0);
  expect_all_arrived(h, 25.0);
  EXPECT_GE(min_gap(h), kPassingGap);
  for (const auto& people : h) {
    for (const PersonState& p : people) {
      if (p.present) {
        ASSERT_LE(std::abs(p.position.y()) + p.radius, 1.25) << "person " << p.id;
      }
    }
  }
}

TEST(CrowdSocialForce, StepsAroundAStandingRobotAndWalksStraightWithoutIt) {
  const RobotDisc robot{{0, 0}, {0, 0}, 0.4};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Crowd with({walker(1, {-6, 0}, {{6, 0}})}, nullptr, {}, seed);
    Crowd without({walker(1, {-6, 0}, {{6, 0}})}, nullptr, {}, seed);
    const History h_with = simulate(with, 15.0, &robot);
    const History h_without = simulate(without, 15.0);
    expect_all_arrived(h_with, 13.0);
    expect_all_arrived(h_without, 11.0);
    EXPECT_GT(std::abs(y_at_x(h_with, 0, 0.0)), 0.4 + 0.25) << "seed " << seed;
    EXPECT_LT(std::abs(y_at_x(h_without, 0, 0.0)), 0.2) << "seed " << seed;
    for (const auto& people : h_with) {
      if (people[0].present) {
        ASSERT_GE((people[0].position - robot.position).norm(), 0.65 + kPassingGap);
      }
    }
  }
}

TEST(CrowdSocialForce, StepsAsideForAScriptedWalker) {
  HumanSpec stubborn = walker(2, {8, 0}, {{-2, 0}}, HumanSpec::Model::kScripted);
  stubborn.speed = 1.0;
  Crowd crowd({walker(1, {0, 0}, {{10, 0}}), stubborn}, nullptr, {}, 2);
  const History h = simulate(crowd, 14.0);
  expect_all_arrived(h, 12.0);
  EXPECT_GE(min_gap(h), kPassingGap);
  for (const auto& people : h) {  // the scripted one never deviates
    if (people[1].present) {
      ASSERT_EQ(people[1].position.y(), 0.0);
    }
  }
}

TEST(CrowdScripted, WalksThroughTheRobotOnTime) {
  HumanSpec h = walker(1, {-5, 0}, {{5, 0}}, HumanSpec::Model::kScripted);
  h.speed = 1.0;
  h.start_time = 1.0;
  const RobotDisc robot{{0, 0}, {0, 0}, 0.4};
  Crowd crowd({h}, nullptr, {}, 1);
  const History history = simulate(crowd, 13.0, &robot);
  for (std::size_t k = 0; k < history.size(); ++k) {
    const double t = (k + 1) * kDt;
    const PersonState& p = history[k][0];
    if (t < 11.0 - 1e-9) {
      ASSERT_NEAR(p.position.x(), -5.0 + std::max(t - 1.0, 0.0), 1e-9) << t;
      ASSERT_EQ(p.position.y(), 0.0);
      ASSERT_TRUE(p.present);
    } else {
      ASSERT_TRUE(p.arrived) << t;
      ASSERT_FALSE(p.present);
    }
  }
  EXPECT_DOUBLE_EQ(history.back()[0].arrival_time, 11.0);
  EXPECT_NEAR(history.back()[0].path_length, 10.0, 1e-9);
}

TEST(CrowdScripted, FollowsThePolylineAtConstantSpeed) {
  HumanSpec h = walker(1, {0, 0}, {{3, 0}, {3, 4}, {0, 4}}, HumanSpec::Model::kScripted);
  h.speed = 2.0;
  h.remain_at_goal = true;
  Crowd crowd({h}, nullptr, {}, 1);
  crowd.step(0.0, 2.5, nullptr);  // 5 m: 3 along x, 2 up
  EXPECT_NEAR((crowd.people()[0].position - Eigen::Vector2d(3, 2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((crowd.people()[0].velocity - Eigen::Vector2d(0, 2)).norm(), 0.0, 1e-12);
  crowd.step(2.5, 3.0, nullptr);  // past the 10 m end
  const PersonState& p = crowd.people()[0];
  EXPECT_TRUE(p.arrived);
  EXPECT_TRUE(p.present);
  EXPECT_DOUBLE_EQ(p.arrival_time, 5.0);
  EXPECT_EQ(p.position, Eigen::Vector2d(0, 4));
}

TEST(CrowdReplay, InterpolatesSamplesWithinItsPresenceWindow) {
  HumanSpec h;
  h.model = HumanSpec::Model::kReplay;
  h.id = 4;
  h.samples = {{1.0, {0, 0}}, {2.0, {1, 0}}, {4.0, {1, 3}}};
  Crowd crowd({h}, nullptr, {}, 1);
  EXPECT_FALSE(crowd.people()[0].present);  // t = 0, before the first sample
  struct Expect {
    double t;
    Eigen::Vector2d position, velocity;
    bool present, arrived;
  };
  const Expect expected[] = {
      {0.5, {0, 0}, {0, 0}, false, false},    {1.0, {0, 0}, {1, 0}, true, false},
      {1.5, {0.5, 0}, {1, 0}, true, false},   {2.0, {1, 0}, {0, 1.5}, true, false},
      {3.0, {1, 1.5}, {0, 1.5}, true, false}, {4.0, {1, 3}, {0, 1.5}, true, true},
      {4.5, {1, 3}, {0, 0}, false, true},
  };
  double t = 0.0;
  for (const Expect& e : expected) {
    crowd.step(t, e.t - t, nullptr);
    t = e.t;
    const PersonState& p = crowd.people()[0];
    EXPECT_NEAR((p.position - e.position).norm(), 0.0, 1e-12) << "t " << t;
    EXPECT_NEAR((p.velocity - e.velocity).norm(), 0.0, 1e-12) << "t " << t;
    EXPECT_EQ(p.present, e.present) << "t " << t;
    EXPECT_EQ(p.arrived, e.arrived) << "t " << t;
  }
  EXPECT_DOUBLE_EQ(crowd.people()[0].arrival_time, 4.0);
  EXPECT_NEAR(crowd.people()[0].path_length, 4.0, 1e-12);
}

TEST(CrowdReplay, APersonWaitsAtTheirEntryUntilTheRobotIsClearOfIt) {
  // Enters at t = 1 s at the origin, walks 1 m/s along +x; another enters far away.
  HumanSpec near, far;
  near.model = far.model = HumanSpec::Model::kReplay;
  near.id = 1;
  far.id = 2;
  near.samples = {{1.0, {0, 0}}, {3.0, {2, 0}}};
  far.samples = {{1.0, {10, 0}}, {3.0, {12, 0}}};
  const double dt = 0.01;
  auto run = [&](bool with_robot) {
    Crowd crowd({near, far}, nullptr, {}, 1);
    RobotDisc robot;  // stands on the entry until t = 2 s, then is 5 m away
    for (int k = 0; k < 500; ++k) {
      const double t = k * dt;
      robot.position = t < 2.0 ? Eigen::Vector2d(0.3, 0.0) : Eigen::Vector2d(0.0, 5.0);
      crowd.step(t, dt, with_robot ? &robot : nullptr);
      const PersonState& p = crowd.people()[0];
      if (with_robot && t + dt < 2.0 - 1e-9) {
        EXPECT_FALSE(p.present) << "t " << t + dt;
      }
      if (with_robot && p.present) {
        EXPECT_GE((p.position - robot.position).norm(), p.radius + robot.radius + 0.5 - 1e-9) << "t " << t + dt;
      }
    }
    return crowd.people();
  };
  const auto with = run(true), without = run(false);
  EXPECT_NEAR(with[0].entry_delay, 1.0, dt + 1e-9);  // entered once the robot had gone at 2 s
  EXPECT_NEAR(with[0].arrival_time, 4.0, dt + 1e-9);  // the whole path later by the wait
  EXPECT_NEAR(with[0].path_length, 2.0, 1.0 * dt + 1e-9);  // the step it appears in is not walked
  EXPECT_DOUBLE_EQ(with[1].entry_delay, 0.0);  // far from the robot: on time
  EXPECT_DOUBLE_EQ(with[1].arrival_time, 3.0);
  EXPECT_DOUBLE_EQ(without[0].entry_delay, 0.0);  // no robot (the counterfactual): on time
  EXPECT_DOUBLE_EQ(without[0].arrival_time, 3.0);
}

TEST(CrowdGait, PhaseStrideAndHeadingFollowTheWalk) {
  HumanSpec h = walker(1, {0, 0}, {{0, 2.8}}, HumanSpec::Model::kScripted);
  h.remain_at_goal = true;
  h.height = 1.8;
  h.start_time = 1.0;
  Crowd crowd({h}, nullptr, {}, 1);
  EXPECT_EQ(crowd.bodies()[0].stride, 0.0);                 // standing until t = 1
  EXPECT_NEAR(crowd.bodies()[0].heading, M_PI / 2, 1e-12);  // facing its way
  crowd.step(0.0, 1.0, nullptr);
  EXPECT_EQ(crowd.bodies()[0].gait_phase, 0.0);
  crowd.step(1.0, 1.4 / 1.3, nullptr);  // 1.4 m at 1.3 m/s: one gait cycle
  PersonBody b = crowd.bodies()[0];
  EXPECT_NEAR(b.gait_phase, 2 * M_PI, 1e-9);
  EXPECT_NEAR(b.stride, 0.3, 1e-9);
  EXPECT_NEAR(b.heading, M_PI / 2, 1e-12);
  EXPECT_EQ(b.height, 1.8);
  EXPECT_EQ(b.id, 1);
  EXPECT_TRUE(b.present);
  crowd.step(1.0 + 1.4 / 1.3, 5.0, nullptr);  // arrives, stands
  b = crowd.bodies()[0];
  EXPECT_NEAR(b.gait_phase, 4 * M_PI, 1e-9);  // unwrapped
  EXPECT_EQ(b.stride, 0.0);
  EXPECT_NEAR(b.heading, M_PI / 2, 1e-12);  // held while standing
}

TEST(CrowdGait, BodiesFlagAbsentPeople) {
  Crowd crowd({walker(1, {0, 0}, {{1, 0}}, HumanSpec::Model::kScripted)}, nullptr, {}, 1);
  crowd.step(0.0, 2.0, nullptr);
  ASSERT_EQ(crowd.bodies().size(), 1u);
  EXPECT_FALSE(crowd.bodies()[0].present);
}

std::vector<HumanSpec> busy_scene() {
  std::vector<HumanSpec> specs;
  for (int k = 0; k < 6; ++k) {
    const double a = k * M_PI / 3;
    const Eigen::Vector2d at(4 * std::cos(a), 4 * std::sin(a));
    specs.push_back(walker(k + 1, at, {-at}));
  }
  return specs;
}

TEST(CrowdDeterminism, SameSeedSameRunOtherSeedOtherRun) {
  const RobotDisc robot{{0.5, 0.2}, {0.3, 0}, 0.4};
  Crowd a(busy_scene(), nullptr, {}, 42), b(busy_scene(), nullptr, {}, 42),
      c(busy_scene(), nullptr, {}, 43);
  const History ha = simulate(a, 10.0, &robot), hb = simulate(b, 10.0, &robot),
                hc = simulate(c, 10.0, &robot);
  bool differs = false;
  for (std::size_t k = 0; k < ha.size(); ++k) {
    for (std::size_t i = 0; i < ha[k].size(); ++i) {
      ASSERT_EQ(ha[k][i].position, hb[k][i].position);
      ASSERT_EQ(ha[k][i].velocity, hb[k][i].velocity);
      differs = differs || ha[k][i].position != hc[k][i].position;
    }
  }
  EXPECT_TRUE(differs);
}

TEST(CrowdDeterminism, ARobotFarAwayChangesNothing) {
  const RobotDisc far{{0, 300}, {1, 0}, 0.4};
  Crowd with(busy_scene(), nullptr, {}, 9), without(busy_scene(), nullptr, {}, 9);
  const History hw = simulate(with, 10.0, &far), ho = simulate(without, 10.0);
  for (std::size_t k = 0; k < hw.size(); ++k)
    for (std::size_t i = 0; i < hw[k].size(); ++i)
      ASSERT_EQ(hw[k][i].position, ho[k][i].position) << "step " << k << " person " << i;
}

TEST(Crowd, RejectsInvalidPeople) {
  EXPECT_THROW(Crowd({walker(1, {0, 0}, {})}, nullptr, {}, 1), std::invalid_argument);
  HumanSpec slow = walker(1, {0, 0}, {{1, 0}});
  slow.speed = 0.0;
  EXPECT_THROW(Crowd({slow}, nullptr, {}, 1), std::invalid_argument);
  HumanSpec replay;
  replay.model = HumanSpec::Model::kReplay;
  EXPECT_THROW(Crowd({replay}, nullptr, {}, 1), std::invalid_argument);
  replay.samples = {{1.0, {0, 0}}, {1.0, {1, 0}}};
  EXPECT_THROW(Crowd({replay}, nullptr, {}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::sim
