#include "core/monitor/fault_isolation.h"

#include <algorithm>
#include <stdexcept>

#include "core/config/validation.h"

namespace roverhm {

void IsolationParams::Validate(const std::string& name) const { CheckFields(IsolationFields(), *this, name); }

const FieldTable<IsolationParams>& IsolationFields() {
  static const FieldTable<IsolationParams> table = [] {
    using I = IsolationParams;
    FieldTable<I> t;
    t.push_back(Number<I>("window_s", [](auto& q) -> auto& { return q.window_s; }, "s", Between(0, 1e3, true),
                          "evidence window after the first alarm of any residual"));
    t.push_back(Number<I>("locked_fraction", [](auto& q) -> auto& { return q.locked_fraction; }, "1",
                          Between(0, 1, true), "a wheel-speed residual below -f |omega_obs| reads as a stopped wheel"));
    t.push_back(Number<I>("step_fraction", [](auto& q) -> auto& { return q.step_fraction; }, "1", Between(0, 1, true),
                          "a heading residual that steps by this fraction of itself into its first alarm is an "
                          "offset, otherwise a drift"));
    return t;
  }();
  return table;
}

namespace {

struct ChannelEvidence {
  bool alarmed = false;
  double first_alarm_s = NAN;
  long first_alarm_k = -1;
  double z = 0.0;         // signed peak of R/ΔR_tol in the window
  double residual = 0.0;  // R at that peak
  double expected = 0.0;  // U at that peak
};

IsolationResult Located(const char* fault, int wheel, int side, double t) {
  IsolationResult r;
  r.fault = fault;
  r.wheel = wheel;
  r.side = side;
  r.time_s = t;
  return r;
}

}  // namespace

IsolationResult IsolateFault(const IsolationTraces& tr, const IsolationParams& p) {
  p.Validate();
  const size_t n = tr.t_s.size();
  auto check = [&](size_t m, const char* what) {
    if (m != n)
      throw std::invalid_argument(std::string("IsolateFault: ") + what + " has " +
                                  std::to_string(m) + " samples, t_s has " + std::to_string(n));
  };
  check(tr.active.size(), "active");
  for (int c = 0; c < kResidualChannelCount; ++c) {
    check(tr.alarm[c].size(), "alarm");
    check(tr.residual[c].size(), "residual");
    check(tr.threshold[c].size(), "threshold");
    check(tr.expected[c].size(), "expected");
  }
  // First alarm of any channel.
  long k_a = -1;
  for (size_t k = 0; k < n && k_a < 0; ++k) {
    if (!tr.active[k]) continue;
    for (int c = 0; c < kResidualChannelCount; ++c)
      if (tr.alarm[c][k]) k_a = static_cast<long>(k);
  }
  if (k_a < 0) return IsolationResult{};
  const double t_end = tr.t_s[k_a] + p.window_s;

  std::array<ChannelEvidence, kResidualChannelCount> ev;
  for (size_t k = static_cast<size_t>(k_a); k < n && tr.t_s[k] <= t_end; ++k) {
    if (!tr.active[k]) continue;
    for (int c = 0; c < kResidualChannelCount; ++c) {
      ChannelEvidence& e = ev[c];
      if (tr.alarm[c][k] && !e.alarmed) {
        e.alarmed = true;
        e.first_alarm_s = tr.t_s[k];
        e.first_alarm_k = static_cast<long>(k);
      }
      const double tol = tr.threshold[c][k];
      const double z = tol > 0 ? tr.residual[c][k] / tol : 0.0;
      if (std::abs(z) > std::abs(e.z)) {
        e.z = z;
        e.residual = tr.residual[c][k];
        e.expected = tr.expected[c][k];
      }
    }
  }
  auto at = [&](ResidualFamily f, int i) -> const ChannelEvidence& { return ev[ChannelIndex(f, i)]; };
  using F = ResidualFamily;

  // 1. A stopped wheel.
  int locked = -1;
  for (int w = 0; w < 6; ++w) {
    const ChannelEvidence& e = at(F::kWheelSpeed, w);
    if (e.alarmed && e.residual < -p.locked_fraction * std::abs(e.expected) &&
        (locked < 0 || e.z < at(F::kWheelSpeed, locked).z))
      locked = w;
  }
  if (locked >= 0)
    return Located("motor-failure", locked, locked / 3, at(F::kWheelSpeed, locked).first_alarm_s);

  // 2. Extra current on one motor: degradation (wheel not braked) or friction (braked).
  int loaded = -1;
  for (int w = 0; w < 6; ++w) {
    const ChannelEvidence& e = at(F::kMotorCurrent, w);
    if (e.alarmed && e.residual > 0 && (loaded < 0 || e.z > at(F::kMotorCurrent, loaded).z)) loaded = w;
  }
  if (loaded >= 0) {
    // Braked: the wheel runs slow by at least half its wheel-speed threshold.
    const bool braked = at(F::kWheelSpeed, loaded).z <= -0.5;
    return Located(braked ? "friction" : "motor-degradation", loaded, loaded / 3,
                   at(F::kMotorCurrent, loaded).first_alarm_s);
  }
  // 3. A slowed wheel short of stopped.
  int slowed = -1;
  for (int w = 0; w < 6; ++w) {
    const ChannelEvidence& e = at(F::kWheelSpeed, w);
    if (e.alarmed && e.residual < 0 && (slowed < 0 || e.z < at(F::kWheelSpeed, slowed).z)) slowed = w;
  }
  if (slowed >= 0) return Located("friction", slowed, slowed / 3, at(F::kWheelSpeed, slowed).first_alarm_s);

  // 4. Heading only: a gyro fault, step or ramp.
  const ChannelEvidence& h = ev[ChannelIndex(F::kHeading, 0)];
  if (h.alarmed) {
    // Step or ramp: R_ψ at the first alarm against its mean over the 5 samples before it (a
    // step of m arrives within one sample; a ramp that has just crossed the threshold is
    // within ~5·T·rate of it, far below half its value).
    const long k = h.first_alarm_k;
    const std::vector<double>& r = tr.residual[ChannelIndex(F::kHeading, 0)];
    double before = 0.0;
    int m = 0;
    for (long j = std::max(0L, k - 5); j < k; ++j, ++m) before += r[j];
    const double step = m > 0 ? std::abs(r[k] - before / m) : std::abs(r[k]);
    const bool is_step = step >= p.step_fraction * std::abs(r[k]);
    return Located(is_step ? "gyro-offset" : "gyro-drift", -1, -1, h.first_alarm_s);
  }
  // 5. Side effort or speed only: an actuator fault that no wheel channel resolves.
  for (int side = 0; side < 2; ++side) {
    const ChannelEvidence& e = at(F::kEffort, side);
    if (e.alarmed) {
      // The side that needs more effort than expected is the weakened or dragging one.
      const int s = e.residual >= 0 ? side : 1 - side;
      return Located("motor-degradation|friction", -1, s, e.first_alarm_s);
    }
  }
  const ChannelEvidence& v = ev[ChannelIndex(F::kVelocity, 0)];
  return Located("motor-degradation|friction", -1, -1, v.first_alarm_s);
}

IsolationScore ScoreIsolation(const IsolationResult& isolated, const std::string& fault_type, int wheel,
                              const AlarmOutcome& alarms) {
  IsolationScore score;
  if (IsFalseAlarm(alarms)) return score;
  if (fault_type == "none") {
    score.fault = score.wheel = score.side = isolated.fault == "none";
    return score;
  }
  size_t start = 0;
  for (;;) {
    const size_t bar = isolated.fault.find('|', start);
    if (isolated.fault.compare(start, bar == std::string::npos ? std::string::npos : bar - start,
                               fault_type) == 0)
      score.fault = true;
    if (bar == std::string::npos) break;
    start = bar + 1;
  }
  if (!score.fault) return score;
  if (wheel < 0) {
    score.wheel = score.side = true;  // a sensor fault has no location
    return score;
  }
  score.wheel = isolated.wheel == wheel;
  const int side = isolated.wheel >= 0 ? isolated.wheel / 3 : isolated.side;
  score.side = side >= 0 && side == wheel / 3;
  return score;
}

}  // namespace roverhm
