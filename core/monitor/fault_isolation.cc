#include "core/monitor/fault_isolation.h"

#include <algorithm>
#include <cstdio>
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
    t.push_back(Number<I>("revision_ratio", [](auto& q) -> auto& { return q.revision_ratio; }, "1",
                          Between(1, 1e6, true),
                          "a later answer of a signature-table row at least as specific replaces the decision only "
                          "when its deciding peak |R/dR_tol| is at least this multiple of the current decision's"));
    return t;
  }();
  return table;
}

namespace {

struct ChannelEvidence {
  bool alarmed = false;
  double first_alarm_s = NAN;
  long first_alarm_k = -1;
  double z = 0.0;         // signed peak of R/ΔR_tol since t_a
  double residual = 0.0;  // R at that peak
  double expected = 0.0;  // U at that peak
};
using Evidence = std::array<ChannelEvidence, kResidualChannelCount>;

// Adds sample k to every channel's evidence.
void Accumulate(const IsolationTraces& tr, size_t k, Evidence& ev) {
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

// The table's answer at one sample, and what its evidence text is made of (the deciding
// channel, its evidence, the row's reason). It becomes an IsolationDecision, text and all, only
// when it is recorded (Recorded): the revision scan asks the table at every sample.
struct Answer {
  const char* fault = "none";
  int wheel = -1, side = -1, row = 0, channel = 0;
  ChannelEvidence e;
  const char* why = "";
  double strength() const { return std::abs(e.z); }
  bool Same(const IsolationDecision& d) const { return d.fault == fault && d.wheel == wheel && d.side == side; }
};

// The answer of row `row` read on channel c (its signed peak is the evidence).
Answer Located(const char* fault, int wheel, int side, int row, int c, const ChannelEvidence& e, const char* why) {
  return Answer{fault, wheel, side, row, c, e, why};
}

// The answer as a decision made at decided_s.
IsolationDecision Recorded(const Answer& a, double decided_s) {
  IsolationDecision d;
  d.fault = a.fault;
  d.wheel = a.wheel;
  d.side = a.side;
  d.time_s = a.e.first_alarm_s;
  d.decided_s = decided_s;
  d.row = a.row;
  d.strength = a.strength();
  const char* unit = UnitOf(ChannelAt(a.channel).family);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s z = %.3g (R = %.3g %s, U = %.3g %s)%s%s", ChannelName(a.channel).c_str(),
                a.e.z, a.e.residual, unit, a.e.expected, unit, *a.why ? ": " : "", a.why);
  d.evidence = buf;
  return d;
}

// The signature table (header) over the evidence accumulated so far.
Answer Decide(const IsolationTraces& tr, const Evidence& ev, const IsolationParams& p) {
  using F = ResidualFamily;
  auto at = [&](F f, int i) -> const ChannelEvidence& { return ev[ChannelIndex(f, i)]; };

  // 1. A stopped wheel.
  int locked = -1;
  for (int w = 0; w < 6; ++w) {
    const ChannelEvidence& e = at(F::kWheelSpeed, w);
    if (e.alarmed && e.residual < -p.locked_fraction * std::abs(e.expected) &&
        (locked < 0 || e.z < at(F::kWheelSpeed, locked).z))
      locked = w;
  }
  if (locked >= 0)
    return Located("motor-failure", locked, locked / 3, 1, ChannelIndex(F::kWheelSpeed, locked),
                   at(F::kWheelSpeed, locked), "the wheel stopped");

  // 2. Extra current on one motor: degradation (wheel not braked) or friction (braked).
  int loaded = -1;
  for (int w = 0; w < 6; ++w) {
    const ChannelEvidence& e = at(F::kMotorCurrent, w);
    if (e.alarmed && e.residual > 0 && (loaded < 0 || e.z > at(F::kMotorCurrent, loaded).z)) loaded = w;
  }
  if (loaded >= 0) {
    // Braked: the wheel runs slow by at least half its wheel-speed threshold.
    const bool braked = at(F::kWheelSpeed, loaded).z <= -0.5;
    return Located(braked ? "friction" : "motor-degradation", loaded, loaded / 3, 2,
                   ChannelIndex(F::kMotorCurrent, loaded), at(F::kMotorCurrent, loaded),
                   braked ? "extra current, the wheel braked" : "extra current, the wheel not braked");
  }
  // 3. A slowed wheel short of stopped.
  int slowed = -1;
  for (int w = 0; w < 6; ++w) {
    const ChannelEvidence& e = at(F::kWheelSpeed, w);
    if (e.alarmed && e.residual < 0 && (slowed < 0 || e.z < at(F::kWheelSpeed, slowed).z)) slowed = w;
  }
  if (slowed >= 0)
    return Located("friction", slowed, slowed / 3, 3, ChannelIndex(F::kWheelSpeed, slowed),
                   at(F::kWheelSpeed, slowed), "the wheel slowed");

  // 4. Heading only: a gyro fault, step or ramp.
  const int hc = ChannelIndex(F::kHeading, 0);
  const ChannelEvidence& h = ev[hc];
  if (h.alarmed) {
    // Step or ramp: R_ψ at the first alarm against its mean over the 5 samples before it (a
    // step of m arrives within one sample; a ramp that has just crossed the threshold is
    // within ~5·T·rate of it, far below half its value).
    const long k = h.first_alarm_k;
    const std::vector<double>& r = tr.residual[hc];
    double before = 0.0;
    int m = 0;
    for (long j = std::max(0L, k - 5); j < k; ++j, ++m) before += r[j];
    const double step = m > 0 ? std::abs(r[k] - before / m) : std::abs(r[k]);
    const bool is_step = step >= p.step_fraction * std::abs(r[k]);
    return Located(is_step ? "gyro-offset" : "gyro-drift", -1, -1, 4, hc, h,
                   is_step ? "the heading stepped" : "the heading ramped");
  }
  // 5. Side effort or speed only: an actuator fault that no wheel channel resolves.
  for (int side = 0; side < 2; ++side) {
    const ChannelEvidence& e = at(F::kEffort, side);
    if (e.alarmed) {
      // The side that needs more effort than expected is the weakened or dragging one.
      const int s = e.residual >= 0 ? side : 1 - side;
      return Located("motor-degradation|friction", -1, s, 5, ChannelIndex(F::kEffort, side), e,
                     "side effort only");
    }
  }
  const int vc = ChannelIndex(F::kVelocity, 0);
  return Located("motor-degradation|friction", -1, -1, 6, vc, ev[vc], "velocity only");
}

}  // namespace

