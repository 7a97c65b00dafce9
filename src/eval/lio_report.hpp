#pragma once
// The page of `stepaside eval lio`: the metrics of lio.json as a table and the error over time
// (base position error, yaw error and the per-frame deskew error) as inline SVG plots. One
// self-contained HTML file, no scripts.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <vector>

#include "eval/lio_eval.hpp"

namespace stepaside::eval {

void write_lio_report(const std::filesystem::path& path, const nlohmann::json& summary,
                      const std::vector<LioFrameError>& frames);

}  // namespace stepaside::eval
