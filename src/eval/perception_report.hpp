#pragma once
// The report of `stepaside eval perception` on a scenario: one self-contained HTML page (no
// script, no network) with the figures and snapshots of frames spread over the run, each drawn
// twice from above: points coloured by their true label and by the detector's verdict, with the
// true people, the confirmed tracks' boxes and their velocity arrows.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "perception/perception_step.hpp"
#include "sim/controller.hpp"
#include "sim/scenario.hpp"

namespace stepaside::eval {

class PerceptionReport {
 public:
  PerceptionReport(const sim::Scenario& scenario, std::string pose_source, int snapshots);

  /// Offers a frame; it is kept if it is the first at or after the next snapshot time.
  void add(Time t, const sim::GroundTruth& truth, const perception::PosedCloud& cloud,
           const std::vector<std::int32_t>& labels, const perception::PerceptionFrame& out, double moving_speed);

  void write(const std::filesystem::path& path, const nlohmann::json& summary, const nlohmann::json& details) const;

 private:
  struct Snapshot {
    Time t = 0.0;
    Eigen::Vector2d robot = Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2f> points;
    std::vector<std::uint8_t> truth;     ///< 0 static, 1 moving person, 2 standing person / unknown
    std::vector<std::uint8_t> detected;  ///< 1 dynamic
    std::vector<sim::PersonState> people;
    std::vector<perception::Track> tracks;
  };

  std::string scenario_, description_, pose_source_;
  std::vector<Time> times_;
  std::vector<Snapshot> snapshots_;
};

}  // namespace stepaside::eval
