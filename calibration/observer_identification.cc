#include "calibration/observer_identification.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>

#include "calibration/statistics.h"
#include "core/config/validation.h"
#include "core/plant/rover_plant_system.h"
#include "core/system/hybrid_system.h"
#include "integrators/hybrid_driver.h"
#include "integrators/integrator.h"
#include "mission/mission_runner.h"

namespace roverhm {

namespace {

constexpr int kFactors = 4;
// |θ − ln bound| below which a fitted log-factor counts as at its bound: Ceres' projection puts
// a bound-limited parameter exactly on it; 1e-6 in log space is a 1e-4 % factor difference.
constexpr double kAtBoundTolerance = 1e-6;
const char* const kFactorNames[kFactors] = {"mass_scale", "motor_resistance_scale",
                                            "motor_torque_scale", "friction_scale"};

// The rover driven open loop by the logged voltages; records u, r at every sample.
class LoggedDrive final : public HybridSystem {
 public:
  LoggedDrive(std::shared_ptr<const RoverModel> model, std::shared_ptr<const Terrain> terrain,
              const DriveLog& log)
      : plant_(std::move(model)), terrain_(std::move(terrain)), log_(log) {}
  std::vector<double> u, r;

  double SamplePeriod() const override { return log_.sample_period_s; }
  DiscreteOutcome OnSample(long k, double, Eigen::Ref<Eigen::VectorXd> x) override {
    if (k >= static_cast<long>(log_.t_s.size())) return DiscreteOutcome::Stop("end of log");
    // Off the terrain the contact forces vanish and the fit would explain a falling rover.
    if (!terrain_->Sample(x[RoverState::kX], x[RoverState::kY]).valid) {
      std::ostringstream os;
      os << "the rover left the terrain at sample " << k << " (x = " << x[RoverState::kX]
         << " m, y = " << x[RoverState::kY] << " m)";
      return DiscreteOutcome::Stop(os.str());
    }
    u.push_back(x[RoverState::kU]);
    r.push_back(x[RoverState::kR]);
    plant_.SetInputs(RoverInputs::Sides(log_.v_left_V[k], log_.v_right_V[k]));
    return DiscreteOutcome::Continue();
  }
  int StateSize() const override { return plant_.StateSize(); }
  void CalcDerivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> xdot) const override {
    plant_.CalcDerivatives(t, x, xdot);
  }
  bool HasDenseJacobian() const override { return true; }
  void CalcDenseJacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         Eigen::Ref<Eigen::MatrixXd> J) const override {
    plant_.CalcDenseJacobian(t, x, J);
  }
  std::vector<Eigen::Triplet<double>> JacobianPattern() const override { return plant_.JacobianPattern(); }

 private:
  RoverPlantSystem plant_;
  std::shared_ptr<const Terrain> terrain_;
  const DriveLog& log_;
};

RoverParameters Scaled(RoverParameters p, const double* f) {
  p.body.mass_kg *= f[0];
  p.motor.resistance_ohm *= f[1];
  p.motor.torque_constant_Nm_per_A *= f[2];
  p.motor.back_emf_constant_Vs_per_rad *= f[2];
  p.motor.viscous_friction_Nms_per_rad *= f[3];
  p.traction.rolling_resistance_coefficient *= f[3];
  return p;
}