const IsolationDecision& IsolationResult::First() const {
  static const IsolationDecision none;
  return decisions.empty() ? none : decisions.front();
}

const IsolationDecision& IsolationResult::Final() const {
  static const IsolationDecision none;
  return decisions.empty() ? none : decisions.back();
}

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
  IsolationResult result;
  if (k_a < 0) return result;
  const double t_end = tr.t_s[k_a] + p.window_s;

  // The first decision: the evidence of W_0.
  Evidence ev;
  size_t k = static_cast<size_t>(k_a);
  double last_s = tr.t_s[k];
  for (; k < n && tr.t_s[k] <= t_end; ++k) {
    if (!tr.active[k]) continue;
    Accumulate(tr, k, ev);
    last_s = tr.t_s[k];
  }
  result.decisions.push_back(Recorded(Decide(tr, ev, p), k < n ? t_end : last_s));

  // Revisions over the growing window (header: "revisions").
  for (; k < n; ++k) {
    if (!tr.active[k]) continue;
    Accumulate(tr, k, ev);
    const IsolationDecision& current = result.decisions.back();
    const Answer next = Decide(tr, ev, p);
    if (next.Same(current)) continue;
    // A row at least as specific, on a peak ρ times as strong (header: "revisions").
    if (next.row > current.row || next.strength() < p.revision_ratio * current.strength) continue;
    result.decisions.push_back(Recorded(next, tr.t_s[k]));
  }
  return result;
}

IsolationScore ScoreIsolation(const IsolationDecision& isolated, const std::string& fault_type, int wheel,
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
