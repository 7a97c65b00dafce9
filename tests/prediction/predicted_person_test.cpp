#include "prediction/predicted_person.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace stepaside::prediction {
namespace {

TEST(PredictedPeople, TakesThePredictedPositionAndVelocityOfKnownTracks) {
  Predictor predictor;
  for (int k = 0; k <= 20; ++k) predictor.update(4, 0.1 * k, Eigen::Vector2d(1.0 + 0.1 * k, -2.0));
  const std::vector<TrackId> ids = {9, 4};
  const std::vector<PredictedPerson> people = predicted_people(predictor, ids, 3.0);
  ASSERT_EQ(people.size(), 1u) << "the unknown track 9 is left out";
  EXPECT_EQ(people[0].id, 4);
  EXPECT_NEAR(people[0].position.x(), 4.0, 0.05);  // 1 s after the last measurement at x = 3
  EXPECT_NEAR(people[0].position.y(), -2.0, 0.05);
  EXPECT_NEAR(people[0].velocity.x(), 1.0, 0.05);
  // A clock behind the track's last measurement predicts from the measurement, not backwards.
  const std::vector<PredictedPerson> early = predicted_people(predictor, ids, 1.0);
  ASSERT_EQ(early.size(), 1u);
  EXPECT_NEAR(early[0].position.x(), 3.0, 0.05);
}

}  // namespace
}  // namespace stepaside::prediction
