#include "core/monitor/detection_metrics.h"

#include "core/config/validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace roverhm {

namespace {

void CheckSeries(const std::vector<double>& t, size_t n, const char* what) {
  if (t.size() != n) {
    std::ostringstream os;
    os << what << ": " << t.size() << " times but " << n << " values";
    throw std::invalid_argument(os.str());
  }
  for (size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1])) {
      std::ostringstream os;
      os << what << ": times must be strictly ascending (t[" << i << "] = " << t[i]
         << " after t[" << i - 1 << "] = " << t[i - 1] << ")";
      throw std::invalid_argument(os.str());
    }
}

// Hold duration of sample i (ZOH until the next sample; the last one holds the previous interval).
double HoldOf(const std::vector<double>& t, size_t i) {
  if (i + 1 < t.size()) return t[i + 1] - t[i];
  return t.size() >= 2 ? t[i] - t[i - 1] : 0.0;
}

}  // namespace

void DetectionParams::Validate(const std::string& name) const { CheckFields(DetectionFields(), *this, name); }

const FieldTable<DetectionParams>& DetectionFields() {
  // Windows up to 1e4 s (longer than any mission the time series can hold at 50 Hz: 1e6 samples
  // are 2e4 s); ε is a band of the health H ∈ [0, 1].
  constexpr ValueRange kWindow = Between(0, 1e4, true), kHold = Between(0, 1e4);
  static const FieldTable<DetectionParams> table = [&] {
    using D = DetectionParams;
    FieldTable<D> t;
    t.push_back(Number<D>("window_s", [](auto& d) -> auto& { return d.window_s; }, "s", kWindow,
                          "window of the run's verdict: detected = no alarm before the onset and the first alarm in [onset, onset + window]"));
    t.push_back(Number<D>("recovery_epsilon", [](auto& d) -> auto& { return d.recovery_epsilon; }, "1",
                          Between(0, 1), "health band of recovery: |H - L| <= epsilon (H and L in [0, 1])"));
    t.push_back(Number<D>("prefault_window_s", [](auto& d) -> auto& { return d.prefault_window_s; }, "s", kWindow,
                          "window before the onset over which the pre-fault health level L is averaged"));
    t.push_back(Number<D>("recovery_hold_s", [](auto& d) -> auto& { return d.recovery_hold_s; }, "s", kHold,
                          "time H must stay within the band to count as recovered"));
    return t;
  }();
  return table;
}

bool DetectionParams::operator==(const DetectionParams& o) const {
  return window_s == o.window_s && recovery_epsilon == o.recovery_epsilon &&
         prefault_window_s == o.prefault_window_s && recovery_hold_s == o.recovery_hold_s;
}

AlarmOutcome EitherAlarm(const AlarmOutcome& a, const AlarmOutcome& b) {
  AlarmOutcome e;
  e.fault_present = a.fault_present || b.fault_present;
  e.alarm_before_onset = a.alarm_before_onset || b.alarm_before_onset;
  e.delay_s = std::isnan(a.delay_s) ? b.delay_s : std::isnan(b.delay_s) ? a.delay_s : std::min(a.delay_s, b.delay_s);
  return e;
}

const char* ToString(RunVerdict v) {
  switch (v) {
    case RunVerdict::kNoAlarm: return "no alarm";
    case RunVerdict::kFalseAlarm: return "false alarm";
    case RunVerdict::kDetected: return "detected";
    case RunVerdict::kMissed: return "missed";
  }
  return "?";
}

RunVerdict ScoreRun(const AlarmOutcome& a, double window_s) {
  if (a.alarm_before_onset) return RunVerdict::kFalseAlarm;
  if (!a.fault_present) return RunVerdict::kNoAlarm;
  return a.delay_s <= window_s + kWindowTolerance_s ? RunVerdict::kDetected : RunVerdict::kMissed;
}

double DetectionDelay(const AlarmOutcome& a) {
  return a.fault_present && !a.alarm_before_onset ? a.delay_s : NAN;
}

DetectionResult EvaluateDetection(const std::vector<double>& t, const std::vector<bool>& alarm,
                                  const std::vector<bool>& active, std::optional<double> onset,
                                  const DetectionParams& p) {
  CheckSeries(t, alarm.size(), "EvaluateDetection");
  CheckSeries(t, active.size(), "EvaluateDetection (monitor_active)");
  DetectionResult r;
  const double t_f = onset ? *onset : NAN;
  r.fault_present = onset.has_value();
  r.onset_s = t_f;
  r.alarms.fault_present = r.fault_present;
  r.first_alarm_s = NAN;
  double first_false_alarm = NAN;
  bool prev = false;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!(alarm[i] && active[i])) {
      prev = false;
      continue;
    }
    if (!prev) ++r.alarm_episodes;
    prev = true;
    if (!r.any_alarm) r.first_alarm_s = t[i];
    r.any_alarm = true;
    const double hold = HoldOf(t, i);
    r.time_under_alarm_s += hold;
    if (IsBeforeOnset(t[i], t_f)) {
      if (!r.alarms.alarm_before_onset) first_false_alarm = t[i];
      r.alarms.alarm_before_onset = true;
      r.time_under_alarm_before_onset_s += hold;
    } else {
      r.time_under_alarm_after_onset_s += hold;
      if (std::isnan(r.alarms.delay_s)) r.alarms.delay_s = t[i] - t_f;
    }
  }
  // Time at risk: monitored intervals [t_i, t_{i+1}) before min(t_f, first false alarm).
  double end = r.fault_present ? t_f : INFINITY;
  if (r.alarms.alarm_before_onset) end = std::min(end, first_false_alarm);
  for (size_t i = 0; i + 1 < t.size() && t[i] < end; ++i)
    if (active[i]) r.at_risk_s += std::min(t[i + 1], end) - t[i];
  r.verdict = ScoreRun(r.alarms, p.window_s);
  r.detection_delay_s = DetectionDelay(r.alarms);
  r.false_alarm = r.verdict == RunVerdict::kFalseAlarm;
  r.detected = r.verdict == RunVerdict::kDetected;
  r.missed_detection = r.verdict == RunVerdict::kMissed;
  return r;
}

