#include "prediction/predicted_person.hpp"

#include <algorithm>

namespace stepaside::prediction {

std::vector<PredictedPerson> predicted_people(const Predictor& predictor, std::span<const TrackId> tracks, Time t) {
  std::vector<PredictedPerson> people;
  people.reserve(tracks.size());
  for (const TrackId id : tracks) {
    const ConstantVelocityEkf* filter = predictor.find(id);
    if (filter == nullptr) continue;
    // Constant velocity: the velocity at any future time is the filter's current one.
    people.push_back({id, filter->predict(std::max(t, filter->time())).mean, filter->velocity()});
  }
  return people;
}

}  // namespace stepaside::prediction
