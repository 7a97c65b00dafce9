#include "lio/scan_registration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/random.hpp"
#include "formats/pcd.hpp"
#include "lio/voxel_downsample.hpp"

namespace stepaside::lio {
namespace {

constexpr double kDeg = M_PI / 180.0;

double rotation_error(const Pose3& a, const Pose3& b) { return so3_log(a.q.conjugate() * b.q).norm(); }

// A 10 m x 8 m x 3 m room with a box and a pillar, so that all six degrees of freedom are
// constrained; points sampled uniformly on its surfaces (map frame).
std::vector<Eigen::Vector3d> sample_room(Rng& rng, int n) {
  std::vector<Eigen::Vector3d> pts;
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  for (int i = 0; i < n; ++i) {
    switch (i % 9) {
      case 0: pts.emplace_back(u(-5, 5), u(-4, 4), 0.0); break;
      case 1: pts.emplace_back(u(-5, 5), u(-4, 4), 3.0); break;
      case 2: pts.emplace_back(-5.0, u(-4, 4), u(0, 3)); break;
      case 3: pts.emplace_back(5.0, u(-4, 4), u(0, 3)); break;
      case 4: pts.emplace_back(u(-5, 5), -4.0, u(0, 3)); break;
      case 5: pts.emplace_back(u(-5, 5), 4.0, u(0, 3)); break;
      case 6: pts.emplace_back(u(1.5, 2.5), u(0.5, 1.5), 1.0); break;  // box top
      case 7: pts.emplace_back(1.5, u(0.5, 1.5), u(0, 1)); break;        // box side
      default: {                                                       // pillar, r = 0.3 m
        const double a = u(0, 2 * M_PI);
        pts.emplace_back(-2.0 + 0.3 * std::cos(a), -1.5 + 0.3 * std::sin(a), u(0, 3));
      }
    }
  }
  return pts;
}

struct SyntheticScene {
  VoxelHashMap map;
  Pose3 T_map_scan;
  std::vector<Eigen::Vector3d> scan;  // scan frame
};

SyntheticScene make_scene(Rng& rng, const Pose3& T_map_scan, double noise) {
  SyntheticScene s;
  s.map.insert(sample_room(rng, 80000));
  s.T_map_scan = T_map_scan;
  const Pose3 T_scan_map = T_map_scan.inverse();
  for (const auto& p : sample_room(rng, 8000))  // other samples than the map's
    s.scan.push_back(T_scan_map * p + noise * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
  return s;
}

const Pose3 kTruth(quaternion_from_rpy(-1.0 * kDeg, 2.0 * kDeg, 5.0 * kDeg), Eigen::Vector3d(0.3, -0.2, 0.1));

TEST(ScanRegistration, RecoversAKnownTransformOnASyntheticRoom) {
  Rng rng(21);
  const auto s = make_scene(rng, kTruth, 0.01);
  const auto r = register_scan(s.map, s.scan, Pose3());
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.converged);
  EXPECT_LT((r.T_map_scan.t - s.T_map_scan.t).norm(), 0.01);
  EXPECT_LT(rotation_error(r.T_map_scan, s.T_map_scan), 0.1 * kDeg);
  EXPECT_LT(r.rms_residual, 0.05);  // the 1 cm noise plus the pillar's curvature, not the initial 0.4 m error
  EXPECT_GT(r.correspondences, 4000);
}

TEST(ScanRegistration, RobustToOutliers) {
  Rng rng(22);
  auto s = make_scene(rng, kTruth, 0.01);
  // 25% of the scan is clutter inside the room (people, furniture not in the map).
  const std::size_t n = s.scan.size();
  for (std::size_t i = 0; i < n / 3; ++i)
    s.scan.push_back(s.T_map_scan.inverse() * Eigen::Vector3d(rng.uniform(-4, 4), rng.uniform(-3, 3), rng.uniform(0.2, 2.8)));
  const auto r = register_scan(s.map, s.scan, Pose3());
  ASSERT_TRUE(r.valid);
  EXPECT_LT((r.T_map_scan.t - s.T_map_scan.t).norm(), 0.02);
  EXPECT_LT(rotation_error(r.T_map_scan, s.T_map_scan), 0.2 * kDeg);
}

TEST(ScanRegistration, NoOverlapIsReportedAndLeavesThePose) {
  Rng rng(23);
  auto s = make_scene(rng, kTruth, 0.01);
  const Pose3 far(Eigen::Quaterniond::Identity(), Eigen::Vector3d(100.0, 0.0, 0.0));
  const auto r = register_scan(s.map, s.scan, far);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.correspondences, 0);
  EXPECT_TRUE(r.T_map_scan.t.isApprox(far.t));
}

TEST(ScanRegistration, APlaneLeavesItsInPlaneMotionUnconstrained) {
  // Only a floor: x, y and yaw are free. The information matrix must say so, and the step
  // along them must stay finite (no NaN from a singular system).
  Rng rng(24);
  VoxelHashMap map;
  std::vector<Eigen::Vector3d> floor, scan;
  for (int i = 0; i < 20000; ++i) floor.emplace_back(rng.uniform(-5, 5), rng.uniform(-5, 5), 0.0);
  map.insert(floor);
  for (int i = 0; i < 3000; ++i) scan.emplace_back(rng.uniform(-4, 4), rng.uniform(-4, 4), -0.05);
  const auto r = register_scan(map, scan, Pose3());
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.T_map_scan.t.allFinite());
  EXPECT_NEAR(r.T_map_scan.t.z(), 0.05, 0.005);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(r.information);
  EXPECT_LT(eig.eigenvalues()(2), 1e-6 * eig.eigenvalues()(5));  // three free directions
}

