#include "eval/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <array>
#include <limits>
#include <optional>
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

// value * 100 rounded into an int16: lengths in centimetres (+-327 m around the origin, ample
// for a building), scores in hundredths.
void append_hundredths(std::string& bytes, double value) {
  const auto v = static_cast<std::int16_t>(std::lround(std::clamp(value * 100.0, -32767.0, 32767.0)));
  bytes.append(reinterpret_cast<const char*>(&v), 2);
}

bool finite(const Eigen::Vector2d& p) { return p.allFinite(); }

// Rounded to the centimetre, [x, y, x, y, ...]: polylines (band, paths) as plain JSON.
nlohmann::json polyline_cm(const std::vector<Eigen::Vector2d>& points, int& dropped) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : points) {
    if (!finite(p)) {
      ++dropped;
      continue;
    }
    out.push_back(round_to(p.x(), 0.01));
    out.push_back(round_to(p.y(), 0.01));
  }
  return out;
}

// The 95 % confidence ellipse of a 2D Gaussian: semi-axes sqrt(chi2_2(0.95) * lambda_i) along the
// covariance's eigenvectors (closed form for a symmetric 2x2), [x, y, major, minor, angle].
std::optional<std::array<double, 5>> ellipse95(const perception::PositionPrediction& p) {
  constexpr double kChi2TwoDof95 = 5.991;
  const Eigen::Matrix2d& c = p.covariance;
  if (!finite(p.mean) || !c.allFinite()) return std::nullopt;
  const double mean_var = 0.5 * (c(0, 0) + c(1, 1));
  const double half_diff = 0.5 * (c(0, 0) - c(1, 1));
  const double r = std::hypot(half_diff, 0.5 * (c(0, 1) + c(1, 0)));
  const double major = std::sqrt(kChi2TwoDof95 * std::max(0.0, mean_var + r));
  const double minor = std::sqrt(kChi2TwoDof95 * std::max(0.0, mean_var - r));
  const double angle = 0.5 * std::atan2(c(0, 1) + c(1, 0), 2.0 * half_diff);
  return std::array<double, 5>{round_to(p.mean.x(), 0.01), round_to(p.mean.y(), 0.01), round_to(major, 0.01),
                               round_to(minor, 0.01), round_to(angle, 0.01)};
}

nlohmann::json optional_number(const std::optional<double>& v, double step) {
  return v && std::isfinite(*v) ? nlohmann::json(round_to(*v, step)) : nlohmann::json();
}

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
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(config.field_cell) || !positive(config.field_period) || config.horizon_stride < 1 ||
      config.max_candidates < 1 || config.max_points_per_frame < 1)
    throw std::invalid_argument(fmt::format(
        "run report: field_cell ({}) and field_period ({}) must be positive, horizon_stride ({}), "
        "max_candidates ({}) and max_points_per_frame ({}) at least 1",
        config.field_cell, config.field_period, config.horizon_stride, config.max_candidates,
        config.max_points_per_frame));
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
           {"frames", nlohmann::json::array()},
           {"pipeline", nullptr},
           {"fields", nlohmann::json::array()},
           {"paths", nlohmann::json::array()}};
}

void RunReportBuilder::add(const sim::SensorData& data, const std::vector<double>& clearances,
                           const pipeline::Pipeline* pipeline) {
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
  // The points to draw. In full perception they are the pipeline's: placed by its odometry and
  // labelled by its free-space test. Otherwise the newest frame with the simulator's labels,
  // each point placed with the true pose at its time.
  std::vector<std::pair<Eigen::Vector3d, std::int32_t>> kept;
  if (pipeline && pipeline->config().perception == "full") {
    if (!data.lidar_frames.empty()) kept = pipeline_points(*pipeline);
  } else if (!data.lidar_frames.empty()) {
    const PointFrame& f = data.lidar_frames.back();
    // Place candidate points (a few times the display budget, evenly thinned) with the pose at
    // their own time; keep what stands between floor and ceiling (seen from above, those
    // returns are only noise), then thin to the budget.
    const std::size_t candidates = 4 * static_cast<std::size_t>(config_.max_points_per_frame);
    const std::size_t step = std::max<std::size_t>(1, f.points.size() / std::max<std::size_t>(1, candidates));
    TrajectoryCursor trajectory(recent_poses_, truth.T_world_base);
    for (std::size_t k = 0; k < f.points.size(); k += step) {
      const LidarPoint& p = f.points[k];
      const Pose3 T_world_lidar = trajectory.at(f.stamp + p.dt) * T_base_lidar_;
      const Eigen::Vector3d w = T_world_lidar * Eigen::Vector3d(p.x, p.y, p.z);
      if (in_band(w)) kept.emplace_back(w, p.label);
    }
  }
  add_lidar(frame, std::move(kept));
  if (pipeline) frame["cycle"] = cycle_json(*pipeline);
  data_["frames"].push_back(std::move(frame));
}

