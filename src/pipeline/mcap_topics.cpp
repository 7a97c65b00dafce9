#include "pipeline/mcap_topics.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "formats/foxglove_messages.hpp"
#include "formats/foxglove_schemas.hpp"
#include "formats/ros2_msg_schemas.hpp"
#include "formats/ros2_msgs.hpp"

namespace stepaside::pipeline {

namespace fg = formats::foxglove;

namespace {

constexpr std::array<std::string_view, 6> kTopics{"/stepaside/tracks",         "/stepaside/avoidance",
                                                  "/stepaside/plan",           "/stepaside/potential_field",
                                                  "/stepaside/dynamic_points", "/stepaside/state"};

constexpr fg::Color kAtRisk{0.9, 0.15, 0.1, 0.8};
constexpr fg::Color kNoRisk{0.1, 0.75, 0.25, 0.8};
constexpr fg::Color kChosen{0.85, 0.1, 0.85, 1.0};
constexpr fg::Color kBand{0.1, 0.45, 0.95, 1.0};
constexpr double kChi2_95 = 5.991;  // 95 % of a 2D Gaussian lies within this squared Mahalanobis distance

bool finite(const Eigen::Vector2d& p) { return p.allFinite(); }

Pose3 flat(const Eigen::Vector2d& p, double z, double yaw = 0.0) {
  return Pose3::from_pose2(Pose2(p, yaw), z);
}

// Low Q dark blue, high Q yellow (viridis-like ends), for a score in [0, 1].
fg::Color score_color(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return {0.27 + 0.72 * s, 0.9 * s, 0.33 - 0.2 * s, 0.9};
}

// The 95 % ellipse of a position covariance as a flat cylinder: axes along its eigenvectors.
std::optional<fg::CylinderPrimitive> ellipse(const perception::PositionPrediction& h, const fg::Color& c) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(h.covariance);
  if (eig.info() != Eigen::Success || !finite(h.mean) || !(eig.eigenvalues().minCoeff() >= 0.0)) return std::nullopt;
  const Eigen::Vector2d axes = 2.0 * (kChi2_95 * eig.eigenvalues()).cwiseSqrt();  // diameters
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  fg::CylinderPrimitive e;
  e.pose = flat(h.mean, 0.02, std::atan2(major.y(), major.x()));
  e.size = {axes.y(), axes.x(), 0.02};
  e.color = {c.r, c.g, c.b, 0.25};
  return e;
}

fg::SceneUpdate tracks_scene(const CycleDiagnostics& d, double stamp, const std::string& frame,
                             const McapTopicsConfig& config) {
  fg::SceneUpdate u;
  u.deletions.push_back({stamp, fg::SceneEntityDeletion::kAll, ""});
  for (const auto& tr : d.tracks) {
    if (!finite(tr.position) || !finite(tr.velocity)) continue;
    fg::SceneEntity e;
    e.stamp = stamp;
    e.frame_id = frame;
    e.id = fmt::format("track {}", tr.id);
    const bool risky = tr.conflict && tr.conflict->risk;
    const fg::Color color = risky ? kAtRisk : kNoRisk;
    e.metadata = {{"speed_mps", fmt::format("{:.2f}", tr.velocity.norm())}, {"at_risk", risky ? "true" : "false"}};
    if (tr.conflict)
      e.metadata.emplace_back("min_distance_m", fmt::format("{:.2f}", tr.conflict->min_distance_with_uncertainty));
    e.cylinders.push_back({flat(tr.position, 0.85), {0.5, 0.5, 1.7}, 1.0, 1.0, color});
    e.texts.push_back({flat(tr.position, 1.95), true, 14.0, true, {1, 1, 1, 1}, fmt::format("{}", tr.id)});
    if (const double speed = tr.velocity.norm(); speed > 0.05)
      e.arrows.push_back({flat(tr.position, 0.1, std::atan2(tr.velocity.y(), tr.velocity.x())), speed, 0.05, 0.15, 0.12,
                          {color.r, color.g, color.b, 1.0}});
    fg::LinePrimitive path;
    path.thickness = 0.04;
    path.color = color;
    path.points.emplace_back(tr.position.x(), tr.position.y(), 0.05);
    for (std::size_t k = 0; k < tr.horizon.size(); ++k) {
      const auto& h = tr.horizon[k];
      if (!finite(h.mean)) continue;
      path.points.emplace_back(h.mean.x(), h.mean.y(), 0.05);
      if ((k + 1) % static_cast<std::size_t>(config.ellipse_stride) == 0)
        if (auto el = ellipse(h, color)) e.cylinders.push_back(*el);
    }
    if (path.points.size() > 1) e.lines.push_back(std::move(path));
    u.entities.push_back(std::move(e));
  }
  return u;
}

fg::SceneUpdate avoidance_scene(const CycleDiagnostics& d, double stamp, const std::string& frame,
                                const McapTopicsConfig& config) {
  fg::SceneUpdate u;
  u.deletions.push_back({stamp, fg::SceneEntityDeletion::kAll, ""});
  if (!d.avoidance) return u;
  const planning::AvoidanceChoice& a = *d.avoidance;
  fg::SceneEntity e;
  e.stamp = stamp;
  e.frame_id = frame;
  e.id = "avoidance";
  e.metadata = {{"outcome", planning::to_string(a.outcome)}, {"message", a.message},
                {"candidates", std::to_string(a.candidates.size())}};
  // The best candidates by Q, coloured by their rank between the worst and the best drawn.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < a.candidates.size(); ++i)
    if (finite(a.candidates[i].position) && std::isfinite(a.candidates[i].score)) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return a.candidates[i].score > a.candidates[j].score; });
  order.resize(std::min(order.size(), static_cast<std::size_t>(config.max_candidates)));
  if (!order.empty()) {
    const double best = a.candidates[order.front()].score, worst = a.candidates[order.back()].score;
    for (std::size_t i : order) {
      const auto& c = a.candidates[i];
      const double s = best > worst ? (c.score - worst) / (best - worst) : 1.0;
      e.spheres.push_back({flat(c.position, 0.05), {0.08, 0.08, 0.08}, score_color(s)});
    }
  }
  if (finite(a.point)) {
    e.spheres.push_back({flat(a.point, 0.15), {0.3, 0.3, 0.3}, kChosen});
    e.texts.push_back({flat(a.point, 0.5), true, 12.0, true, kChosen, "x*"});
  }
  if (finite(d.field_goal.position)) {
    e.cubes.push_back({flat(d.field_goal.position, 0.1), {0.2, 0.2, 0.2}, {1.0, 0.6, 0.0, 0.9}});
    e.texts.push_back({flat(d.field_goal.position, 0.45), true, 12.0, true, {1.0, 0.6, 0.0, 1.0}, "x_g"});
  }
  fg::LinePrimitive path;
  path.thickness = 0.03;
  path.color = kChosen;
  for (const auto& p : a.path)
    if (finite(p)) path.points.emplace_back(p.x(), p.y(), 0.05);
  if (path.points.size() > 1) e.lines.push_back(std::move(path));
  u.entities.push_back(std::move(e));
  return u;
}