// Simulated (u, r) at the log's samples; false when the run fails or ends early, with the
// cause in `why`.
bool Simulate(const DriveLog& log, const RoverParameters& p, std::shared_ptr<const Terrain> terrain,
              double rtol, std::vector<double>& u, std::vector<double>& r, std::string& why) {
  auto model = std::make_shared<const RoverModel>(p, terrain);
  LoggedDrive drive(model, terrain, log);
  RoverWorkspace ws;
  Eigen::VectorXd x;
  try {
    x = model->CalcRestingState(log.start_x_m, log.start_y_m, log.start_heading_rad, ws);
  } catch (const std::exception& e) {
    why = std::string("no resting state at the start pose (the first row's x, y, yaw): ") + e.what();
    return false;
  }
  IntegratorOptions io;
  io.rtol = rtol;
  io.atol_vector = RoverState::AbsoluteTolerances(rtol * 0.1);
  // The rover's Newton matrix factorises sparsely (as in the missions, mission/run_config.cc
  // DefaultMissionIntegratorOptions): the same steps as dense LU, 1.3x faster.
  io.linear_solver = LinearSolverKind::kSparseKlu;
  auto integ = MakeIntegrator(drive, io);
  HybridDriverOptions ho;
  ho.t_start_s = log.t_s.front();
  // Half a period past the last sample, so that the last sample instant is reached however
  // t_0 + (n − 1)·T rounds (OnSample stops the run at sample n).
  ho.t_final_s = log.t_s.front() + (static_cast<double>(log.t_s.size()) - 0.5) * log.sample_period_s;
  const HybridReport rep = RunHybrid(drive, *integ, x, ho);
  if (!rep.ok() || drive.u.size() != log.t_s.size()) {
    std::ostringstream os;
    os << ToString(rep.status) << (rep.message.empty() ? "" : ": " + rep.message) << " after "
       << drive.u.size() << " of " << log.t_s.size() << " samples (t = " << rep.t_end_s << " s)";
    why = os.str();
    return false;
  }
  u = std::move(drive.u);
  r = std::move(drive.r);
  return true;
}

// The simulations of one identification, remembered by their factors. Ceres asks for the same
// point more than once (the Jacobian at an accepted step is evaluated again by the next
// iteration, and once more by the covariance; the nominal run is the first centre point): the
// simulation is deterministic, so each point is simulated once. Keeps the last kKept points
// (a centre and its 2 × 4 central-difference neighbours, twice).
class DriveSimulations {
 public:
  struct Run {
    bool ok = false;
    std::vector<double> u, r;
    std::string why;
  };
  DriveSimulations(const DriveLog& log, RoverParameters nominal, std::shared_ptr<const Terrain> terrain, double rtol)
      : log_(log), nominal_(std::move(nominal)), terrain_(std::move(terrain)), rtol_(rtol) {}

  const Run& At(const std::array<double, kFactors>& f) {
    for (const auto& [key, run] : kept_)
      if (key == f) return *run;
    auto run = std::make_shared<Run>();
    run->ok = Simulate(log_, Scaled(nominal_, f.data()), terrain_, rtol_, run->u, run->r, run->why);
    ++simulated_;
    kept_.emplace_back(f, run);
    if (kept_.size() > kKept) kept_.pop_front();
    return *run;
  }
  long simulated() const { return simulated_; }

 private:
  static constexpr size_t kKept = 20;
  const DriveLog& log_;
  RoverParameters nominal_;
  std::shared_ptr<const Terrain> terrain_;
  double rtol_;
  std::deque<std::pair<std::array<double, kFactors>, std::shared_ptr<Run>>> kept_;
  long simulated_ = 0;
};

struct DriveResidual {
  const DriveLog* log;
  std::shared_ptr<DriveSimulations> simulations;  // Ceres evaluates serially (one thread)
  double sigma_v, sigma_r;
  std::array<bool, kFactors> fitted;
  std::array<double, kFactors> fixed_log;  // θ of the factors not fitted (0)

  bool operator()(double const* const* params, double* residuals) const {
    std::array<double, kFactors> f;
    int j = 0;
    for (int i = 0; i < kFactors; ++i) f[static_cast<size_t>(i)] = std::exp(fitted[i] ? params[0][j++] : fixed_log[i]);
    const DriveSimulations::Run& run = simulations->At(f);
    if (!run.ok) return false;
    const size_t n = log->t_s.size();
    for (size_t k = 0; k < n; ++k) {
      const bool m = log->Measured(k);  // a held sample was not measured: no residual
      residuals[2 * k] = m ? (run.u[k] - log->speed_m_s[k]) / sigma_v : 0.0;
      residuals[2 * k + 1] = m ? (run.r[k] - log->yaw_rate_rad_s[k]) / sigma_r : 0.0;
    }
    return true;
  }
};

