#include "perception/constant_velocity_ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "core/random.hpp"

namespace stepaside::perception {
namespace {

Eigen::Vector2d normal2(Rng& rng, double sigma) { return {rng.normal(0.0, sigma), rng.normal(0.0, sigma)}; }

Eigen::Matrix2d isotropic(double sigma) { return sigma * sigma * Eigen::Matrix2d::Identity(); }

// Only white acceleration of density q0 on each axis: the model the calibration test simulates.
ConstantVelocityConfig isotropic_config(double q0, double measurement_noise) {
  ConstantVelocityConfig c;
  c.process_noise = q0;
  c.along_track_noise = 0.0;
  c.cross_track_noise = 0.0;
  c.measurement_noise = measurement_noise;
  return c;
}

TEST(ConstantVelocityEkf, ConvergesToTheTrueVelocity) {
  // 20 people walking straight at 0.5 .. 1.8 m/s in random directions, seen at 10 Hz with 5 cm
  // noise for 5 s.
  Rng rng(7);
  const double sigma = 0.05;
  const ConstantVelocityConfig config = isotropic_config(0.001, sigma);  // straight walkers barely accelerate
  for (int person = 0; person < 20; ++person) {
    const double heading = rng.uniform(-M_PI, M_PI), speed = rng.uniform(0.5, 1.8);
    const Eigen::Vector2d v(speed * std::cos(heading), speed * std::sin(heading));
    const Eigen::Vector2d p0(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    ConstantVelocityEkf ekf(config, 0.0, p0 + normal2(rng, sigma), isotropic(sigma));
    for (int k = 1; k <= 50; ++k) {
      const double t = 0.1 * k;
      ekf.update(t, p0 + t * v + normal2(rng, sigma), isotropic(sigma));
    }
    EXPECT_LT((ekf.velocity() - v).norm(), 0.1) << "person " << person << " at " << speed << " m/s";
    EXPECT_LT((ekf.position() - (p0 + 5.0 * v)).norm(), 0.1) << "person " << person;
  }
}

TEST(ConstantVelocityEkf, StartsAtRestWithTheConfiguredSpread) {
  ConstantVelocityConfig config;
  config.initial_velocity_sigma = 1.5;
  const ConstantVelocityEkf ekf(config, 2.0, Eigen::Vector2d(1.0, -2.0), isotropic(0.1));
  EXPECT_EQ(ekf.time(), 2.0);
  EXPECT_EQ(ekf.position(), Eigen::Vector2d(1.0, -2.0));
  EXPECT_EQ(ekf.velocity(), Eigen::Vector2d::Zero());
  EXPECT_DOUBLE_EQ(ekf.covariance()(0, 0), 0.01);
  EXPECT_DOUBLE_EQ(ekf.covariance()(2, 2), 2.25);
}

TEST(ConstantVelocityEkf, PredictedCovarianceGrowsWithHorizon) {
  ConstantVelocityEkf ekf(ConstantVelocityConfig{}, 0.0, Eigen::Vector2d::Zero(), isotropic(0.05));
  for (int k = 1; k <= 8; ++k) ekf.update(0.4 * k, Eigen::Vector2d(0.5 * k, 0.1 * k), isotropic(0.05));
  PositionPrediction previous = ekf.predict(ekf.time());
  for (int k = 1; k <= 30; ++k) {
    const PositionPrediction p = ekf.predict(ekf.time() + 0.1 * k);
    // Each ellipse contains the previous one: the difference is positive definite.
    const Eigen::Matrix2d growth = p.covariance - previous.covariance;
    EXPECT_EQ(growth.llt().info(), Eigen::Success) << "at " << p.t << " s";
    EXPECT_GT(growth.determinant(), 0.0) << "at " << p.t << " s";
    previous = p;
  }
  // Predicting does not change the filter.
  EXPECT_DOUBLE_EQ(ekf.time(), 3.2);
}

TEST(ConstantVelocityEkf, SpeedScaledNoiseIsWiderAcrossTheWalkingDirection) {
  // A person walking along +x: with turn-rate noise above speed noise, the predicted ellipse is
  // longer across (y) than along (x) the walk; a person at rest gets the isotropic floor only.
  ConstantVelocityConfig config;
  config.process_noise = 0.01;
  config.along_track_noise = 0.1;
  config.cross_track_noise = 1.0;
  ConstantVelocityEkf walker(config, 0.0, Eigen::Vector2d::Zero(), isotropic(0.05));
  ConstantVelocityEkf stander(config, 0.0, Eigen::Vector2d::Zero(), isotropic(0.05));
  for (int k = 1; k <= 20; ++k) {
    walker.update(0.1 * k, Eigen::Vector2d(0.15 * k, 0.0), isotropic(0.05));
    stander.update(0.1 * k, Eigen::Vector2d::Zero(), isotropic(0.05));
  }
  const Eigen::Matrix2d w = walker.predict(5.0).covariance, s = stander.predict(5.0).covariance;
  EXPECT_GT(w(1, 1), 2.0 * w(0, 0));
  EXPECT_NEAR(s(0, 0), s(1, 1), 1e-9);
  EXPECT_GT(w(0, 0), s(0, 0));
}

// Simulates people exactly as the filter assumes (velocity drawn from the filter's prior, white
// acceleration, measurement noise) and counts how often the truth is inside the 95% ellipse.
std::vector<double> simulated_coverage(const ConstantVelocityConfig& config, int people, std::uint64_t seed) {
  Rng rng(seed);
  const double dt = 0.4, q = config.process_noise, r = config.measurement_noise;
  Eigen::Matrix4d Q;
  Q << dt * dt * dt / 3, 0, dt * dt / 2, 0,  //
      0, dt * dt * dt / 3, 0, dt * dt / 2,   //
      dt * dt / 2, 0, dt, 0,                 //
      0, dt * dt / 2, 0, dt;
  const Eigen::Matrix4d L = Eigen::Matrix4d((q * Q).llt().matrixL());
  std::vector<double> coverage(12, 0.0);
  for (int person = 0; person < people; ++person) {
    Eigen::Vector4d x;
    x << 0.0, 0.0, normal2(rng, config.initial_velocity_sigma);
    const Eigen::Vector2d z0 = x.head<2>() + normal2(rng, r);
    ConstantVelocityEkf ekf(config, 0.0, z0, isotropic(r));
    for (int k = 1; k < 20; ++k) {
      x.head<2>() += dt * x.tail<2>();
      x += L * Eigen::Vector4d(rng.normal(), rng.normal(), rng.normal(), rng.normal());
      if (k < 8) {
        ekf.update(dt * k, x.head<2>() + normal2(rng, r), isotropic(r));
        continue;
      }
      const PositionPrediction p = ekf.predict(dt * k);
      const Eigen::Vector2d e = x.head<2>() - p.mean;
      if (e.dot(p.covariance.inverse() * e) <= 5.991464547107979) coverage[static_cast<std::size_t>(k - 8)] += 1.0;
    }
  }
  for (double& c : coverage) c /= people;
  return coverage;
}

TEST(ConstantVelocityEkf, CalibratedOnDataFromItsOwnModel) {
  // 4000 people: the binomial standard deviation of a 95% coverage is 0.0034.
  for (const double q : {0.01, 0.3}) {
    const std::vector<double> coverage = simulated_coverage(isotropic_config(q, 0.05), 4000, 11);
    for (std::size_t k = 0; k < coverage.size(); ++k)
      EXPECT_NEAR(coverage[k], 0.95, 0.015) << "q=" << q << ", step " << k + 1;
  }
}

}  // namespace
}  // namespace stepaside::perception