void RunReportBuilder::add_cycle(const pipeline::Pipeline& pipeline) {
  const pipeline::CycleDiagnostics& d = pipeline.diagnostics();
  const Command v = pipeline.perception().velocity();
  nlohmann::json frame{{"t", round_to(d.t, 1e-4)},
                       {"robot", {round_to(d.robot.x(), 0.001), round_to(d.robot.y(), 0.001), round_to(d.robot.yaw, 0.001)}},
                       {"speed", std::isfinite(v.vx) && std::isfinite(v.vy) ? round_to(std::hypot(v.vx, v.vy), 0.001) : 0.0},
                       {"people", nlohmann::json::array()},
                       {"clearance", nullptr}};
  add_lidar(frame, pipeline_points(pipeline));
  frame["cycle"] = cycle_json(pipeline);
  data_["frames"].push_back(std::move(frame));
}

void RunReportBuilder::set_duration(double seconds) {
  if (!(std::isfinite(seconds) && seconds >= 0.0))
    throw std::invalid_argument(fmt::format("run report: duration {} is not a time", seconds));
  data_["duration"] = seconds;
}

bool RunReportBuilder::in_band(const Eigen::Vector3d& w) const {
  return w.z() > config_.floor_height && w.z() < config_.top_height;
}

std::vector<std::pair<Eigen::Vector3d, std::int32_t>> RunReportBuilder::pipeline_points(
    const pipeline::Pipeline& pipeline) const {
  std::vector<std::pair<Eigen::Vector3d, std::int32_t>> kept;
  const pipeline::PerceptionFrontEnd& perception = pipeline.perception();
  for (const Eigen::Vector3d& w : perception.static_points())
    if (in_band(w)) kept.emplace_back(w, kLabelStatic);
  for (const Eigen::Vector3d& w : perception.dynamic_points())
    if (in_band(w)) kept.emplace_back(w, 1);
  return kept;
}

void RunReportBuilder::add_lidar(nlohmann::json& frame, std::vector<std::pair<Eigen::Vector3d, std::int32_t>> kept) const {
  if (kept.empty()) return;
  // Dynamic points are few and they matter: all of them (up to the budget) go first, the
  // static ones are thinned evenly to what is left of it.
  const auto first_static = std::stable_partition(kept.begin(), kept.end(), [](const auto& p) { return p.second > 0; });
  const std::size_t budget = static_cast<std::size_t>(config_.max_points_per_frame);
  const auto dynamic = static_cast<std::size_t>(first_static - kept.begin());
  std::string xy, labels;
  const auto append = [&](std::size_t from, std::size_t to, std::size_t room) {
    const std::size_t n = to - from;
    if (n == 0 || room == 0) return;
    const std::size_t stride = std::max<std::size_t>(1, (n + room - 1) / room);
    for (std::size_t i = from; i < to; i += stride) {
      const auto& [w, label] = kept[i];
      append_hundredths(xy, w.x());
      append_hundredths(xy, w.y());
      labels += static_cast<char>(std::clamp(label, 0, 255));
    }
  };
  append(0, dynamic, budget);
  append(dynamic, kept.size(), budget - std::min(dynamic, budget));
  frame["lidar"] = {{"xy", base64(xy)}, {"labels", base64(labels)}};
}

