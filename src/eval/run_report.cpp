#include "eval/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace stepaside::eval {

extern const char* const kRunReportTemplate;  // run_report.html, embedded at build time

namespace {

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = static_cast<unsigned char>(bytes[i]);
    const std::uint32_t b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const std::uint32_t b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const std::uint32_t v = b0 << 16 | b1 << 8 | b2;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kAlphabet[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

// Occupancy as run-length pairs [value, count] over the row-major cells (0 free, 1 occupied,
// 2 unknown): compact for the mostly-uniform maps of buildings.
nlohmann::json run_lengths(const OccupancyGrid& g) {
  nlohmann::json runs = nlohmann::json::array();
  int current = -1, count = 0;
  for (std::int8_t c : g.cells) {
    const int v = c == OccupancyGrid::kOccupied ? 1 : c == OccupancyGrid::kUnknown ? 2 : 0;
    if (v == current) {
      ++count;
      continue;
    }
    if (count) runs.push_back({current, count});
    current = v;
    count = 1;
  }
  if (count) runs.push_back({current, count});
  return runs;
}

double round_to(double v, double step) { return std::round(v / step) * step; }

// Poses along a trajectory for queries in increasing time: the cursor only moves forward, so a
// frame's time-ordered points cost one pass over the samples.
class TrajectoryCursor {
 public:
  TrajectoryCursor(const std::vector<StampedPose>& poses, const Pose3& fallback) : poses_(poses), fallback_(fallback) {}
  Pose3 at(Time t) {
    if (poses_.empty()) return fallback_;
    if (t <= poses_.front().t) return poses_.front().pose;
    while (i_ < poses_.size() && poses_[i_].t < t) ++i_;
    if (i_ == poses_.size()) return poses_.back().pose;
    const double s = (t - poses_[i_ - 1].t) / std::max(1e-12, poses_[i_].t - poses_[i_ - 1].t);
    return Pose3::interpolate(poses_[i_ - 1].pose, poses_[i_].pose, s);
  }

 private:
  const std::vector<StampedPose>& poses_;
  Pose3 fallback_;
  std::size_t i_ = 1;
};

}  // namespace

RunReportBuilder::RunReportBuilder(const sim::Scenario& sc, const sim::StaticWorld& world, std::string controller,
                                   const Pose3& T_base_lidar, const RunReportConfig& config)
    : config_(config), T_base_lidar_(T_base_lidar) {
  const OccupancyGrid& g = world.map();
  nlohmann::json boxes = nlohmann::json::array(), cylinders = nlohmann::json::array();
  for (const auto& b : world.boxes()) boxes.push_back({b.center.x(), b.center.y(), b.size.x(), b.size.y(), b.yaw});
  for (const auto& c : world.cylinders()) cylinders.push_back({c.center.x(), c.center.y(), c.radius});
  nlohmann::json people = nlohmann::json::array();
  for (const auto& h : sc.humans) {
    const char* model = h.model == sim::HumanSpec::Model::kSocialForce ? "social_force"
                        : h.model == sim::HumanSpec::Model::kScripted  ? "scripted"
                                                                       : "replay";
    people.push_back({{"id", h.id}, {"model", model}, {"radius", h.radius}});
  }
  nlohmann::json goal;
  if (sc.robot.task.kind == Task::Kind::kGoTo)
    goal = {sc.robot.task.goal.x(), sc.robot.task.goal.y(), sc.robot.task.goal.yaw};
  data_ = {{"scenario", sc.name},
           {"description", sc.description},
           {"controller", std::move(controller)},
           {"seed", sc.seed},
           {"duration", sc.duration},
           {"map", {{"width", g.width}, {"height", g.height}, {"resolution", g.resolution},
                    {"origin", {g.origin.x(), g.origin.y()}}, {"runs", run_lengths(g)}}},
           {"boxes", boxes},
           {"cylinders", cylinders},
           {"robot", {{"footprint", {sc.robot.footprint.x(), sc.robot.footprint.y()}},
                      {"start", {sc.robot.start.x(), sc.robot.start.y(), sc.robot.start.yaw}},
                      {"goal", goal}}},
           {"people", people},
           {"frames", nlohmann::json::array()}};
}

void RunReportBuilder::add(const sim::SensorData& data, const std::vector<double>& clearances) {
  const sim::GroundTruth& truth = data.truth;
  nlohmann::json people = nlohmann::json::array();
  double min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < truth.people.size(); ++i) {
    const auto& p = truth.people[i];
    if (!p.present) continue;
    people.push_back({p.id, round_to(p.position.x(), 0.001), round_to(p.position.y(), 0.001), round_to(p.heading, 0.001),
                      round_to(p.velocity.norm(), 0.001)});
    if (i < clearances.size()) min_clearance = std::min(min_clearance, clearances[i]);
  }
  nlohmann::json frame{{"t", round_to(data.time, 1e-4)},
                       {"robot", {round_to(truth.base.x(), 0.001), round_to(truth.base.y(), 0.001), round_to(truth.base.yaw, 0.001)}},
                       {"speed", round_to(std::hypot(truth.velocity.vx, truth.velocity.vy), 0.001)},
                       {"people", people},
                       {"clearance", std::isfinite(min_clearance) ? nlohmann::json(round_to(min_clearance, 0.001)) : nlohmann::json()}};

