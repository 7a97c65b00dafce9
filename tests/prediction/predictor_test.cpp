#include "prediction/predictor.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::prediction {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A person walking along +x at 1 m/s, seen at 10 Hz from t = 0 to t = 1 s.
Predictor walking_person(TrackId id = 3) {
  Predictor predictor;
  for (int k = 0; k <= 10; ++k) predictor.update(id, 0.1 * k, Eigen::Vector2d(0.1 * k, 2.0));
  return predictor;
}

TEST(Predictor, StartsUpdatesAndDropsTracks) {
  Predictor predictor;
  EXPECT_EQ(predictor.update(1, 0.0, Eigen::Vector2d(1.0, 2.0)), UpdateStatus::kStarted);
  EXPECT_EQ(predictor.update(1, 0.1, Eigen::Vector2d(1.1, 2.0)), UpdateStatus::kUpdated);
  EXPECT_EQ(predictor.update(2, 0.1, Eigen::Vector2d(-1.0, 0.0)), UpdateStatus::kStarted);
  EXPECT_EQ(predictor.size(), 2u);
  EXPECT_TRUE(predictor.drop(1));
  EXPECT_FALSE(predictor.drop(1));
  EXPECT_EQ(predictor.find(1), nullptr);
  EXPECT_FALSE(predictor.predict(1, 1.0).has_value());
  EXPECT_TRUE(predictor.predict_horizon(1, 1.0).empty());
  EXPECT_NE(predictor.find(2), nullptr);
}

TEST(Predictor, PredictsAlongTheWalk) {
  const Predictor predictor = walking_person();
  const auto p = predictor.predict(3, 3.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->t, 3.0);
  EXPECT_NEAR(p->mean.x(), 3.0, 0.2);
  EXPECT_NEAR(p->mean.y(), 2.0, 0.05);
}

TEST(Predictor, HorizonSamplesEveryStepUpToTheHorizon) {
  const Predictor predictor = walking_person();
  const auto samples = predictor.predict_horizon(3, 1.05);
  ASSERT_EQ(samples.size(), 30u);  // 3 s at 0.1 s
  EXPECT_NEAR(samples.front().t, 1.15, 1e-12);
  EXPECT_NEAR(samples.back().t, 4.05, 1e-12);
  for (std::size_t i = 1; i < samples.size(); ++i)
    EXPECT_GT(samples[i].covariance.trace(), samples[i - 1].covariance.trace());
}

TEST(Predictor, RejectsBadMeasurementsAndKeepsTheTrack) {
  Predictor predictor = walking_person();
  const ConstantVelocityEkf before = *predictor.find(3);
  EXPECT_EQ(predictor.update(3, kNaN, Eigen::Vector2d(1.1, 2.0)), UpdateStatus::kRejectedNotFinite);
  EXPECT_EQ(predictor.update(3, 1.1, Eigen::Vector2d(kNaN, 2.0)), UpdateStatus::kRejectedNotFinite);
  EXPECT_EQ(predictor.update(3, 1.1, Eigen::Vector2d(1.1, 2.0), Eigen::Matrix2d::Constant(kNaN)),
            UpdateStatus::kRejectedNotFinite);
  EXPECT_EQ(predictor.update(3, 0.5, Eigen::Vector2d(0.5, 2.0)), UpdateStatus::kRejectedOutOfOrder);
  Eigen::Matrix2d indefinite;
  indefinite << 0.01, 0.02, 0.02, 0.01;
  EXPECT_EQ(predictor.update(3, 1.1, Eigen::Vector2d(1.1, 2.0), indefinite), UpdateStatus::kRejectedBadCovariance);
  Eigen::Matrix2d asymmetric;
  asymmetric << 0.01, 0.005, 0.0, 0.01;
  EXPECT_EQ(predictor.update(3, 1.1, Eigen::Vector2d(1.1, 2.0), asymmetric), UpdateStatus::kRejectedBadCovariance);
  // A bad first measurement starts no track.
  EXPECT_EQ(predictor.update(9, 0.0, Eigen::Vector2d(kNaN, 0.0)), UpdateStatus::kRejectedNotFinite);
  EXPECT_EQ(predictor.find(9), nullptr);

  const ConstantVelocityEkf& after = *predictor.find(3);
  EXPECT_EQ(after.time(), before.time());
  EXPECT_EQ(after.state(), before.state());
  EXPECT_EQ(after.covariance(), before.covariance());
  EXPECT_STRNE(to_string(UpdateStatus::kRejectedOutOfOrder), "");
}