nlohmann::json RunReportBuilder::cycle_json(const pipeline::Pipeline& pipeline) {
  const pipeline::CycleDiagnostics& cycle = pipeline.diagnostics();
  if (data_["pipeline"].is_null()) {
    const pipeline::PipelineConfig& pc = pipeline.config();
    // Which label colours the LiDAR points: the pipeline's own detection in full perception,
    // the simulator's ground truth otherwise (truth perception uses those labels itself).
    data_["pipeline"] = {{"perception", pc.perception},
                         {"strategy", pc.strategy},
                         {"lidar_labels", pc.perception == "full" ? "pipeline" : "truth"},
                         {"infeasible_threshold", pc.potential_field.infeasible_threshold},
                         {"safety_radius", pc.risk.safety_radius},
                         {"states", {behavior::to_string(behavior::State::kIdle),
                                     behavior::to_string(behavior::State::kNavigating),
                                     behavior::to_string(behavior::State::kAvoiding),
                                     behavior::to_string(behavior::State::kResuming)}},
                         {"stages", {"odometry", "perception", "prediction", "avoidance", "planning", "total"}}};
  }
  nlohmann::json tracks = nlohmann::json::array();
  for (const auto& track : cycle.tracks) {
    nlohmann::json j = track_json(track, cycle.t);
    if (!j.is_null()) tracks.push_back(std::move(j));
  }
  const pipeline::StageTimings& tm = cycle.timings;
  nlohmann::json timings = nlohmann::json::array();
  for (double ms : {tm.odometry, tm.perception, tm.prediction, tm.avoidance, tm.planning, tm.total})
    timings.push_back(std::isfinite(ms) ? nlohmann::json(round_to(ms, 0.01)) : nlohmann::json());
  nlohmann::json band = nlohmann::json::array();
  for (const Pose2& p : cycle.band) {
    if (!finite(p.t) || !std::isfinite(p.yaw)) {
      ++dropped_non_finite_;
      continue;
    }
    band.push_back({round_to(p.x(), 0.01), round_to(p.y(), 0.01), round_to(p.yaw, 0.01)});
  }
  nlohmann::json target;
  if (cycle.target && finite(cycle.target->t))
    target = {round_to(cycle.target->x(), 0.01), round_to(cycle.target->y(), 0.01), round_to(cycle.target->yaw, 0.01)};
  nlohmann::json j{{"state", static_cast<int>(cycle.state)},
                   {"risk", cycle.risk},
                   {"ttc", optional_number(cycle.time_to_conflict, 0.01)},
                   {"target", target},
                   {"command", {round_to(cycle.command.vx, 0.001), round_to(cycle.command.vy, 0.001),
                                round_to(cycle.command.wz, 0.001)}},
                   {"tracks", tracks},
                   {"band", band},
                   {"path", path_index(cycle.global_path)},
                   {"timings", timings}};
  if (!cycle.stop_reason.empty()) j["stop"] = cycle.stop_reason;
  if (!cycle.planner_status.empty()) j["planner"] = cycle.planner_status;
  if (cycle.detour && finite(cycle.detour->via))
    j["detour"] = {round_to(cycle.detour->via.x(), 0.01), round_to(cycle.detour->via.y(), 0.01),
                   round_to(cycle.detour->offset, 0.01)};
  if (cycle.avoidance) {
    j["avoidance"] = avoidance_json(*cycle.avoidance, cycle.field_goal);
    const int field = field_snapshot(cycle.t, pipeline.local_costmap(), pipeline.potential_field());
    if (field >= 0) j["field"] = field;
  }
  return j;
}

nlohmann::json RunReportBuilder::track_json(const pipeline::TrackDiagnostics& track, Time now) {
  if (!finite(track.position) || !finite(track.velocity)) {
    ++dropped_non_finite_;
    return nullptr;
  }
  // The predicted path at every step, the ellipse every horizon_stride steps and at the end.
  nlohmann::json path = nlohmann::json::array(), ellipses = nlohmann::json::array();
  for (std::size_t k = 0; k < track.horizon.size(); ++k) {
    const auto e = ellipse95(track.horizon[k]);
    if (!e) {
      ++dropped_non_finite_;
      continue;
    }
    path.push_back((*e)[0]);
    path.push_back((*e)[1]);
    if ((k + 1) % static_cast<std::size_t>(config_.horizon_stride) == 0 || k + 1 == track.horizon.size())
      ellipses.push_back(*e);
  }
  nlohmann::json j{{"id", track.id},
                   {"p", {round_to(track.position.x(), 0.01), round_to(track.position.y(), 0.01)}},
                   {"v", {round_to(track.velocity.x(), 0.01), round_to(track.velocity.y(), 0.01)}},
                   {"path", path},
                   {"ellipses", ellipses}};
  if (track.conflict) {
    const prediction::TrackConflict& c = *track.conflict;
    j["risk"] = c.risk;
    j["min_distance"] = optional_number(c.min_distance_with_uncertainty, 0.01);
    j["ttc"] = optional_number(c.time_of_closest_approach - now, 0.01);
  }
  return j;
}