// The matcher on real data: koide3/fast_gicp's test pair, a 32-beam scan pair 0.5 m apart.
TEST(ScanRegistrationReal, FastGicpPairWithin5cmAndHalfADegree) {
  const auto dir = std::filesystem::path(STEPASIDE_SHARED_DIR) / "data" / "lidar" / "fast_gicp_pair";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "reference data not found at " << dir << " (../shared absent)";
  // relative.txt is T_target_source (fast_gicp's test: target 251370668, source 251371071),
  // i.e. the source scan's pose in the target scan's frame.
  std::ifstream in(dir / "relative.txt");
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) in >> T(i / 4, i % 4);
  ASSERT_TRUE(in) << "cannot read relative.txt";
  const Pose3 truth(Eigen::Matrix3d(T.topLeftCorner<3, 3>()), Eigen::Vector3d(T.topRightCorner<3, 1>()));

  auto load = [&](const char* name) {
    std::vector<Eigen::Vector3d> pts;
    for (const auto& p : formats::read_pcd(dir / name).frame.points) {
      const Eigen::Vector3d v(p.x, p.y, p.z);
      if (v.norm() > 0.5) pts.push_back(v);  // drops the (0, 0, 0) invalid returns (blind range)
    }
    return pts;
  };
  VoxelHashMap map;
  map.insert(load("251370668.pcd"));
  const auto source = voxel_downsample(load("251371071.pcd"), 0.25);
  const auto r = register_scan(map, source, Pose3());
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.converged);
  const double dt = (r.T_map_scan.t - truth.t).norm();
  const double dr = rotation_error(r.T_map_scan, truth);
  RecordProperty("translation_error_m", std::to_string(dt));
  RecordProperty("rotation_error_deg", std::to_string(dr / kDeg));
  std::printf("fast_gicp pair: translation error %.4f m, rotation error %.4f deg, %d iterations, %d correspondences, rms %.4f m\n",
              dt, dr / kDeg, r.iterations, r.correspondences, r.rms_residual);
  EXPECT_LT(dt, 0.05);
  EXPECT_LT(dr, 0.5 * kDeg);
}

}  // namespace
}  // namespace stepaside::lio
