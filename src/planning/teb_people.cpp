#include "planning/teb_people.hpp"

#include <algorithm>
#include <cmath>

namespace stepaside::planning {

using perception::PositionPrediction;

bool usable(const PredictedPerson& person) {
  if (person.samples.empty()) return false;
  for (size_t k = 0; k < person.samples.size(); ++k) {
    const PositionPrediction& s = person.samples[k];
    if (!std::isfinite(s.t) || !s.mean.allFinite() || !s.covariance.allFinite()) return false;
    if (k > 0 && !(s.t > person.samples[k - 1].t)) return false;
  }
  return true;
}

bool predicted_until(const PredictedPerson& person, Time t, double extension) {
  return person.samples.size() == 1 || t <= person.samples.back().t + extension;
}

PositionPrediction predicted_at(const PredictedPerson& person, Time t) {
  const std::vector<PositionPrediction>& s = person.samples;
  if (s.size() == 1 || t <= s.front().t) {
    PositionPrediction p = s.front();
    p.t = t;
    return p;
  }
  // First sample after t; the last segment also extrapolates.
  const auto after = std::upper_bound(s.begin(), s.end(), t,
                                      [](Time v, const PositionPrediction& x) { return v < x.t; });
  const size_t k = std::min<size_t>(static_cast<size_t>(after - s.begin()), s.size() - 1);
  const PositionPrediction& a = s[k - 1];
  const PositionPrediction& b = s[k];
  const double f = (t - a.t) / (b.t - a.t);
  PositionPrediction p;
  p.t = t;
  p.mean = a.mean + f * (b.mean - a.mean);
  p.covariance = f <= 1.0 ? Eigen::Matrix2d(a.covariance + f * (b.covariance - a.covariance)) : b.covariance;
  return p;
}

}  // namespace stepaside::planning