// RMS of a − b over the measured samples of `log`.
double Rms(const DriveLog& log, const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!log.Measured(i)) continue;
    s += (a[i] - b[i]) * (a[i] - b[i]);
    ++n;
  }
  return std::sqrt(s / static_cast<double>(std::max<size_t>(n, 1)));
}

// Forwards Ceres' iterations to ObserverIdentificationOptions::progress.
class ProgressCallback final : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(const std::function<void(int, double)>& f) : f_(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    f_(s.iteration, s.cost);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(int, double)>& f_;
};

}  // namespace

void DriveLog::Validate() const {
  const size_t n = t_s.size();
  if (n < 2)
    throw std::invalid_argument("drive log: column 't' has " + std::to_string(n) +
                                " rows (after --duration), at least 2 samples are needed");
  for (size_t k = 0; k < n; ++k)
    if (!std::isfinite(t_s[k]))
      throw std::invalid_argument("drive log: column 't' is not finite at sample " + std::to_string(k));
  for (auto [signal, v] : {std::pair<Signal, const std::vector<double>*>{Signal::kLeftVoltage, &v_left_V},
                           {Signal::kRightVoltage, &v_right_V},
                           {Signal::kSpeedMeasured, &speed_m_s},
                           {Signal::kYawRateMeasured, &yaw_rate_rad_s}}) {
    const std::string name = ColumnName(signal);
    if (v->size() != n)
      throw std::invalid_argument("drive log: column " + name + " has " + std::to_string(v->size()) +
                                  " samples, " + ColumnName(Signal::kTime) + " has " + std::to_string(n));
    for (size_t k = 0; k < n; ++k)
      if (!std::isfinite((*v)[k]))
        throw std::invalid_argument("drive log: column " + name + " is not finite at sample " +
                                    std::to_string(k));
  }
  if (!measured.empty() && measured.size() != n)
    throw std::invalid_argument("drive log: measured has " + std::to_string(measured.size()) + " samples, " +
                                ColumnName(Signal::kTime) + " has " + std::to_string(n));
  if (!(sample_period_s > 0) || !std::isfinite(sample_period_s))
    ThrowInvalidField("drive_log", "sample_period_s", sample_period_s, "finite > 0");
  for (size_t k = 0; k < n; ++k)
    if (std::abs(t_s[k] - (t_s[0] + static_cast<double>(k) * sample_period_s)) > 1e-6 * sample_period_s + 1e-9)
      throw std::invalid_argument("drive log: column 't': sample " + std::to_string(k) + " at t = " +
                                  std::to_string(t_s[k]) + " s is off the uniform grid t_0 + k T of period T = " +
                                  std::to_string(sample_period_s) + " s (the config's sample_period_s; the log's "
                                  "first step is " + std::to_string(t_s[1] - t_s[0]) + " s)");
}