namespace {

// P(X ≤ k | μ), X ~ Poisson(μ), summed in log space around the largest term (k ≥ 0, μ > 0).
double PoissonCdf(long k, double mu) {
  const double log_mu = std::log(mu);
  auto log_term = [&](long i) { return -mu + static_cast<double>(i) * log_mu - std::lgamma(static_cast<double>(i) + 1.0); };
  const long peak = std::min<long>(k, static_cast<long>(std::floor(mu)));
  const double log_max = log_term(peak);
  double sum = 0.0;
  for (long i = 0; i <= k; ++i) sum += std::exp(log_term(i) - log_max);
  return std::min(1.0, std::exp(log_max + std::log(sum)));
}

// The μ where the decreasing function cdf(μ) = P(X ≤ k | μ) equals `target`, by bisection.
double SolvePoissonCdf(long k, double target) {
  double lo = 0.0, hi = static_cast<double>(k) + 1.0;
  while (PoissonCdf(k, hi) > target) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid > 0.0 && PoissonCdf(k, mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

CountInterval GarwoodInterval(long k, double confidence) {
  if (k < 0 || !(confidence > 0.0) || !(confidence < 1.0)) {
    std::ostringstream os;
    os << "GarwoodInterval: need events >= 0 and confidence in (0, 1), got " << k << " and " << confidence;
    throw std::invalid_argument(os.str());
  }
  const double tail = 0.5 * (1.0 - confidence);
  CountInterval c;
  c.upper = SolvePoissonCdf(k, tail);                       // P(X ≤ k | μ_U) = tail
  c.lower = k == 0 ? 0.0 : SolvePoissonCdf(k - 1, 1.0 - tail);  // P(X ≥ k | μ_L) = tail
  return c;
}

PoissonRate FalseAlarmsPerHour(long events, double at_risk_s) {
  if (events < 0 || !(at_risk_s >= 0.0) || !std::isfinite(at_risk_s)) {
    std::ostringstream os;
    os << "FalseAlarmsPerHour: need events >= 0 and a finite time at risk >= 0, got " << events << " and "
       << at_risk_s << " s";
    throw std::invalid_argument(os.str());
  }
  PoissonRate r;
  r.events = events;
  r.exposure_h = at_risk_s / 3600.0;
  if (r.exposure_h == 0.0) {
    r.per_hour = events > 0 ? INFINITY : NAN;
    r.lower = events > 0 ? INFINITY : 0.0;
    return r;
  }
  const CountInterval c = GarwoodInterval(events);
  r.per_hour = static_cast<double>(events) / r.exposure_h;
  r.lower = c.lower / r.exposure_h;
  r.upper = c.upper / r.exposure_h;
  return r;
}

HealthRecovery EvaluateHealthRecovery(const std::vector<double>& t,
                                      const std::vector<double>& h, double onset,
                                      const DetectionParams& p) {
  CheckSeries(t, h.size(), "EvaluateHealthRecovery");
  HealthRecovery r;
  r.recovery_time_s = NAN;
  double sum = 0.0;
  int count = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= onset - p.prefault_window_s && t[i] < onset) {
      sum += h[i];
      ++count;
    }
  if (count == 0) {
    r.prefault_level = NAN;
    return r;
  }
  const double level = sum / count;
  r.prefault_level = level;
  auto within = [&](size_t i) { return std::abs(h[i] - level) <= p.recovery_epsilon; };
  size_t i = 0;
  while (i < t.size() && t[i] < onset) ++i;
  const size_t first_after = i;
  while (i < t.size() && within(i)) ++i;
  if (i == t.size()) {
    // Never left the band after onset (or no sample after onset at all).
    r.recovered = first_after < t.size();
    r.recovery_time_s = r.recovered ? 0.0 : NAN;
    return r;
  }
  r.departed = true;
  for (; i < t.size(); ++i) {
    if (!within(i)) continue;
    if (t.back() - t[i] < p.recovery_hold_s) break;  // the hold would run past the series
    size_t j = i;
    while (j < t.size() && t[j] <= t[i] + p.recovery_hold_s && within(j)) ++j;
    if (j == t.size() || t[j] > t[i] + p.recovery_hold_s) {
      r.recovered = true;
      r.recovery_time_s = t[i] - onset;
      return r;
    }
    i = j;  // sample j left the band again; resume after it
  }
  return r;
}

WilsonInterval WilsonScoreInterval(long k, long n, double z) {
  if (n < 0 || k < 0 || k > n) {
    std::ostringstream os;
    os << "WilsonScoreInterval: need 0 <= successes <= trials, got " << k << " of " << n;
    throw std::invalid_argument(os.str());
  }
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), ph = static_cast<double>(k) / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (ph + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(ph * (1.0 - ph) / nn + z2 / (4.0 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace roverhm