fg::SceneUpdate plan_scene(const CycleDiagnostics& d, double stamp, const std::string& frame) {
  fg::SceneUpdate u;
  u.deletions.push_back({stamp, fg::SceneEntityDeletion::kAll, ""});
  fg::SceneEntity e;
  e.stamp = stamp;
  e.frame_id = frame;
  e.id = "plan";
  e.metadata = {{"planner_status", d.planner_status}, {"planner_message", d.planner_message}};
  fg::LinePrimitive band;
  band.thickness = 0.05;
  band.color = kBand;
  for (const Pose2& p : d.band)
    if (finite(p.t) && std::isfinite(p.yaw)) band.points.emplace_back(p.x(), p.y(), 0.08);
  if (band.points.size() > 1) e.lines.push_back(std::move(band));
  fg::LinePrimitive global;
  global.thickness = 0.03;
  global.color = {0.6, 0.6, 0.6, 0.8};
  for (const auto& p : d.global_path)
    if (finite(p)) global.points.emplace_back(p.x(), p.y(), 0.03);
  if (global.points.size() > 1) e.lines.push_back(std::move(global));
  if (d.target && finite(d.target->t) && std::isfinite(d.target->yaw))
    e.arrows.push_back({flat(d.target->t, 0.1, d.target->yaw), 0.4, 0.05, 0.15, 0.15, kBand});
  if (finite(d.robot.t) && std::isfinite(d.robot.yaw))
    e.texts.push_back({flat(d.robot.t, 1.0), true, 14.0, true, {1, 1, 1, 1},
                       state_text(d.state, d.stop_reason)});
  if (!e.lines.empty() || !e.arrows.empty() || !e.texts.empty()) u.entities.push_back(std::move(e));
  return u;
}

// U on blocks of k x k of the local costmap's cells (each block its highest U, so no
// infeasible cell is averaged away), capped at the infeasible threshold (obstacles are +inf); a
// grid without cells when `values` is false or there is no field.
fg::Grid field_grid(const Pipeline& p, double stamp, const std::string& frame, double cell, bool values) {
  fg::Grid g;
  g.stamp = stamp;
  g.frame_id = frame;
  g.fields = {{"potential", 0, fg::PackedElementField::kFloat32}};
  g.cell_stride = 4;
  const planning::PotentialField& field = p.potential_field();
  const OccupancyGrid& grid = p.local_costmap().grid();
  const int w = field.width(), h = field.height();
  if (!values || w <= 0 || h <= 0 || grid.width != w || grid.height != h || !(grid.resolution > 0.0)) return g;
  const int k = std::max(1, static_cast<int>(std::lround(cell / grid.resolution)));
  const int W = (w + k - 1) / k, H = (h + k - 1) / k;
  g.pose = Pose3(Eigen::Quaterniond::Identity(), {grid.origin.x(), grid.origin.y(), 0.0});
  g.column_count = static_cast<std::uint32_t>(W);
  g.row_stride = 4 * g.column_count;
  g.cell_size = {k * grid.resolution, k * grid.resolution};
  const auto cap = static_cast<float>(field.config().infeasible_threshold);
  std::vector<float> u(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), 0.0f);
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const float v = field.at(col, row);
      float& b = u[static_cast<std::size_t>(row / k) * W + col / k];
      b = std::max(b, std::isnan(v) ? cap : std::min(v, cap));
    }
  g.data.assign(reinterpret_cast<const char*>(u.data()), u.size() * sizeof(float));
  return g;
}

