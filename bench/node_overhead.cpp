// What `stepaside node` adds per control cycle over the in-process Pipeline (issue 8: <= 1 ms):
// taking the DDS samples (Cyclone deserialises a PointCloud2 on take; a Livox CustomMsg is
// taken as its CDR bytes and decoded by livox_cdr), converting them to Pipeline inputs and
// publishing the twist, odometry, markers and state. The Pipeline's own push_* and step are
// excluded: the time is the node's own account (NodeStats::overhead_ms), reported through
// manual timing. The robot's side is simulated beforehand (the 8 m corridor of the DDS
// closed-loop test, a MID360 frame of about 20,000 points, the IMU and the true odometry per
// period) and published from a second participant in the same process, one period per cycle.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "formats/map_server.hpp"
#include "ros2/dds.hpp"
#include "ros2/messages.hpp"
#include "ros2/node.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace stepaside;
using namespace stepaside::ros2;
using Clock = std::chrono::steady_clock;

constexpr int kPeriods = 50;  // simulated once, then published in turn with advancing stamps

const std::filesystem::path kSource = STEPASIDE_SOURCE_DIR;

std::vector<sim::SensorData> simulate_corridor() {
  sim::Scenario sc = sim::load_scenario(kSource / "tests/ros2/corridor_dds.yaml");
  sc.duration = 0.1 * kPeriods;
  sim::Simulator sim(sc);
  std::vector<sim::SensorData> periods;
  while (!sim.done()) periods.push_back(sim.advance({0.5, 0.0, 0.0}));
  return periods;
}

// stepaside sim --dds's side of the wire.
class Robot {
 public:
  Robot(std::uint32_t domain, const std::string& lidar_format) : participant_(domain) {
    if (lidar_format == "pointcloud2")
      cloud_.emplace(participant_, sensor_msgs_msg_dds__PointCloud2__desc, "/livox/lidar", QosProfile::sensor_data());
    else
      livox_.emplace(participant_, livox_ros_driver2_msg_dds__CustomMsg__desc, "/livox/lidar",
                     QosProfile::sensor_data());
    imu_.emplace(participant_, sensor_msgs_msg_dds__Imu__desc, "/livox/imu", QosProfile::sensor_data());
    odometry_.emplace(participant_, nav_msgs_msg_dds__Odometry__desc, "/ground_truth/odom",
                      QosProfile::default_profile());
  }

  bool connected() const {
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (Clock::now() < deadline) {
      const std::uint32_t lidar = cloud_ ? cloud_->matched() : livox_->matched();
      if (lidar > 0 && imu_->matched() > 0 && odometry_->matched() > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  /// One period, its stamps moved on by `shift` s (the simulated periods repeat).
  void publish(const sim::SensorData& d, double shift) {
    for (PointFrame f : d.lidar_frames) {
      f.stamp += shift;
      if (cloud_) {
        to_dds(f, "livox_frame", cloud_msg_);
        cloud_->write(cloud_msg_.message);
      } else {
        to_dds(f, "livox_frame", livox_msg_);
        livox_->write(livox_msg_.message);
      }
    }
    for (const ImuSample& s : d.imu) imu_->write(to_dds(s, s.stamp + shift, "livox_imu", 1.0));
    odometry_->write(
        to_dds_odometry(d.truth.T_world_base, d.truth.velocity, d.truth.t + shift, "map", "base_link"));
  }

 private:
  Participant participant_;
  std::optional<Writer<sensor_msgs_msg_dds__PointCloud2_>> cloud_;
  std::optional<Writer<livox_ros_driver2_msg_dds__CustomMsg_>> livox_;
  std::optional<Writer<sensor_msgs_msg_dds__Imu_>> imu_;
  std::optional<Writer<nav_msgs_msg_dds__Odometry_>> odometry_;
  PointCloud2Out cloud_msg_;
  CustomMsgOut livox_msg_;
};

void node_cycle(benchmark::State& state, const std::string& lidar_format) {
  static const std::vector<sim::SensorData> periods = simulate_corridor();
  const OccupancyGrid map = formats::load_map(kSource / "scenarios/maps/corridor.yaml");
  Ros2NodeConfig config;
  config.lidar_format = lidar_format;
  config.odometry_topic = "/ground_truth/odom";
  config.imu_accel_in_g = false;
  config.goal = {8.0, 0.0, 0.0};
  config.pipeline.perception = "truth";
  // A domain of its own; one that another process holds (its ports taken) is skipped.
  std::unique_ptr<Ros2Node> node_owner;
  for (int attempt = 0; attempt < 20 && !node_owner; ++attempt) {
    config.domain_id = 160 + (::getpid() + 3 * attempt) % 70;
    try {
      node_owner = std::make_unique<Ros2Node>(config, &map);
    } catch (const DdsError&) {
    }
  }
  if (!node_owner) {
    state.SkipWithError("no free DDS domain in 160..229");
    return;
  }
  Ros2Node& node = *node_owner;
  Robot robot(static_cast<std::uint32_t>(config.domain_id), lidar_format);
  if (!robot.connected()) {
    state.SkipWithError("the node's readers did not match the robot's writers within 10 s");
    return;
  }
  const double span = 0.1 * static_cast<double>(periods.size());
  std::size_t k = 0, points = 0;
  for (auto _ : state) {
    const sim::SensorData& d = periods[k % periods.size()];
    robot.publish(d, span * static_cast<double>(k / periods.size()));
    ++k;
    for (const PointFrame& f : d.lidar_frames) points += f.points.size();
    const std::size_t cycles = node.stats().cycles;
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    while (node.stats().cycles == cycles && Clock::now() < deadline) node.spin_once(std::chrono::milliseconds(5));
    if (node.stats().cycles == cycles) {
      state.SkipWithError("the node ran no cycle within 2 s of a period's data");
      return;
    }
    state.SetIterationTime(1e-3 * node.stats().overhead_ms.back());
  }
  if (node.stats().lidar_frames == 0) state.SkipWithError("no LiDAR frame reached the node");
  // The median cycle of this run: the time above is a mean, which one preempted cycle on a
  // loaded machine pulls up.
  const std::vector<double>& all = node.stats().overhead_ms;
  const auto n = static_cast<std::ptrdiff_t>(std::min<std::size_t>(all.size(), state.iterations()));
  if (n == 0) return;
  std::vector<double> cycles(all.end() - n, all.end());
  std::nth_element(cycles.begin(), cycles.begin() + static_cast<std::ptrdiff_t>(cycles.size() / 2), cycles.end());
  state.counters["cycle_median_ms"] = cycles[cycles.size() / 2];
  state.counters["points_per_cycle"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
  state.counters["frames_taken"] = static_cast<double>(node.stats().lidar_frames);
}

void BM_NodeOverheadPointCloud2(benchmark::State& state) { node_cycle(state, "pointcloud2"); }
void BM_NodeOverheadLivoxCustom(benchmark::State& state) { node_cycle(state, "livox_custom"); }

BENCHMARK(BM_NodeOverheadPointCloud2)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(100);
BENCHMARK(BM_NodeOverheadLivoxCustom)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(100);

}  // namespace
