#include "eval/lio_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <string>

namespace stepaside::eval {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

// A line plot of one series over time with axes, ticks at round values and a title.
std::string svg_plot(const std::string& title, const std::string& unit, const std::vector<LioFrameError>& frames,
                     const std::function<double(const LioFrameError&)>& value) {
  constexpr double kW = 900, kH = 220, kLeft = 60, kRight = 15, kTop = 28, kBottom = 30;
  double t_max = 1e-9, v_max = 1e-12;
  for (const auto& f : frames) {
    t_max = std::max(t_max, f.t);
    v_max = std::max(v_max, value(f));
  }
  // Round the axis up to 1, 2 or 5 times a power of ten.
  const double mag = std::pow(10.0, std::floor(std::log10(v_max)));
  const double top = v_max <= mag ? mag : v_max <= 2 * mag ? 2 * mag : v_max <= 5 * mag ? 5 * mag : 10 * mag;
  const auto x = [&](double t) { return kLeft + (kW - kLeft - kRight) * t / t_max; };
  const auto y = [&](double v) { return kTop + (kH - kTop - kBottom) * (1.0 - v / top); };
  std::string s = fmt::format(R"(<svg viewBox="0 0 {} {}" width="{}" height="{}" xmlns="http://www.w3.org/2000/svg">)",
                              kW, kH, kW, kH);
  s += fmt::format(R"(<text x="{}" y="18" font-size="14">{} ({})</text>)", kLeft, escape(title), escape(unit));
  for (int i = 0; i <= 4; ++i) {
    const double v = top * i / 4.0;
    s += fmt::format(R"(<line x1="{}" x2="{}" y1="{:.1f}" y2="{:.1f}" stroke="#ddd"/>)", kLeft, kW - kRight, y(v), y(v));
    s += fmt::format(R"(<text x="{}" y="{:.1f}" font-size="11" text-anchor="end">{:.3g}</text>)", kLeft - 5, y(v) + 4, v);
  }
  for (int i = 0; i <= 6; ++i) {
    const double t = t_max * i / 6.0;
    s += fmt::format(R"(<text x="{:.1f}" y="{}" font-size="11" text-anchor="middle">{:.1f} s</text>)", x(t), kH - 10, t);
  }
  std::string pts;
  for (const auto& f : frames) pts += fmt::format("{:.1f},{:.1f} ", x(f.t), y(value(f)));
  s += fmt::format(R"(<polyline fill="none" stroke="#1f6fb4" stroke-width="1.5" points="{}"/>)", pts);
  s += "</svg>";
  return s;
}

std::string metric(const nlohmann::json& v) {
  if (v.is_null()) return "n/a (path too short)";
  if (v.is_number_float()) return fmt::format("{:.4g}", v.get<double>());
  return escape(v.dump());
}

}  // namespace

void write_lio_report(const std::filesystem::path& path, const nlohmann::json& summary,
                      const std::vector<LioFrameError>& frames) {
  std::string rows;
  for (const char* key : {"ate_rmse_m", "rpe_trans_m_per_10m", "rpe_rot_deg_per_10m", "max_error_m", "deskew_error_m",
                          "ms_per_frame_median", "ms_per_frame_p99", "frames", "divergences"})
    rows += fmt::format("<tr><td>{}</td><td>{}</td></tr>", key, metric(summary.value(key, nlohmann::json())));
  const std::string title = fmt::format("LIO {} on {}", summary.value("odometry", std::string()),
                                        summary.value("scenario", std::string()));
  std::ofstream out(path);
  out << "<!doctype html><html><head><meta charset=\"utf-8\"><title>" << escape(title) << "</title>"
      << "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
         "td{border:1px solid #ccc;padding:3px 10px}</style></head><body>"
      << "<h1>" << escape(title) << "</h1><table>" << rows << "</table>"
      << "<p>Errors at each frame end against the simulator's true base pose; the deskew error is the mean "
         "distance of the frame's points from where they truly were, both relative to the frame-end pose.</p>"
      << svg_plot("Base position error", "m", frames, [](const LioFrameError& f) { return f.position_error_m; })
      << svg_plot("Yaw error", "deg", frames, [](const LioFrameError& f) { return f.yaw_error_deg; })
      << svg_plot("Deskew error per frame", "m", frames, [](const LioFrameError& f) { return f.deskew_error_m; })
      << "<pre>" << escape(summary.dump(2)) << "</pre></body></html>\n";
}

}  // namespace stepaside::eval