nlohmann::json RunReportBuilder::avoidance_json(const planning::AvoidanceChoice& choice, const planning::AvoidanceGoal& field_goal) {
  // The best max_candidates by Q (x* is the best, so it is always kept, first), as int16
  // triples: x, y in cm and Q in hundredths.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < choice.candidates.size(); ++i) {
    const auto& c = choice.candidates[i];
    if (finite(c.position) && std::isfinite(c.score))
      order.push_back(i);
    else
      ++dropped_non_finite_;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return choice.candidates[a].score > choice.candidates[b].score; });
  order.resize(std::min(order.size(), static_cast<std::size_t>(config_.max_candidates)));
  std::string bytes;
  for (std::size_t i : order) {
    const auto& c = choice.candidates[i];
    append_hundredths(bytes, c.position.x());
    append_hundredths(bytes, c.position.y());
    append_hundredths(bytes, c.score);
  }
  const bool best_kept = choice.best >= 0 && !order.empty() && order.front() == static_cast<std::size_t>(choice.best);
  nlohmann::json j{{"outcome", planning::to_string(choice.outcome)},
                   {"message", choice.message},
                   {"candidates", base64(bytes)},
                   {"count", choice.candidates.size()},
                   {"best", best_kept ? 0 : -1},
                   {"path", polyline_cm(choice.path, dropped_non_finite_)}};
  if (finite(choice.point)) j["point"] = {round_to(choice.point.x(), 0.01), round_to(choice.point.y(), 0.01)};
  if (finite(field_goal.position)) {
    j["goal"] = {round_to(field_goal.position.x(), 0.01), round_to(field_goal.position.y(), 0.01)};
    std::string rule = planning::to_string(field_goal.rule);
    if (field_goal.held_cycles > 0)
      rule += " (kept for " + std::to_string(field_goal.held_cycles) + " cycles with its side out of reach)";
    j["goal_rule"] = rule;
  }
  return j;
}

int RunReportBuilder::field_snapshot(Time t, const planning::LocalCostmap& costmap, const planning::PotentialField& field) {
  if (last_field_ >= 0 && last_field_time_ && t >= *last_field_time_ && t - *last_field_time_ < config_.field_period)
    return last_field_;
  const OccupancyGrid& grid = costmap.grid();
  const int w = field.width(), h = field.height();
  if (w <= 0 || h <= 0 || grid.width != w || grid.height != h || !(grid.resolution > 0.0)) return -1;
  // Each output cell averages the feasible values of its block; a block mostly infeasible is
  // infeasible (255). U in [0, threshold] maps to 0..254.
  const int k = std::max(1, static_cast<int>(std::lround(config_.field_cell / grid.resolution)));
  const int W = (w + k - 1) / k, H = (h + k - 1) / k;
  const double threshold = field.config().infeasible_threshold;
  std::string cells(static_cast<std::size_t>(W) * H, '\0');
  for (int R = 0; R < H; ++R)
    for (int C = 0; C < W; ++C) {
      double sum = 0.0;
      int feasible = 0, total = 0;
      for (int row = R * k; row < std::min(h, (R + 1) * k); ++row)
        for (int col = C * k; col < std::min(w, (C + 1) * k); ++col) {
          const double u = field.at(col, row);
          ++total;
          if (std::isfinite(u) && u <= threshold) {
            sum += u;
            ++feasible;
          }
        }
      const int q = 2 * feasible <= total ? 255 : static_cast<int>(std::lround(254.0 * std::clamp(sum / feasible / threshold, 0.0, 1.0)));
      cells[static_cast<std::size_t>(R) * W + C] = static_cast<char>(q);
    }
  data_["fields"].push_back({{"t", round_to(t, 1e-4)},
                             {"origin", {round_to(grid.origin.x(), 0.001), round_to(grid.origin.y(), 0.001)}},
                             {"cell", k * grid.resolution},
                             {"width", W},
                             {"height", H},
                             {"u", base64(cells)}});
  last_field_time_ = t;
  last_field_ = static_cast<int>(data_["fields"].size()) - 1;
  return last_field_;
}

int RunReportBuilder::path_index(const std::vector<Eigen::Vector2d>& path) {
  if (path.empty()) return -1;
  if (last_path_index_ >= 0 && path == last_path_) return last_path_index_;
  data_["paths"].push_back(polyline_cm(path, dropped_non_finite_));
  last_path_ = path;
  last_path_index_ = static_cast<int>(data_["paths"].size()) - 1;
  return last_path_index_;
}

void RunReportBuilder::write(const std::filesystem::path& path, const nlohmann::json& summary) const {
  nlohmann::json all = data_;
  all["summary"] = summary;
  all["dropped_non_finite"] = dropped_non_finite_;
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