TEST(Predictor, FusesTwoMeasurementsAtTheSameTime) {
  Predictor predictor = walking_person();
  EXPECT_EQ(predictor.update(3, 1.0, Eigen::Vector2d(1.0, 2.1)), UpdateStatus::kUpdated);
  EXPECT_EQ(predictor.find(3)->time(), 1.0);
}

TEST(Predictor, WeighsMeasurementsByTheirCovariance) {
  // The same off-track detection moves the estimate less when it comes with a larger covariance.
  Predictor sharp = walking_person(), blurred = walking_person();
  const Eigen::Vector2d off_track(1.1, 2.5);
  sharp.update(3, 1.1, off_track, 0.01 * 0.01 * Eigen::Matrix2d::Identity());
  blurred.update(3, 1.1, off_track, 0.5 * 0.5 * Eigen::Matrix2d::Identity());
  EXPECT_GT(sharp.find(3)->position().y(), 2.4);
  EXPECT_LT(blurred.find(3)->position().y(), 2.1);
}

TEST(Predictor, QueriesBeforeTheLastMeasurementThrow) {
  const Predictor predictor = walking_person();
  EXPECT_THROW(predictor.predict(3, 0.5), std::invalid_argument);
  EXPECT_THROW(predictor.predict(3, kNaN), std::invalid_argument);
  EXPECT_THROW(predictor.predict_horizon(3, 0.5), std::invalid_argument);
  EXPECT_NO_THROW(predictor.predict(3, 1.0));
}

TEST(Predictor, RejectsConfigsThatCannotWork) {
  PredictorConfig config;
  config.motion.measurement_noise = 0.0;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config = {};
  config.motion.cross_track_noise = -1.0;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config = {};
  config.horizon_step = 0.0;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config = {};
  config.motion.process_noise = kNaN;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config = {};
  config.velocity_deviation = -0.1;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config.velocity_deviation = kNaN;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config = {};
  config.heading_diffusion = -0.01;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config.heading_diffusion = kInf;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config = {};
  config.reacquire_gate = -1.0;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
  config = {};
  config.reacquire_time = kNaN;
  EXPECT_THROW(Predictor{config}, std::invalid_argument);
}

TEST(Predictor, ANewTrackWhereADroppedOneHasThePersonTakesOverTheirMotion) {
  Predictor predictor = walking_person();  // track 3 at (1, 2) at t = 1 s, 1 m/s along +x
  ASSERT_TRUE(predictor.drop(3));
  // Found again 1 s later under a new id, where the walk has taken them: the velocity is known
  // at once, within the conflict risk's trust (0.15 m/s).
  EXPECT_EQ(predictor.update(7, 2.0, Eigen::Vector2d(2.05, 2.0)), UpdateStatus::kReacquired);
  const ConstantVelocityEkf* found = predictor.find(7);
  ASSERT_NE(found, nullptr);
  EXPECT_NEAR(found->velocity().x(), 1.0, 0.1);
  const double sigma = std::sqrt(found->covariance().block<2, 2>(2, 2).eigenvalues().real().maxCoeff());
  EXPECT_LT(sigma, 0.15);
  EXPECT_EQ(predictor.find(3), nullptr);
  // A dropped filter is taken over once: a second new track there starts at rest.
  EXPECT_EQ(predictor.update(8, 2.0, Eigen::Vector2d(2.1, 2.0)), UpdateStatus::kStarted);
  EXPECT_NEAR(predictor.find(8)->velocity().norm(), 0.0, 1e-12);
}

TEST(Predictor, ANewTrackFarFromOrLongAfterADroppedOneStartsAtRest) {
  Predictor off_the_walk = walking_person();
  off_the_walk.drop(3);
  EXPECT_EQ(off_the_walk.update(7, 2.0, Eigen::Vector2d(2.0, 3.5)), UpdateStatus::kStarted);  // 1.5 m off
  Predictor too_late = walking_person();
  too_late.drop(3);
  EXPECT_EQ(too_late.update(7, 3.0, Eigen::Vector2d(3.0, 2.0)), UpdateStatus::kStarted);  // 2 s on
  PredictorConfig never;
  never.reacquire_time = 0.0;
  Predictor without(never);
  for (int k = 0; k <= 10; ++k) without.update(3, 0.1 * k, Eigen::Vector2d(0.1 * k, 2.0));
  without.drop(3);
  EXPECT_EQ(without.update(7, 1.1, Eigen::Vector2d(1.1, 2.0)), UpdateStatus::kStarted);
}

