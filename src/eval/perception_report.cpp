#include "eval/perception_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace stepaside::eval {

namespace {

constexpr std::size_t kMaxPoints = 2500;  // per snapshot
constexpr float kFloor = 0.1f, kTop = 2.0f;  // m; floor and ceiling returns are not drawn

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

}  // namespace

PerceptionReport::PerceptionReport(const sim::Scenario& sc, std::string pose_source, int snapshots)
    : scenario_(sc.name), description_(sc.description), pose_source_(std::move(pose_source)) {
  for (int k = 0; k < snapshots; ++k)
    times_.push_back(sc.duration * (static_cast<double>(k) + 1.0) / (static_cast<double>(snapshots) + 1.0));
}

void PerceptionReport::add(Time t, const sim::GroundTruth& truth, const perception::PosedCloud& cloud,
                           const std::vector<std::int32_t>& labels, const perception::PerceptionFrame& out,
                           double moving_speed) {
  if (snapshots_.size() >= times_.size() || t < times_[snapshots_.size()]) return;
  Snapshot s;
  s.t = t;
  s.robot = truth.base.t;
  s.people = truth.people;
  s.tracks = out.tracks;
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.points[i].z() > kFloor && cloud.points[i].z() < kTop && cloud.points[i].allFinite()) kept.push_back(i);
  const std::size_t stride = std::max<std::size_t>(1, (kept.size() + kMaxPoints - 1) / kMaxPoints);
  for (std::size_t k = 0; k < kept.size(); k += stride) {
    const std::size_t i = kept[k];
    s.points.push_back(cloud.points[i].head<2>());
    std::uint8_t truth_class = 2;
    if (labels[i] == 0) {
      truth_class = 0;
    } else if (labels[i] >= 1) {
      for (const sim::PersonState& p : truth.people)
        if (p.id == labels[i]) truth_class = p.velocity.norm() > moving_speed ? 1 : 2;
    }
    s.truth.push_back(truth_class);
    s.detected.push_back(out.detection.dynamic[i]);
  }
  snapshots_.push_back(std::move(s));
}

void PerceptionReport::write(const std::filesystem::path& path, const nlohmann::json& summary,
                             const nlohmann::json& details) const {
  std::string page = fmt::format(
      "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>perception: {0}</title><style>"
      "body{{font-family:sans-serif;margin:1em;background:#fafafa}}table{{border-collapse:collapse}}"
      "td,th{{border:1px solid #ccc;padding:2px 8px;text-align:right}}"
      ".snap{{display:inline-block;margin:0 1em 1em 0;vertical-align:top}}svg{{background:#fff;border:1px solid #ddd}}"
      "</style></head><body><h1>perception: {0}</h1><p>{1}; poses from <b>{2}</b></p>"
      "<p>Each snapshot, left: points by true label (grey static, red moving person, orange standing "
      "person or unknown); right: by detection (blue dynamic, grey not). Circles: true people; "
      "green boxes: confirmed tracks with id and velocity arrow (1 s of motion); black: robot.</p><h2>Figures</h2><table>",
      html_escape(scenario_), html_escape(description_), html_escape(pose_source_));
  for (const auto& [key, value] : summary.items()) page += fmt::format("<tr><th>{}</th><td>{}</td></tr>", key, value.dump());
  page += "</table><h2>Details</h2><pre>" + html_escape(details.dump(2)) + "</pre><h2>Snapshots</h2>";

  for (const Snapshot& s : snapshots_) {
    // The view: the robot's surroundings within the drawn points, 1 px = 2 cm.
    Eigen::Vector2f lo = s.robot.cast<float>() - Eigen::Vector2f::Constant(2.f);
    Eigen::Vector2f hi = s.robot.cast<float>() + Eigen::Vector2f::Constant(2.f);
    for (const auto& p : s.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    lo = lo.cwiseMax(s.robot.cast<float>() - Eigen::Vector2f::Constant(12.f));
    hi = hi.cwiseMin(s.robot.cast<float>() + Eigen::Vector2f::Constant(12.f));
    const float scale = 25.f;  // px per m
    const float w = (hi.x() - lo.x()) * scale, h = (hi.y() - lo.y()) * scale;
    // Screen coordinates: x right, y up in the world -> down on the page.
    auto X = [&](double x) { return (static_cast<float>(x) - lo.x()) * scale; };
    auto Y = [&](double y) { return (hi.y() - static_cast<float>(y)) * scale; };
    page += fmt::format("<div class=\"snap\"><b>t = {:.1f} s</b>, {} confirmed track(s)<br>", s.t, s.tracks.size());
    for (int panel = 0; panel < 2; ++panel) {
      page += fmt::format("<svg width=\"{:.0f}\" height=\"{:.0f}\">", w, h);
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        const char* colour = panel == 0 ? (s.truth[i] == 0 ? "#999" : s.truth[i] == 1 ? "#d00" : "#f90")
                                        : (s.detected[i] ? "#06f" : "#999");
        page += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"2\" height=\"2\" fill=\"{}\"/>", X(s.points[i].x()) - 1,
                            Y(s.points[i].y()) - 1, colour);
      }
      for (const sim::PersonState& p : s.people)
        if (p.present)
          page += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" stroke=\"#d00\"/>",
                              X(p.position.x()), Y(p.position.y()), p.radius * scale);
      for (const perception::Track& tr : s.tracks) {
        page += fmt::format(
            "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#0a0\" stroke-width=\"2\"/>",
            X(tr.box.min.x()), Y(tr.box.max.y()), (tr.box.max.x() - tr.box.min.x()) * scale,
            (tr.box.max.y() - tr.box.min.y()) * scale);
        const Eigen::Vector2d c = tr.center.head<2>().cast<double>(), v = tr.velocity();
        page += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#0a0\" stroke-width=\"2\"/>",
                            X(c.x()), Y(c.y()), X(c.x() + v.x()), Y(c.y() + v.y()));
        page += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" fill=\"#060\">#{} {:.2f} m/s</text>",
                            X(tr.box.max.x()) + 3, Y(tr.box.max.y()) + 10, tr.id, v.norm());
      }
      page += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"8\" height=\"8\" fill=\"#000\"/></svg> ",
                          X(s.robot.x()) - 4, Y(s.robot.y()) - 4);
    }
    page += "</div>";
  }
  page += "</body></html>\n";
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the report", path.string()));
  out << page;
}

}  // namespace stepaside::eval