DriveLog DriveLogFromSeries(const TimeSeries& s, const TelemetryColumnMap& map, const TelemetryLogOptions& grid,
                            double duration_s, const std::string& source) {
  std::string needed;
  for (Signal c : kDriveLogSignals) needed += (needed.empty() ? "" : ", ") + ColumnName(c);
  for (Signal c : kDriveLogSignals)
    if (s.Find(LogColumnName(map, ColumnName(c))) < 0)
      throw std::invalid_argument(source + ": telemetry log has no column '" + LogColumnName(map, ColumnName(c)) +
                                  "' (needed: " + needed + ")");
  auto column = [&](Signal c, bool required = true) {
    return ReadLogColumn(s, map, ColumnName(c), Spec(c).unit, required, source);
  };
  std::vector<double> t = column(Signal::kTime), vl = column(Signal::kLeftVoltage),
                      vr = column(Signal::kRightVoltage), v = column(Signal::kSpeedMeasured),
                      r = column(Signal::kYawRateMeasured);
  size_t rows = t.size();
  if (duration_s > 0)
    for (size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t[0] + duration_s - 1e-9) {
        rows = k;
        break;
      }
  if (rows < 2)
    throw std::invalid_argument(source + ": column 't' has " + std::to_string(rows) +
                                " rows (after --duration), at least 2 samples are needed");
  t.resize(rows);
  const LogGrid g = MakeLogGrid(t, grid, source, LogColumnName(map, "t"));
  for (const std::string& w : g.warnings) std::fprintf(stderr, "identify: warning: %s\n", w.c_str());
  if (!g.gaps.empty()) {
    const LogGap& gap = g.gaps.front();
    std::ostringstream os;
    os << source << ": row " << gap.row_before + 1 << ", column 't': a gap of " << gap.DurationS() << " s (t = "
       << gap.t_before_s << " s to " << gap.t_after_s << " s, longer than log.gap_s = " << grid.gap_s
       << " s): the drive's voltages are unknown over it; identify the part before it (--duration "
       << gap.t_before_s - g.t0_s << ") or split the log";
    throw std::invalid_argument(os.str());
  }
  DriveLog log;
  log.sample_period_s = g.period_s;
  const long n = g.Samples();
  log.measured.assign(static_cast<size_t>(n), 0);
  size_t row = 0;
  for (long k = 0; k < n; ++k) {
    while (row + 1 < rows && g.k[row + 1] <= k) ++row;  // the row at instant k, or the last before
    log.measured[static_cast<size_t>(k)] = g.k[row] == k;
    log.t_s.push_back(g.TimeOf(k));
    log.v_left_V.push_back(vl[row]);
    log.v_right_V.push_back(vr[row]);
    log.speed_m_s.push_back(v[row]);
    log.yaw_rate_rad_s.push_back(r[row]);
  }
  const std::vector<double> x = column(Signal::kX, false), y = column(Signal::kY, false),
                            yaw = column(Signal::kYaw, false);
  if (!x.empty() && !y.empty() && !yaw.empty()) {
    log.start_x_m = x[0];
    log.start_y_m = y[0];
    log.start_heading_rad = yaw[0];
  }
  log.Validate();
  return log;
}

void ObserverIdentificationOptions::Validate() const {
  const std::string n = "observer_identification";
  if (!(scale_lower > 0 && scale_lower < 1)) ThrowInvalidField(n, "scale_lower", scale_lower, "(0, 1)");
  if (!(scale_upper > 1) || !std::isfinite(scale_upper)) ThrowInvalidField(n, "scale_upper", scale_upper, "finite > 1");
  if (!(speed_noise_m_s > 0)) ThrowInvalidField(n, "speed_noise_m_s", speed_noise_m_s, "> 0");
  if (!(yaw_rate_noise_rad_s > 0)) ThrowInvalidField(n, "yaw_rate_noise_rad_s", yaw_rate_noise_rad_s, "> 0");
  if (!(rtol > 0 && rtol < 1e-2)) ThrowInvalidField(n, "rtol", rtol, "(0, 1e-2)");
  if (max_iterations < 1) ThrowInvalidField(n, "max_iterations", max_iterations, ">= 1");
  if (!(confidence > 0 && confidence < 1)) ThrowInvalidField(n, "confidence", confidence, "(0, 1)");
  if (!(fit_mass || fit_resistance || fit_torque || fit_friction))
    throw std::invalid_argument("observer_identification: nothing to fit");
}