  // Keep the trajectory of the last two periods: a frame's points reach back one period.
  recent_poses_.insert(recent_poses_.end(), data.truth_poses.begin(), data.truth_poses.end());
  const Time keep_from = data.time - 0.25;
  recent_poses_.erase(recent_poses_.begin(),
                      std::find_if(recent_poses_.begin(), recent_poses_.end(), [&](const StampedPose& p) { return p.t >= keep_from; }));
  if (!data.lidar_frames.empty()) {
    const PointFrame& f = data.lidar_frames.back();
    // Place candidate points (a few times the display budget, evenly thinned) with the pose at
    // their own time; keep what stands between floor and ceiling (seen from above, those
    // returns are only noise), then thin to the budget.
    const std::size_t candidates = 4 * static_cast<std::size_t>(config_.max_points_per_frame);
    const std::size_t step = std::max<std::size_t>(1, f.points.size() / std::max<std::size_t>(1, candidates));
    TrajectoryCursor trajectory(recent_poses_, truth.T_world_base);
    std::vector<std::pair<Eigen::Vector3d, std::int32_t>> kept;
    for (std::size_t k = 0; k < f.points.size(); k += step) {
      const LidarPoint& p = f.points[k];
      const Pose3 T_world_lidar = trajectory.at(f.stamp + p.dt) * T_base_lidar_;
      const Eigen::Vector3d w = T_world_lidar * Eigen::Vector3d(p.x, p.y, p.z);
      if (w.z() > config_.floor_height && w.z() < config_.top_height) kept.emplace_back(w, p.label);
    }
    const std::size_t n = kept.size();
    const std::size_t stride = std::max<std::size_t>(1, (n + config_.max_points_per_frame - 1) / config_.max_points_per_frame);
    std::string xy, labels;
    for (std::size_t i = 0; i < n; i += stride) {
      const auto& [w, label] = kept[i];
      // Centimetres in int16: +-327 m around the origin, ample for a building.
      for (double c : {w.x(), w.y()}) {
        const auto v = static_cast<std::int16_t>(std::clamp(std::lround(c * 100.0), -32767L, 32767L));
        xy.append(reinterpret_cast<const char*>(&v), 2);
      }
      labels += static_cast<char>(std::clamp(label, 0, 255));
    }
    frame["lidar"] = {{"xy", base64(xy)}, {"labels", base64(labels)}};
  }
  data_["frames"].push_back(std::move(frame));
}

void RunReportBuilder::write(const std::filesystem::path& path, const nlohmann::json& summary) const {
  nlohmann::json all = data_;
  all["summary"] = summary;
  // Inside <script>, "</" would end the element; JSON allows escaping the slash.
  std::string json = all.dump();
  for (std::size_t pos = 0; (pos = json.find("</", pos)) != std::string::npos; pos += 3) json.replace(pos, 2, "<\\/");
  std::string page = kRunReportTemplate;
  const std::string marker = "/*STEPASIDE_RUN_DATA*/null";
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("run_report.html lacks the data marker");
  page.replace(at, marker.size(), json);
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the report", path.string()));
  out << page;
}

}  // namespace stepaside::eval
