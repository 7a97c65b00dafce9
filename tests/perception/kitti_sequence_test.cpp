#include "perception/kitti_sequence.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "perception/perception_step.hpp"
#include "common/temp_dir.hpp"

namespace stepaside::perception {
namespace {

const std::filesystem::path kKitti = std::filesystem::path(STEPASIDE_SHARED_DIR) / "data/lidar/kitti_patchworkpp";

// Six real KITTI scans of a static street (the car drives ~7 m/s), placed with scan-to-scan
// GICP poses: every confirmed track would be a false one.
TEST(KittiSequence, StaticStreetGivesNoConfirmedTracks) {
  if (!std::filesystem::exists(kKitti / "poses_gicp.txt"))
    GTEST_SKIP() << "no reference data at " << kKitti << " (set STEPASIDE_SHARED_DIR)";
  const std::vector<PosedScan> scans = read_kitti_sequence(kKitti, kKitti / "poses_gicp.txt");
  ASSERT_EQ(scans.size(), 6u);
  EXPECT_GT(scans[0].points.size(), 120000u);
  EXPECT_NEAR((scans[5].T_world_sensor.t - scans[0].T_world_sensor.t).norm(), 3.57, 0.1);
  PerceptionStep step;
  std::size_t dynamic = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    PosedCloud cloud;
    for (const Eigen::Vector3f& p : scans[k].points) cloud.points.push_back((scans[k].T_world_sensor * p.cast<double>()).cast<float>());
    cloud.origins.assign(cloud.points.size(), scans[k].T_world_sensor.t.cast<float>());
    const PerceptionFrame out = step.process(0.1 * static_cast<double>(k), cloud);
    ASSERT_TRUE(out.accepted);
    EXPECT_TRUE(out.tracks.empty()) << "scan " << k;
    for (std::uint8_t d : out.detection.dynamic) dynamic += d;
  }
  std::cout << "KITTI 6 scans: " << dynamic << " dynamic points in all\n";
}

class KittiFiles : public testing::TempDirTest {};

TEST_F(KittiFiles, MalformedFilesAreRejectedWithTheirName) {
  const auto bin = dir_ / "000000.bin";
  { std::ofstream(bin, std::ios::binary) << std::string(16 * 3, '\0'); }
  const auto poses = dir_ / "poses.txt";
  { std::ofstream(poses) << "1 0 0 0 0 1 0 0 0 0 1 0\n"; }
  EXPECT_EQ(read_kitti_sequence(dir_, poses).at(0).points.size(), 3u);

  { std::ofstream(poses) << "1 0 0 0 0 1 0 0 0 0 1\n"; }  // 11 numbers
  EXPECT_THROW(read_kitti_sequence(dir_, poses), std::runtime_error);
  { std::ofstream(poses) << "2 0 0 0 0 1 0 0 0 0 1 0\n"; }  // not a rotation
  EXPECT_THROW(read_kitti_sequence(dir_, poses), std::runtime_error);
  { std::ofstream(poses) << "1 0 0 0 0 1 0 0 0 0 1 nan\n"; }
  EXPECT_THROW(read_kitti_sequence(dir_, poses), std::runtime_error);
  { std::ofstream(poses) << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n"; }  // two poses, one scan
  EXPECT_THROW(read_kitti_sequence(dir_, poses), std::runtime_error);
  { std::ofstream(poses) << "1 0 0 0 0 1 0 0 0 0 1 0\n"; }
  { std::ofstream(bin, std::ios::binary) << std::string(17, '\0'); }  // not whole points
  try {
    read_kitti_sequence(dir_, poses);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("000000.bin"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_kitti_sequence(dir_ / "missing", poses), std::runtime_error);
}

}  // namespace
}  // namespace stepaside::perception