ObserverIdentification IdentifyObserver(const DriveLog& log, const RunConfig& config,
                                        const ObserverIdentificationOptions& o) {
  log.Validate();
  o.Validate();
  // The logged voltages are what the controller applied after clipping to the supply: values
  // beyond it are a wrong column, unit or rover config, and would drive the model out of range.
  const double supply_V = config.rover.motor.supply_voltage_V;
  for (auto [name, v] : {std::pair<const char*, const std::vector<double>*>{"v_left", &log.v_left_V},
                         {"v_right", &log.v_right_V}})
    for (size_t k = 0; k < v->size(); ++k)
      if (std::abs((*v)[k]) > supply_V * (1 + 1e-9))
        throw std::invalid_argument(std::string("drive log: column ") + name + " = " + std::to_string((*v)[k]) +
                                    " V at sample " + std::to_string(k) + " (t = " + std::to_string(log.t_s[k]) +
                                    " s) is beyond the supply voltage +-" + std::to_string(supply_V) +
                                    " V (rover.motor.supply_voltage_V of the config)");
  const std::shared_ptr<const Terrain> terrain = ObserverTerrain(config, BuildTerrain(config.terrain));
  auto simulations = std::make_shared<DriveSimulations>(log, ObserverParameters(config), terrain, o.rtol);
  DriveResidual res{&log, simulations, o.speed_noise_m_s, o.yaw_rate_noise_rad_s,
                    {o.fit_mass, o.fit_resistance, o.fit_torque, o.fit_friction}, {0, 0, 0, 0}};
  int m = 0;
  for (bool b : res.fitted) m += b;
  std::vector<double> theta(m, 0.0);
  const int n_res = static_cast<int>(2 * log.t_s.size());

  ObserverIdentification out;
  out.samples = static_cast<long>(log.t_s.size());
  double max_speed = 0.0;
  for (size_t k = 0; k < log.speed_m_s.size(); ++k)
    if (log.Measured(k)) max_speed = std::max(max_speed, std::abs(log.speed_m_s[k]));
  if (!(max_speed > kStandstillSpeed_m_s)) {
    // Nothing moves: no fit. The factors stay those of the config.
    for (int i = 0; i < kFactors; ++i) {
      IdentifiedFactor fac;
      fac.name = kFactorNames[i];
      fac.fitted = res.fitted[i];
      fac.uncertainty.lower = fac.uncertainty.upper = NAN;
      out.factors.push_back(fac);
    }
    out.mismatch = config.mismatch;
    out.summary.usable = false;
    out.summary.termination = "not run";
    std::ostringstream os;
    os << "not identified: a standstill log (max |speed_meas| = " << max_speed << " m/s, not above "
       << kStandstillSpeed_m_s << " m/s): a rover at rest holds no information on mass, motor or friction";
    out.verdict = os.str();
    return out;
  }
  const DriveSimulations::Run& nominal = simulations->At({1, 1, 1, 1});
  if (!nominal.ok)
    throw std::invalid_argument("drive log: the nominal observer model cannot be simulated on this log: " +
                                nominal.why);
  out.rms_speed_before_m_s = Rms(log, nominal.u, log.speed_m_s);
  out.rms_yaw_rate_before_rad_s = Rms(log, nominal.r, log.yaw_rate_rad_s);

  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-3;  // the simulation is accurate to ~rtol: steps far above it
  auto* cost = new ceres::DynamicNumericDiffCostFunction<DriveResidual, ceres::CENTRAL>(
      new DriveResidual(res), ceres::TAKE_OWNERSHIP, nd);
  cost->AddParameterBlock(m);
  cost->SetNumResiduals(n_res);
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, theta.data());
  for (int j = 0; j < m; ++j) {
    problem.SetParameterLowerBound(theta.data(), j, std::log(o.scale_lower));
    problem.SetParameterUpperBound(theta.data(), j, std::log(o.scale_upper));
  }
  ceres::Solver::Options so;
  so.max_num_iterations = o.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  ProgressCallback callback(o.progress);
  if (o.progress) {
    so.callbacks.push_back(&callback);
    so.update_state_every_iteration = false;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  AddSolverRun(summary, out.summary);

  std::vector<double> cov(static_cast<size_t>(m) * m, NAN);
  bool covariance_ok = false;
  {
    ceres::Covariance::Options co;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
    covariance_ok = covariance.Compute(blocks, &problem) &&
                    covariance.GetCovarianceBlock(theta.data(), theta.data(), cov.data());
    if (!covariance_ok) {
      out.summary.no_covariance = true;
      out.summary.message = "covariance not available (parameters not identifiable from this log)";
    }
  }
  const double z = NormalQuantile(0.5 + o.confidence / 2);
  double f[kFactors];
  int j = 0;
  for (int i = 0; i < kFactors; ++i) {
    IdentifiedFactor fac;
    fac.name = kFactorNames[i];
    fac.fitted = res.fitted[i];
    fac.value = fac.fitted ? std::exp(theta[j]) : 1.0;
    if (fac.fitted) {
      const double s = std::sqrt(cov[static_cast<size_t>(j) * m + j]);
      fac.uncertainty.method = std::isnan(s) ? "none" : "covariance";
      fac.uncertainty.confidence = o.confidence;
      fac.uncertainty.std_error = fac.value * s;  // delta method on exp(θ)
      fac.uncertainty.lower = std::exp(theta[j] - z * s);
      fac.uncertainty.upper = std::exp(theta[j] + z * s);
      fac.at_bound = std::abs(theta[j] - std::log(o.scale_lower)) <= kAtBoundTolerance ||
                     std::abs(theta[j] - std::log(o.scale_upper)) <= kAtBoundTolerance;
      if (fac.at_bound) out.summary.at_bound.push_back(fac.name);
      ++j;
    }
    f[i] = fac.value;
    out.factors.push_back(fac);
  }
  out.mismatch = config.mismatch;
  out.mismatch.mass_scale *= f[0];
  out.mismatch.motor_resistance_scale *= f[1];
  out.mismatch.motor_torque_scale *= f[2];
  out.mismatch.friction_scale *= f[3];
  std::string at_bound, wide;
  int fitted = 0, on_bound = 0;
  for (const IdentifiedFactor& fac : out.factors) {
    if (!fac.fitted) continue;
    ++fitted;
    if (fac.at_bound) {
      ++on_bound;
      at_bound += (at_bound.empty() ? "" : ", ") + fac.name;
    }
    const double width = fac.uncertainty.upper - fac.uncertainty.lower;
    if (!std::isfinite(width) || !(width < fac.value)) {
      std::ostringstream os;
      os << fac.name << " [" << fac.uncertainty.lower << ", " << fac.uncertainty.upper << "]";
      wide += (wide.empty() ? "" : ", ") + os.str();
    }
  }
  const bool converged = out.summary.termination == "CONVERGENCE";
  auto bounds = [&] {
    std::ostringstream os;
    os << "[" << o.scale_lower << ", " << o.scale_upper << "]";
    return os.str();
  };
  if (!out.summary.usable)
    out.verdict = "not identified: the solver found no usable solution (" + out.summary.termination + ")";
  else if (!converged)
    out.verdict = "not identified: the solver did not converge (" + out.summary.termination + " after " +
                  std::to_string(out.summary.iterations) + " iterations; raise --max-iterations or fit fewer factors)";
  else if (!covariance_ok)
    out.verdict = "not identified: no covariance (the log does not separate the fitted factors; fit fewer, "
                  "or log a drive that excites them: accelerations, turns)";
  else if (on_bound == fitted)
    out.verdict = "not identified: every fitted factor ended at a bound (" + at_bound + "): the log asks for factors "
                  "outside " + bounds() + " (--lower/--upper) or the config's rover is not the logged one";
  else if (2 * on_bound > fitted)
    out.verdict = "not identified: most fitted factors ended at a bound (" + at_bound + " of " +
                  std::to_string(fitted) + "): the log asks for factors outside " + bounds() +
                  " (--lower/--upper) or the config's rover is not the logged one";
  else if (!wide.empty())
    out.verdict = "not identified: the 95 % interval is unbounded or wider than the factor itself (" + wide +
                  "): the log does not determine it; fit fewer factors, or log a drive that excites them";
  else
    out.verdict = at_bound.empty() ? "identified" : "identified (at a bound: " + at_bound + ")";
  out.identified = out.verdict.rfind("identified", 0) == 0;
  const DriveSimulations::Run& fit = simulations->At({f[0], f[1], f[2], f[3]});
  if (fit.ok) {
    out.rms_speed_after_m_s = Rms(log, fit.u, log.speed_m_s);
    out.rms_yaw_rate_after_rad_s = Rms(log, fit.r, log.yaw_rate_rad_s);
  }
  out.simulations = simulations->simulated();
  return out;
}

}  // namespace roverhm
