#include "formats/sensor_log.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "common/temp_dir.hpp"

namespace stepaside::formats {
namespace {

using ::testing::HasSubstr;

using SensorLogTest = testing::TempDirTest;

TEST_F(SensorLogTest, RoundTrip) {
  PointFrame f1{0.0, {{1.f, 2.f, 3.f, 40.f, 0.001f, kLabelStatic, 2}, {-1.f, 0.5f, 0.f, 200.f, 0.09f, 3, 1}}};
  PointFrame empty{0.1, {}};
  {
    SensorLogWriter w(dir_, {{"scenario", "x"}});
    w.write(f1);
    w.write(empty);
    w.write(ImuSample{0.005, {0.1, -0.2, 0.3}, {0.0, 0.1, 9.81}});
    w.write(StampedPose{0.005, Pose3(quaternion_from_rpy(0.1, 0.0, 1.0), Eigen::Vector3d(1, 2, 0.3))});
    w.write(PersonSample{0.1, 3, {4.0, 5.0}, {-1.0, 0.0}});
  }
  const SensorLog log = read_sensor_log(dir_);
  EXPECT_EQ(log.meta["scenario"], "x");
  ASSERT_EQ(log.frames.size(), 2u);
  ASSERT_EQ(log.frames[0].points.size(), 2u);
  EXPECT_EQ(log.frames[0].points[1].label, 3);
  EXPECT_EQ(log.frames[0].points[1].line, 1);
  EXPECT_FLOAT_EQ(log.frames[0].points[1].dt, 0.09f);
  EXPECT_TRUE(log.frames[1].points.empty());
  EXPECT_DOUBLE_EQ(log.frames[1].stamp, 0.1);
  ASSERT_EQ(log.imu.size(), 1u);
  EXPECT_NEAR(log.imu[0].accel.z(), 9.81, 1e-9);
  ASSERT_EQ(log.poses.size(), 1u);
  EXPECT_NEAR(log.poses[0].pose.yaw(), 1.0, 1e-6);
  ASSERT_EQ(log.people.size(), 1u);
  EXPECT_EQ(log.people[0].id, 3);
}

TEST_F(SensorLogTest, CorruptFilesAreClearErrors) {
  {
    SensorLogWriter w(dir_, {});
    w.write(PointFrame{0.0, {{1.f, 2.f, 3.f, 40.f, 0.0f, 0, 0}}});
  }
  // A point count that runs past the end of the file.
  std::filesystem::resize_file(dir_ / "lidar.bin", std::filesystem::file_size(dir_ / "lidar.bin") - 5);
  try {
    read_sensor_log(dir_);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("lidar.bin: frame 0: 1 points announced"));
  }
  { SensorLogWriter w(dir_, {}); }
  std::ofstream(dir_ / "imu.csv", std::ios::app) << "0.1,1,2,3,nan,5,6\n";
  try {
    read_sensor_log(dir_);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("imu.csv:2: 'nan' is not a finite number"));
  }
}

}  // namespace
}  // namespace stepaside::formats
