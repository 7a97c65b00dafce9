#pragma once
// `stepaside eval prediction`: the prediction EKF on recorded pedestrian trajectories (ETH/UCY)
// with the standard protocol (8 observed positions, 12 predicted, at the file's row spacing),
// against the constant-velocity baseline of Schoeller et al. 2020 ("CVM OUR": the last observed
// displacement repeated), and the calibration of the EKF's covariance (coverage of the 95%
// ellipse). Writes prediction.json.
//
// The filter is the Predictor the pipeline runs. Its noise is calibrated on the recording
// first (calibrate_noise): the annotation noise is a property of how each file was made
// (ETH re-interpolated, Zara01 spline-smooth), as a sensor's noise is, and no single value
// serves all of them (docs/prediction.md).
//
// Windows: every run of observed + predicted consecutive rows of one person, rows exactly one
// frame step apart, starting at every row (stride 1, as Social-GAN's loader). Unlike that
// loader, a window does not need a second person in the scene.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/time.hpp"
#include "formats/pedestrian_trajectories.hpp"
#include "prediction/predictor.hpp"

namespace stepaside::eval {

struct PredictionProtocol {
  int observed_steps = 8;
  int predicted_steps = 12;
};

/// The squared Mahalanobis distance inside which a 2D Gaussian holds 95% (chi-square, 2 dof).
inline constexpr double kChiSquare2Dof95 = 5.991464547107979;

/// m/s: a window whose EKF speed at the last observation is above this counts as walking.
/// Coverage is also reported for walking and slow people apart, because a model can reach 95%
/// overall by over-covering one group and under-covering the other.
inline constexpr double kWalkingSpeed = 0.5;

/// One person's observed-then-future positions with their times (s).
struct PredictionWindow {
  std::int64_t person_id = 0;
  std::vector<Time> t;
  std::vector<Eigen::Vector2d> positions;
};

/// The file's frame step: the most common frame difference between a person's consecutive
/// rows (ETH obsmat 6, the Social-GAN files 10). Throws std::invalid_argument if no person has
/// two rows.
std::int64_t detect_frame_step(const std::vector<formats::PedestrianTrack>& tracks);

/// All protocol windows; `seconds_per_frame` converts frame numbers to time.
std::vector<PredictionWindow> cut_windows(const std::vector<formats::PedestrianTrack>& tracks,
                                          std::int64_t frame_step, double seconds_per_frame,
                                          const PredictionProtocol& protocol = {});

/// Errors per predicted step k (1-based index k-1), averaged over windows.
struct PredictionMetrics {
  std::size_t windows = 0;
  std::vector<double> ekf_error_m, cv_error_m;  ///< mean displacement error at step k
  std::vector<double> coverage_95;              ///< EKF: fraction inside the 95% ellipse at step k
  std::size_t walking_windows = 0;              ///< with EKF speed > kWalkingSpeed
  std::vector<double> coverage_95_walking, coverage_95_slow;  ///< the same, per group
  double ekf_ade_m = 0.0, ekf_fde_m = 0.0, cv_ade_m = 0.0, cv_fde_m = 0.0;
  double coverage_95_overall = 0.0;
};

/// Runs both predictors on every window (each window needs observed + predicted points).
PredictionMetrics evaluate_prediction(const std::vector<PredictionWindow>& windows,
                                      const prediction::PredictorConfig& config,
                                      const PredictionProtocol& protocol = {});

/// m: the calibrated measurement noise is at least this (the filter needs r > 0).
inline constexpr double kMinCalibratedMeasurementNoise = 0.001;

/// A recording's noise, measured on the observed part of its windows only.
struct NoiseCalibration {
  double process_noise = 0.0;      ///< q, m^2/s^3 (the EKF's white-noise acceleration density)
  double measurement_noise = 0.0;  ///< r, m (at least kMinCalibratedMeasurementNoise)
  std::size_t second_differences = 0;  ///< how many it rests on (both axes)
};

/// Method of moments on the second differences d_i = z_(i+1) - 2 z_i + z_(i-1) of the observed
/// positions, pooled over windows and axes. Under the EKF's model (white-noise acceleration of
/// density q, measurement noise r, step dt) Var d = (2/3) q dt^3 + 6 r^2 and Cov(d_i, d_(i+1)) =
/// q dt^3 / 6 - 4 r^2; the two are solved for q and r. The future part of a window is never
/// read. Throws std::invalid_argument when the windows do not share one time step or have
/// fewer than 4 observed points (no lag-1 pair).
NoiseCalibration calibrate_noise(const std::vector<PredictionWindow>& windows, const PredictionProtocol& protocol = {});

struct PredictionEvalOptions {
  std::filesystem::path data;       ///< a pedestrian file (formats/pedestrian_trajectories.hpp)
  double seconds_per_frame = 0.04;  ///< 0.4 s per 10 frames: Hotel, Zara; ETH is 0.4 s per 6
  std::filesystem::path out_dir;
  prediction::PredictorConfig prediction;
  /// Replace prediction.motion's process_noise and measurement_noise by calibrate_noise().
  bool calibrate = true;
  PredictionProtocol protocol;
};

struct PredictionEvalResult {
  nlohmann::json summary;  ///< what prediction.json holds
  std::filesystem::path summary_path;
};

/// Reads the file, evaluates, writes out_dir/prediction.json. Throws formats::FormatError for a
/// bad file and std::invalid_argument when it has no complete window.
PredictionEvalResult run_prediction_eval(const PredictionEvalOptions& options);

}  // namespace stepaside::eval
