#include "planning/teb_people_term.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace stepaside::planning::teb {
namespace {

// Keep the distance and its derivative finite on the person's centre and with no spread.
constexpr double kTiny = 1e-12;

}  // namespace

PeopleTerm::PeopleTerm(std::vector<PersonAtPose> people, const PersonHinges& hinges)
    : people_(std::move(people)), hinges_(hinges) {
  set_num_residuals(static_cast<int>(2 * people_.size()));
  mutable_parameter_block_sizes()->push_back(3);
}

double PeopleTerm::distance(const PersonAtPose& person, double sigmas, double x, double y, double gradient[2]) {
  const double dx = x - person.mean[0], dy = y - person.mean[1];
  const double n2 = dx * dx + dy * dy + kTiny;
  const double n = std::sqrt(n2);
  // q = u' C u |p - mean|^2; spread = sqrt(q / n2).
  const double cx = person.cov[0] * dx + person.cov[1] * dy, cy = person.cov[1] * dx + person.cov[2] * dy;
  const double q = cx * dx + cy * dy;
  const double spread = std::sqrt(q / n2 + kTiny);
  // d spread^2 / d(dx, dy) = (2 C d n2 - 2 q d) / n2^2.
  const double k = sigmas / (2.0 * spread) / (n2 * n2);
  gradient[0] = dx / n - k * (2.0 * cx * n2 - 2.0 * q * dx);
  gradient[1] = dy / n - k * (2.0 * cy * n2 - 2.0 * q * dy);
  return n - sigmas * spread;
}

bool PeopleTerm::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double x = parameters[0][0], y = parameters[0][1];
  double* j = jacobians ? jacobians[0] : nullptr;  // row-major (2k) x 3
  if (j) std::fill(j, j + 6 * people_.size(), 0.0);
  for (size_t k = 0; k < people_.size(); ++k) {
    double g[2];
    const double d = distance(people_[k], hinges_.sigmas, x, y, g);
    const bool near_min = d < hinges_.min_dist, near_inflation = d < hinges_.inflation_dist;
    residuals[2 * k] = near_min ? hinges_.scale_min * (hinges_.min_dist - d) : 0.0;
    residuals[2 * k + 1] = near_inflation ? hinges_.scale_inflation * (hinges_.inflation_dist - d) : 0.0;
    if (!j) continue;
    double* row = j + 6 * k;
    if (near_min) {
      row[0] = -hinges_.scale_min * g[0];
      row[1] = -hinges_.scale_min * g[1];
    }
    if (near_inflation) {
      row[3] = -hinges_.scale_inflation * g[0];
      row[4] = -hinges_.scale_inflation * g[1];
    }
  }
  return true;
}

}  // namespace stepaside::planning::teb
