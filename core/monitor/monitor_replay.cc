#include "core/monitor/monitor_replay.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

#include "core/config/validation.h"
#include "core/monitor/detection_metrics.h"

namespace roverhm {

namespace {

void CheckLength(const char* what, const char* name, size_t got, size_t expected) {
  if (got == expected) return;
  std::ostringstream os;
  os << what << ": " << name << " has " << got << " samples, expected " << expected;
  throw std::invalid_argument(os.str());
}

void CheckScaledInputs(const char* what, const std::vector<double>& t_s,
                       const std::vector<double>& residual, const std::vector<double>& tolerance,
                       const std::vector<std::uint8_t>& active) {
  CheckLength(what, "residual", residual.size(), t_s.size());
  CheckLength(what, "tolerance", tolerance.size(), t_s.size());
  if (!active.empty()) CheckLength(what, "active", active.size(), t_s.size());
}

bool IsActive(const std::vector<std::uint8_t>& active, size_t k) {
  return active.empty() || active[k] != 0;
}

}  // namespace

// ---- MonitorReplay ----

MonitorReplay::MonitorReplay(const HealthMonitorParams& params) : monitor_(params) {
  const int n = monitor_.StateSize();
  A_ = Eigen::MatrixXd::Zero(n, n);
  monitor_.CalcJacobian(A_);
  x_ = b_ = x_next_ = zero_ = Eigen::VectorXd::Zero(n);
}

void MonitorReplay::Reset() { k_ = 0; }

MonitorSample MonitorReplay::Step(double t_s, const MonitorInputs& in) {
  if (k_ > 0) {
    const double T = t_s - t_prev_s_;
    if (!std::isfinite(T) || !(T > 0)) {
      std::ostringstream os;
      os << "MonitorReplay::Step: t_s = " << t_s << " is not after the previous sample "
         << t_prev_s_;
      throw std::invalid_argument(os.str());
    }
    if (!(std::abs(T - zoh_period_s_) <= kPeriodRelativeTolerance * T)) {
      zoh_ = DiscretizeZeroOrderHold(A_, T);
      zoh_period_s_ = T;
    }
    monitor_.CalcDerivatives(data_, zero_, b_);  // b = ẋ(0; held inputs)
    x_next_.noalias() = zoh_.Phi * x_;
    x_next_.noalias() += zoh_.Gamma * b_;
    x_.swap(x_next_);
  }
  const MonitorSample s = monitor_.Step(data_, k_, t_s, x_, in);  // k_ == 0 starts the run
  ++k_;
  t_prev_s_ = t_s;
  return s;
}

std::vector<MonitorSample> ReplayMonitor(const HealthMonitorParams& params,
                                         const std::vector<double>& t_s,
                                         const std::vector<MonitorInputs>& inputs) {
  CheckLength("ReplayMonitor", "inputs", inputs.size(), t_s.size());
  MonitorReplay replay(params);
  std::vector<MonitorSample> out;
  out.reserve(t_s.size());
  for (size_t k = 0; k < t_s.size(); ++k) out.push_back(replay.Step(t_s[k], inputs[k]));
  return out;
}

// ---- HealthReplay ----

HealthReplay::HealthReplay(const VitalParams& vitals, const HealthParams& health, double period_s,
                           FilterInit init)
    : vitals_(vitals),
      health_(health),
      filter_((health.Validate(), health.FilterSpecification())),
      period_s_(period_s),
      init_(init) {
  vitals_.Validate();
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(filter_.A(), period_s);
  phi_ = zoh.Phi;
  gamma_ = zoh.Gamma;
}

HealthReplaySample HealthReplay::Step(const VitalInputs& signals, HealthReplayState& s) const {
  HealthReplaySample out;
  out.vitals = CalcVitals(vitals_, signals);
  out.health = CalcHealth(health_, out.vitals);
  const int n = filter_.StateSize();
  if (!s.started) {
    s.x.resize(n);
    if (init_ == FilterInit::kSteadyState)
      filter_.CalcSteadyState(out.health.health_raw, s.x);
    else
      s.x.setZero();
    s.started = true;
  }
  out.health_filtered = filter_.Output(s.x, out.health.health_raw);
  s.held_health_raw = out.health.health_raw;
  // ZOH to the next sample: b = ẋ(0; H_raw,k).
  using Vector = decltype(s.x);
  const Vector zero = Vector::Zero(n);
  Vector b(n);
  filter_.CalcDerivatives(zero, s.held_health_raw, b);
  s.x = phi_ * s.x + gamma_ * b;
  return out;
}

// ---- ThresholdReplay ----

ThresholdReplay::ThresholdReplay(const ThresholdParams& params, double period_s, FilterInit init)
    : block_(params), period_s_(period_s), init_(init) {
  const int n = block_.StateSize();
  Eigen::MatrixXd A(n, n);
  block_.CalcJacobian(A);
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(A, period_s);
  phi_.topLeftCorner(n, n) = zoh.Phi;
  gamma_.topLeftCorner(n, n) = zoh.Gamma;
}

ThresholdSample ThresholdReplay::Step(double residual, double command, double health,
                                      const MapFeatures& map, ThresholdReplayState& s) const {
  using Vector = Eigen::Matrix<double, ThresholdReplayState::kMaxSize, 1>;
  const int n = block_.StateSize();
  if (!s.started) {
    s.x.setZero();
    s.held = ThresholdHeld{};
    block_.CalcInitialState(residual, command, health, map, init_, s.x.head(n));
    s.started = true;
  }
  const ThresholdSample out = block_.OnSample(s.x.head(n), residual, command, health, map, s.held);
  // ZOH to the next sample: b = ẋ(0; U_k, w_k).
  const Vector zero = Vector::Zero();
  Vector b = Vector::Zero();
  block_.CalcDerivatives(zero.head(n), s.held, b.head(n));
  s.x = phi_ * s.x + gamma_ * b;
  return out;
}

void ThresholdReplay::CalcSeries(const ChannelSeries& in, std::vector<double>& tolerance,
                                 std::vector<double>* cusum, std::vector<double>* scale) const {
  const size_t n = in.residual.size();
  const char* what = "ThresholdReplay::CalcSeries";
  CheckLength(what, "health", in.health.size(), n);
  const bool uses_command = block_.params().input == ThresholdInput::kCommand;
  if (uses_command || !in.command.empty()) CheckLength(what, "command", in.command.size(), n);
  const bool mapped = !in.slope.empty() || !in.roughness_m.empty();
  if (mapped) {
    CheckLength(what, "slope", in.slope.size(), n);
    CheckLength(what, "roughness_m", in.roughness_m.size(), n);
  }
  tolerance.resize(n);
  if (cusum) cusum->resize(n);
  if (scale) scale->resize(n);
  ThresholdReplayState state;
  double up = 0.0, down = 0.0;  // the CUSUM without its restart
  const double drift = block_.params().cusum.drift;
  for (size_t k = 0; k < n; ++k) {
    const MapFeatures map = mapped ? MapFeatures{in.slope[k], in.roughness_m[k]} : MapFeatures{};
    const ThresholdSample s = Step(in.residual[k], uses_command ? in.command[k] : 0.0, in.health[k], map, state);
    tolerance[k] = s.tolerance;
    if (cusum) (*cusum)[k] = CusumUpdate(s.normalised, drift, up, down);
    if (scale) (*scale)[k] = s.th_c + s.th_d;
  }
}

// ---- scaled thresholds ----

FirstAlarms FindFirstAlarms(const std::vector<double>& t_s, const std::vector<double>& residual,
                            const std::vector<double>& tolerance,
                            const std::vector<std::uint8_t>& active, double onset_s, double scale) {
  CheckScaledInputs("FindFirstAlarms", t_s, residual, tolerance, active);
  if (!std::isfinite(scale) || !(scale > 0))
    ThrowInvalidField("FindFirstAlarms", "scale", scale, "finite > 0");
  FirstAlarms out;
  for (size_t k = 0; k < t_s.size(); ++k) {
    if (!IsActive(active, k) || !ThresholdBlock::Alarm(residual[k], scale * tolerance[k])) continue;
    if (IsBeforeOnset(t_s[k], onset_s)) {
      if (std::isnan(out.before_onset_s)) out.before_onset_s = t_s[k];
    } else {
      out.after_onset_s = out.after_onset_interpolated_s = t_s[k];
      if (k > 0 && IsActive(active, k - 1)) {
        const double e0 = std::abs(residual[k - 1]) - scale * tolerance[k - 1];  // ≤ 0: no alarm
        const double e1 = std::abs(residual[k]) - scale * tolerance[k];          // > 0
        out.after_onset_interpolated_s =
            std::max(onset_s, t_s[k - 1] + (t_s[k] - t_s[k - 1]) * e0 / (e0 - e1));
      }
      break;  // samples are in time order: nothing after this changes either answer
    }
  }
  return out;
}

double CalcCriticalScale(const std::vector<double>& t_s, const std::vector<double>& residual,
                         const std::vector<double>& tolerance,
                         const std::vector<std::uint8_t>& active, double onset_s) {
  CheckScaledInputs("CalcCriticalScale", t_s, residual, tolerance, active);
  double s_max = 0.0;
  for (size_t k = 0; k < t_s.size() && IsBeforeOnset(t_s[k], onset_s); ++k) {
    if (!IsActive(active, k)) continue;
    // |R| > s·tol holds for s < |R|/tol when tol > 0, and for every s when tol < 0 or when
    // tol = 0 < |R| (an LPF of order 2 may undershoot below 0).
    const double r = std::abs(residual[k]), tol = tolerance[k];
    if (tol > 0)
      s_max = std::max(s_max, r / tol);
    else if (tol < 0 || r > 0)
      return std::numeric_limits<double>::infinity();
  }
  return s_max;
}

}  // namespace roverhm