// The lasting velocity deviation widens a walker's ellipse by c h |v| on each axis, on top of
// the filter's own prediction, and leaves a person who stands where the filter put them.
TEST(Predictor, VelocityDeviationGrowsWithSpeedAndHorizon) {
  PredictorConfig config;
  config.velocity_deviation = 0.1;
  config.heading_diffusion = 0.0;  // the straight mean, to compare with the filter's
  Predictor predictor(config);
  for (int k = 0; k <= 20; ++k) {
    predictor.update(1, 0.1 * k, Eigen::Vector2d(1.5 * 0.1 * k, 0.0));  // walks at 1.5 m/s
    predictor.update(2, 0.1 * k, Eigen::Vector2d(4.0, 1.0));              // stands
  }
  for (const double h : {1.0, 3.0}) {
    const double t = 2.0 + h;
    const PositionPrediction walker = *predictor.predict(1, t);
    const PositionPrediction walker_filter = predictor.find(1)->predict(t);
    const double speed = predictor.find(1)->velocity().norm();
    EXPECT_NEAR(speed, 1.5, 0.05);
    const double added = std::pow(0.1 * h * speed, 2);
    EXPECT_NEAR(walker.covariance(0, 0) - walker_filter.covariance(0, 0), added, 1e-12);
    EXPECT_NEAR(walker.covariance(1, 1) - walker_filter.covariance(1, 1), added, 1e-12);
    EXPECT_NEAR(walker.covariance(0, 1), walker_filter.covariance(0, 1), 1e-12);
    EXPECT_EQ(walker.mean, walker_filter.mean);  // without heading diffusion: constant velocity
    const PositionPrediction stander = *predictor.predict(2, t);
    EXPECT_NEAR(stander.covariance(0, 0), predictor.find(2)->predict(t).covariance(0, 0), 1e-6);
  }
  // The horizon samples carry it too.
  const auto samples = predictor.predict_horizon(1, 2.0);
  ASSERT_EQ(samples.size(), 30u);
  EXPECT_NEAR(samples.back().covariance(0, 0), predictor.predict(1, 5.0)->covariance(0, 0), 1e-12);
  // Off, the filter's prediction is returned as it is.
  config.velocity_deviation = 0.0;
  Predictor off(config);
  for (int k = 0; k <= 20; ++k) off.update(1, 0.1 * k, Eigen::Vector2d(1.5 * 0.1 * k, 0.0));
  EXPECT_EQ(off.predict(1, 5.0)->covariance, off.find(1)->predict(5.0).covariance);
}

// A walker whose heading diffuses travels, on average, v (1 - exp(-D h/2)) / (D/2) along
// their velocity in h s: less than v h, never sideways, and the covariance is not touched.
TEST(Predictor, HeadingDiffusionShortensTheMeanAlongTheWalk) {
  PredictorConfig config;
  config.heading_diffusion = 0.2;
  Predictor predictor(config);
  for (int k = 0; k <= 20; ++k) predictor.update(1, 0.1 * k, Eigen::Vector2d(1.0 + 1.2 * 0.1 * k, 0.5));
  const ConstantVelocityEkf& filter = *predictor.find(1);
  for (const double h : {0.5, 3.0, 10.0}) {
    const PositionPrediction p = *predictor.predict(1, 2.0 + h);
    const double travel = (1.0 - std::exp(-0.1 * h)) / 0.1;
    const Eigen::Vector2d expected = filter.position() + travel * filter.velocity();
    EXPECT_NEAR(p.mean.x(), expected.x(), 1e-12) << h;
    EXPECT_NEAR(p.mean.y(), expected.y(), 1e-12) << h;
    EXPECT_LT(p.mean.x(), filter.predict(2.0 + h).mean.x()) << h;  // short of the straight line
    EXPECT_NEAR(p.covariance(0, 0) - filter.predict(2.0 + h).covariance(0, 0),
                std::pow(config.velocity_deviation * h * filter.velocity().norm(), 2), 1e-12);
  }
  // The mean never walks back: its travel tends to v / (D/2) = 12 m from the last position.
  EXPECT_NEAR(predictor.predict(1, 1000.0)->mean.x(), filter.position().x() + filter.velocity().x() / 0.1, 1e-6);
  // At the last measurement the prediction is the filter's position.
  EXPECT_EQ(predictor.predict(1, 2.0)->mean, filter.position());
}

}  // namespace
}  // namespace stepaside::prediction
