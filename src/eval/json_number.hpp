#pragma once
// JSON has no NaN or infinity: a figure that could not be computed (no samples, no event) is
// written as null, so that readers see "unknown" instead of a parse error or a fake number.

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>

namespace stepaside::eval {

inline nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
inline nlohmann::json number_or_null(const std::optional<double>& v) {
  return v ? number_or_null(*v) : nlohmann::json();
}

}  // namespace stepaside::eval
