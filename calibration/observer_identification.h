// Observer identification from a nominal telemetry log (Ceres): the model-error factors of the
// fault-free observer (mission/run_config.h ObserverMismatch: mass, motor R,
// motor Kt = Ke, friction) that make the observer's rover model reproduce what the real rover
// did, so that model mismatch stops producing residuals (and false alarms).
//
// Data (DriveLog, from a `run`/`simulate` timeseries.csv or real telemetry in that layout):
// per sample k at t_k: the commanded (held) voltages V_left,k, V_right,k — applied over
// [t_k, t_{k+1}) — and the measured speed v_k and yaw rate r_k; plus the start pose. A log is
// put on its sample grid exactly as `roverhm monitor` does (core/sim/telemetry_log.h
// MakeLogGrid and ReadLogColumn: the log's own clock, jitter snapped, dropped rows held, column
// units converted — a km/h speed is read as km/h); instants without a row hold the voltages
// (the controller held them) and carry no residual (DriveLog::measured). A gap (an interval
// longer than log.gap_s) is refused: the drive's inputs are unknown over it.
//
// Model: the rover model with the candidate parameters p(θ) = nominal ⊙ exp(θ) (θ the log-scales
// of the fitted factors: positive by construction, symmetric bounds [ln lo, ln hi]), started at
// rest at the start pose (RoverModel::CalcRestingState), driven open loop by the logged voltages
// through the hybrid driver (restart at every sample, CVODE at a tight tolerance so that the
// finite differences of the fit see the parameters, not the step-size control).
//
// Fit (Ceres, Levenberg–Marquardt, central finite differences of relative step 1e-3 through the
// simulation):   min_θ  ½ Σ_k [(u_k(θ) − v_k)/σ_v]² + [(r_k(θ) − r_k)/σ_r]²,
// u, r the simulated body surge speed and yaw rate, σ_v, σ_r the sensor noise levels (so the
// cost is a log-likelihood for white Gaussian noise and ceres::Covariance gives the asymptotic
// covariance of θ; intervals are exp(θ̂ ± z σ_θ)). Mass and the motor constants are only jointly
// identifiable from speed data where the log excites them: accelerations (the start) separate
// mass from the steady-state balance of torque, resistance and friction; a log at constant
// speed leaves them correlated, which the covariance reports.
//
// Verdict (ObserverIdentification::identified): the fit has identified its factors only if
//   * the log moves: max |v_k| > kStandstillSpeed_m_s (a rover at rest holds no information on
//     mass, motor or friction; such a log is not fitted at all);
//   * the solver converged (Ceres CONVERGENCE: not NO_CONVERGENCE at --max-iterations, not
//     FAILURE) and its solution is usable;
//   * the covariance exists (the log separates the fitted factors: J^T J of full rank) and
//     every fitted factor's interval is bounded and narrower than the factor itself
//     (upper − lower < value: an interval spanning a factor of 2.5 identifies nothing);
//   * at most half of the fitted factors ended on a bound (values on a bound are the bounds,
//     not estimates; when most are there the data ask for more than the bounds allow).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calibration/fit_summary.h"
#include "core/sim/telemetry_log.h"
#include "core/sim/time_series.h"
#include "mission/run_config.h"

namespace roverhm {

// Speed below which a log is a standstill (10 × the default speed-sensor noise).
inline constexpr double kStandstillSpeed_m_s = 0.05;

struct DriveLog {
  double sample_period_s = 0.02;
  std::vector<double> t_s, v_left_V, v_right_V, speed_m_s, yaw_rate_rad_s;
  // Per sample: 1 if a log row sits at the instant, 0 if its values are held (no residual).
  // Empty: every sample is measured.
  std::vector<uint8_t> measured;
  double start_x_m = 0.0, start_y_m = 0.0, start_heading_rad = 0.0;
  // Throws std::invalid_argument naming the column, the sample and the cause: ≥ 2 samples,
  // equal lengths, finite values, t_k = t_0 + k·T within 1e-6·T.
  void Validate() const;
  bool Measured(size_t k) const { return measured.empty() || measured[k] != 0; }
};

// The columns a drive log needs (core/sim/signals.h): t, v_left, v_right, speed_meas,
// yaw_rate_meas.
inline constexpr Signal kDriveLogSignals[] = {Signal::kTime, Signal::kLeftVoltage,
                                              Signal::kRightVoltage, Signal::kSpeedMeasured,
                                              Signal::kYawRateMeasured};
// The kDriveLogSignals columns of `series` (named and converted by `map`, README "Monitoring
// recorded telemetry"), on the sample grid of `grid` (its nominal_period_s: the configured
// T_s); the start pose is the first row's x, y, yaw when present, else 0. duration_s > 0 keeps
// the rows with t < t_0 + duration. Throws std::invalid_argument naming `source`, the column
// and the row (a gap names where it is).
DriveLog DriveLogFromSeries(const TimeSeries& series, const TelemetryColumnMap& map,
                            const TelemetryLogOptions& grid, double duration_s, const std::string& source);

struct ObserverIdentificationOptions {
  bool fit_mass = true, fit_resistance = true, fit_torque = true, fit_friction = true;
  double scale_lower = 0.5, scale_upper = 2.0;  // bounds of every factor, 0 < lower < 1 < upper
  double speed_noise_m_s = 0.005;               // σ_v > 0 (SensorParams default)
  double yaw_rate_noise_rad_s = 0.002;          // σ_r > 0
  double rtol = 1e-7;                           // CVODE of the fit's simulations, > 0
  int max_iterations = 30;                      // ≥ 1
  // Called after each solver iteration (iteration, cost) and before the covariance; empty: none.
  std::function<void(int, double)> progress;
  double confidence = 0.95;
  void Validate() const;
};

struct IdentifiedFactor {
  std::string name;       // "mass_scale", "motor_resistance_scale", ...
  bool fitted = false;
  bool at_bound = false;  // fitted and ended at scale_lower or scale_upper
  double value = 1.0;     // factor relative to the nominal parameters
  Uncertainty uncertainty;
};

struct ObserverIdentification {
  std::vector<IdentifiedFactor> factors;  // mass, motor_resistance, motor_torque, friction
  ObserverMismatch mismatch;              // the config's mismatch × the identified factors
  double rms_speed_before_m_s = 0, rms_speed_after_m_s = 0;       // sim − log, nominal vs fitted
  double rms_yaw_rate_before_rad_s = 0, rms_yaw_rate_after_rad_s = 0;
  long samples = 0;
  long simulations = 0;     // distinct simulations of the log the fit ran
  FitSummary summary;
  bool identified = false;  // the verdict of the file comment
  std::string verdict;      // "identified" or why not (names the factors at a bound)
};

// config: the terrain, the rover (plant) parameters and the observer's current mismatch; the
// observer model being identified is ObserverParameters(config) on ObserverTerrain(config, the
// terrain): the model the monitor runs, with the map and soil it knows. Throws std::invalid_argument on
// invalid input (a voltage beyond ±config.rover.motor.supply_voltage_V names its column and
// sample), std::runtime_error naming the cause and time if the nominal simulation itself fails
// (e.g. the start pose off the terrain). An unidentifiable fit is a verdict, not an exception.
ObserverIdentification IdentifyObserver(const DriveLog& log, const RunConfig& config,
                                        const ObserverIdentificationOptions& options = {});

}  // namespace roverhm
