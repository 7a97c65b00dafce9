#include "eval/prediction_eval.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>


namespace stepaside::eval {

std::int64_t detect_frame_step(const std::vector<formats::PedestrianTrack>& tracks) {
  std::map<std::int64_t, std::size_t> counts;
  for (const auto& track : tracks)
    for (std::size_t i = 1; i < track.points.size(); ++i) ++counts[track.points[i].frame - track.points[i - 1].frame];
  if (counts.empty()) throw std::invalid_argument("no person has two rows: cannot tell the frame step");
  // Ties go to the smaller step (map order), the finer grid.
  return std::max_element(counts.begin(), counts.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

std::vector<PredictionWindow> cut_windows(const std::vector<formats::PedestrianTrack>& tracks,
                                          std::int64_t frame_step, double seconds_per_frame,
                                          const PredictionProtocol& protocol) {
  const std::size_t length = static_cast<std::size_t>(protocol.observed_steps + protocol.predicted_steps);
  std::vector<PredictionWindow> windows;
  for (const auto& track : tracks) {
    const auto& p = track.points;
    // run = number of rows ending at i that are each one step after the previous.
    std::size_t run = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      run = (i > 0 && p[i].frame - p[i - 1].frame == frame_step) ? run + 1 : 1;
      if (run < length) continue;
      PredictionWindow w;
      w.person_id = track.id;
      for (std::size_t j = i + 1 - length; j <= i; ++j) {
        w.t.push_back(static_cast<double>(p[j].frame) * seconds_per_frame);
        w.positions.push_back(p[j].position);
      }
      windows.push_back(std::move(w));
    }
  }
  return windows;
}

NoiseCalibration calibrate_noise(const std::vector<PredictionWindow>& windows, const PredictionProtocol& protocol) {
  const std::size_t n_obs = static_cast<std::size_t>(protocol.observed_steps);
  if (n_obs < 4) throw std::invalid_argument("noise calibration needs >= 4 observed steps");
  double dt = 0.0, sum_sq = 0.0, sum_lag1 = 0.0;
  std::size_t n_sq = 0, n_lag1 = 0;
  for (const auto& w : windows) {
    if (w.t.size() < n_obs || w.positions.size() < n_obs)
      throw std::invalid_argument("prediction window of person " + std::to_string(w.person_id) +
                                  " has fewer than the observed points");
    for (std::size_t i = 1; i < n_obs; ++i) {
      const double step = w.t[i] - w.t[i - 1];
      if (dt == 0.0) dt = step;
      if (!(std::abs(step - dt) <= 1e-9 * dt))
        throw std::invalid_argument("noise calibration needs one time step for every window");
    }
    for (int axis = 0; axis < 2; ++axis) {
      double previous = 0.0;
      for (std::size_t i = 1; i + 1 < n_obs; ++i) {
        const double d = w.positions[i + 1][axis] - 2.0 * w.positions[i][axis] + w.positions[i - 1][axis];
        sum_sq += d * d;
        ++n_sq;
        if (i > 1) {
          sum_lag1 += d * previous;
          ++n_lag1;
        }
        previous = d;
      }
    }
  }
  if (n_lag1 == 0) throw std::invalid_argument("noise calibration needs at least one window");
  const double var = sum_sq / static_cast<double>(n_sq), lag1 = sum_lag1 / static_cast<double>(n_lag1);
  if (!std::isfinite(var) || !std::isfinite(lag1) || !(dt > 0.0))
    throw std::invalid_argument("noise calibration needs finite positions and increasing times");
  // var = A + 6 R and lag1 = A / 4 - 4 R with A = (2/3) q dt^3, R = r^2: var / 4 - lag1 = 5.5 R.
  const double r_min = kMinCalibratedMeasurementNoise;
  const double R = std::max((var / 4.0 - lag1) / 5.5, r_min * r_min);
  const double A = std::max(var - 6.0 * R, 0.0);
  return {1.5 * A / (dt * dt * dt), std::sqrt(R), n_sq};
}

PredictionMetrics evaluate_prediction(const std::vector<PredictionWindow>& windows,
                                      const prediction::PredictorConfig& config,
                                      const PredictionProtocol& protocol) {
  const int n_obs = protocol.observed_steps, n_pred = protocol.predicted_steps;
  const std::size_t length = static_cast<std::size_t>(n_obs + n_pred);
  if (n_obs < 2 || n_pred < 1) throw std::invalid_argument("protocol needs >= 2 observed and >= 1 predicted steps");
  const prediction::Predictor validated(config);  // throws for a config that cannot work
  PredictionMetrics m;
  m.ekf_error_m.assign(static_cast<std::size_t>(n_pred), 0.0);
  m.cv_error_m.assign(static_cast<std::size_t>(n_pred), 0.0);
  m.coverage_95.assign(static_cast<std::size_t>(n_pred), 0.0);
  m.coverage_95_walking.assign(static_cast<std::size_t>(n_pred), 0.0);
  m.coverage_95_slow.assign(static_cast<std::size_t>(n_pred), 0.0);
  for (const auto& w : windows) {
    if (w.t.size() != length || w.positions.size() != length)
      throw std::invalid_argument("prediction window of person " + std::to_string(w.person_id) +
                                  " does not have observed + predicted points");
    prediction::Predictor predictor(config);
    for (int i = 0; i < n_obs; ++i) predictor.update(w.person_id, w.t[i], w.positions[i]);
    const bool walking = predictor.find(w.person_id)->velocity().norm() > kWalkingSpeed;
    m.walking_windows += walking ? 1 : 0;
    const Eigen::Vector2d& last = w.positions[n_obs - 1];
    const Eigen::Vector2d cv_velocity = (last - w.positions[n_obs - 2]) / (w.t[n_obs - 1] - w.t[n_obs - 2]);
    for (int k = 0; k < n_pred; ++k) {
      const std::size_t i = static_cast<std::size_t>(n_obs + k);
      const std::size_t ks = static_cast<std::size_t>(k);
      const prediction::PositionPrediction pred = *predictor.predict(w.person_id, w.t[i]);
      const Eigen::Vector2d e = w.positions[i] - pred.mean;
      m.ekf_error_m[ks] += e.norm();
      const double inside = e.dot(pred.covariance.ldlt().solve(e)) <= kChiSquare2Dof95 ? 1.0 : 0.0;
      m.coverage_95[ks] += inside;
      (walking ? m.coverage_95_walking : m.coverage_95_slow)[ks] += inside;
      m.cv_error_m[ks] += (w.positions[i] - (last + (w.t[i] - w.t[n_obs - 1]) * cv_velocity)).norm();
    }
  }
  m.windows = windows.size();
  if (m.windows == 0) return m;
  const double n = static_cast<double>(m.windows);
  const double n_walking = static_cast<double>(m.walking_windows), n_slow = n - n_walking;
  for (int k = 0; k < n_pred; ++k) {
    const std::size_t ks = static_cast<std::size_t>(k);
    // A group without windows has no coverage: NaN, written as null.
    m.coverage_95_walking[ks] = n_walking > 0 ? m.coverage_95_walking[ks] / n_walking : std::nan("");
    m.coverage_95_slow[ks] = n_slow > 0 ? m.coverage_95_slow[ks] / n_slow : std::nan("");
    m.ekf_error_m[ks] /= n;
    m.cv_error_m[ks] /= n;
    m.coverage_95[ks] /= n;
    m.ekf_ade_m += m.ekf_error_m[ks] / n_pred;
    m.cv_ade_m += m.cv_error_m[ks] / n_pred;
    m.coverage_95_overall += m.coverage_95[ks] / n_pred;
  }
  m.ekf_fde_m = m.ekf_error_m.back();
  m.cv_fde_m = m.cv_error_m.back();
  return m;
}

namespace {

// The config as JSON, through its visit() list (so the file records what was run).
struct JsonWriter {
  nlohmann::json& out;
  template <class T>
  void operator()(std::string_view key, T& value, std::string_view) {
    if constexpr (requires(JsonWriter& w) { value.visit(w); }) {
      nlohmann::json nested;
      JsonWriter writer{nested};
      value.visit(writer);
      out[std::string(key)] = nested;
    } else {
      out[std::string(key)] = value;
    }
  }
};

nlohmann::json nullable(double value) { return std::isnan(value) ? nlohmann::json() : nlohmann::json(value); }

}  // namespace

PredictionEvalResult run_prediction_eval(const PredictionEvalOptions& options) {
  if (!(options.seconds_per_frame > 0.0)) throw std::invalid_argument("--period must be > 0 s per frame");
  const auto tracks = formats::read_pedestrian_tracks(options.data.string());
  const std::int64_t frame_step = detect_frame_step(tracks);
  const auto windows = cut_windows(tracks, frame_step, options.seconds_per_frame, options.protocol);
  if (windows.empty())
    throw std::invalid_argument(options.data.string() + ": no person has " +
                                std::to_string(options.protocol.observed_steps + options.protocol.predicted_steps) +
                                " consecutive rows " + std::to_string(frame_step) + " frames apart");
  prediction::PredictorConfig config = options.prediction;
  nlohmann::json calibration;  // null when the configured noise is run as it is
  if (options.calibrate) {
    const NoiseCalibration c = calibrate_noise(windows, options.protocol);
    config.motion.process_noise = c.process_noise;
    config.motion.measurement_noise = c.measurement_noise;
    calibration = {{"process_noise", c.process_noise},
                   {"measurement_noise", c.measurement_noise},
                   {"second_differences", c.second_differences}};
  }
  const PredictionMetrics m = evaluate_prediction(windows, config, options.protocol);

  nlohmann::json j;
  j["data"] = options.data.string();
  j["seconds_per_frame"] = options.seconds_per_frame;
  j["frame_step"] = frame_step;
  j["step_s"] = static_cast<double>(frame_step) * options.seconds_per_frame;
  j["observed_steps"] = options.protocol.observed_steps;
  j["predicted_steps"] = options.protocol.predicted_steps;
  j["trajectories"] = m.windows;
  j["walking_trajectories"] = m.walking_windows;
  j["walking_speed_mps"] = kWalkingSpeed;
  j["people"] = tracks.size();
  nlohmann::json run_config;
  JsonWriter writer{run_config};
  config.visit(writer);
  j["ekf_config"] = run_config;
  j["noise_calibration"] = calibration;
  j["ade_m"] = m.ekf_ade_m;
  j["fde_m"] = m.ekf_fde_m;
  j["coverage_95"] = m.coverage_95_overall;
  j["cv"] = {{"ade_m", m.cv_ade_m}, {"fde_m", m.cv_fde_m}};
  j["per_step"] = nlohmann::json::array();
  for (std::size_t k = 0; k < m.ekf_error_m.size(); ++k)
    j["per_step"].push_back({{"step", k + 1},
                             {"t_s", static_cast<double>(k + 1) * j["step_s"].get<double>()},
                             {"ekf_error_m", m.ekf_error_m[k]},
                             {"cv_error_m", m.cv_error_m[k]},
                             {"coverage_95", m.coverage_95[k]},
                             {"coverage_95_walking", nullable(m.coverage_95_walking[k])},
                             {"coverage_95_slow", nullable(m.coverage_95_slow[k])}});

  std::filesystem::create_directories(options.out_dir);
  PredictionEvalResult result{j, options.out_dir / "prediction.json"};
  std::ofstream out(result.summary_path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + result.summary_path.string());
  return result;
}

}  // namespace stepaside::eval