fg::PointCloud dynamic_cloud(const Pipeline& p, double stamp, const std::string& frame) {
  fg::PointCloud pc;
  pc.stamp = stamp;
  pc.frame_id = frame;
  pc.point_stride = 12;
  pc.fields = {{"x", 0, fg::PackedElementField::kFloat32},
               {"y", 4, fg::PackedElementField::kFloat32},
               {"z", 8, fg::PackedElementField::kFloat32}};
  const auto& points = p.perception().dynamic_points();
  pc.data.reserve(points.size() * 12);
  for (const Eigen::Vector3d& q : points) {
    if (!q.allFinite()) continue;
    const Eigen::Vector3f f = q.cast<float>();
    pc.data.append(reinterpret_cast<const char*>(f.data()), 12);
  }
  return pc;
}

}  // namespace

McapTopics::McapTopics(formats::McapWriter& writer, std::string frame, McapTopicsConfig config)
    : writer_(writer), frame_(std::move(frame)), config_(std::move(config)) {
  if (config_.max_candidates < 0) throw std::invalid_argument("pipeline mcap: max_candidates must be >= 0");
  if (config_.ellipse_stride < 1) throw std::invalid_argument("pipeline mcap: ellipse_stride must be >= 1");
  if (!(config_.field_cell > 0.0)) throw std::invalid_argument("pipeline mcap: field_cell must be > 0");
  auto json = [&](const fg::JsonSchema& s, const std::string& topic) {
    return writer_.add_channel(writer_.add_schema(s.name, "jsonschema", s.text), topic, "json");
  };
  const std::uint16_t scene = writer_.add_schema(fg::scene_update_schema().name, "jsonschema", fg::scene_update_schema().text);
  const auto topic = [](std::size_t i) { return std::string(kTopics[i]); };
  tracks_ = writer_.add_channel(scene, topic(0), "json");
  avoidance_ = writer_.add_channel(scene, topic(1), "json");
  plan_ = writer_.add_channel(scene, topic(2), "json");
  field_ = json(fg::grid_schema(), topic(3));
  dynamic_points_ = json(fg::point_cloud_schema(), topic(4));
  const auto string = formats::ros2::string_schema();
  state_ = writer_.add_channel(writer_.add_schema(string.name, "ros2msg", string.text), topic(5), "cdr");
}

bool McapTopics::writes(std::string_view topic) {
  return std::find(kTopics.begin(), kTopics.end(), topic) != kTopics.end();
}

void McapTopics::write_json(std::uint16_t channel, double stamp, const std::string& json) {
  const std::uint64_t ns = formats::mcap_time_ns(stamp);
  writer_.write(channel, ns, ns, json);
}

void McapTopics::write(const Pipeline& pipeline, double stamp) {
  if (!std::isfinite(stamp) || stamp < 0.0 || stamp >= 2147483647.0)
    throw std::invalid_argument(fmt::format("pipeline mcap: stamp {} is not a ROS 2 time", stamp));
  const CycleDiagnostics& d = pipeline.diagnostics();
  write_json(tracks_, stamp, fg::to_json(tracks_scene(d, stamp, frame_, config_)));
  write_json(avoidance_, stamp, fg::to_json(avoidance_scene(d, stamp, frame_, config_)));
  write_json(plan_, stamp, fg::to_json(plan_scene(d, stamp, frame_)));
  // The field exists while the avoidance stage runs; an empty grid then clears the last one.
  if (d.avoidance || field_shown_) {
    const fg::Grid g = field_grid(pipeline, stamp, frame_, config_.field_cell, d.avoidance.has_value());
    field_shown_ = g.column_count > 0;
    write_json(field_, stamp, fg::to_json(g));
  }
  write_json(dynamic_points_, stamp, fg::to_json(dynamic_cloud(pipeline, stamp, frame_)));
  const std::uint64_t ns = formats::mcap_time_ns(stamp);
  writer_.write(state_, ns, ns, formats::ros2::encode(formats::ros2::String{state_text(d.state, d.stop_reason)}));
}

}  // namespace stepaside::pipeline
