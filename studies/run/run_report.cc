#include "studies/run/run_report.h"

#include <cmath>
#include <cstdio>

#include "core/guidance/angles.h"
#include "core/plant/rover_state.h"
#include "studies/io/number_format.h"

namespace roverhm {

namespace {

std::string Pad(std::string s, size_t width) {
  // Column widths count code points, not bytes ("—" is three bytes).
  size_t chars = 0;
  for (unsigned char c : s) chars += (c & 0xC0) != 0x80;
  if (chars < width) s.append(width - chars, ' ');
  return s;
}

}  // namespace

RunEnd DescribeRunEnd(const RunResult& r) {
  RunEnd e;
  if (!r.ok()) {
    e.word = "solver failure";
    e.detail = r.report.message.empty() ? "at " + FormatSeconds(r.report.t_end_s) : r.report.message;
  } else if (r.outcome.completed) {
    e.word = "completed";
    e.detail = "every waypoint reached at " + FormatSeconds(r.outcome.completion_time_s);
  } else if (r.report.status == HybridStatus::kCompleted) {
    e.word = "time limit";
    e.detail = FormatSeconds(r.report.t_end_s) + " reached before the last waypoint";
  } else {
    e.word = "stopped";
    const std::string& why = r.outcome.stop_reason.empty() ? r.report.message : r.outcome.stop_reason;
    e.detail = why + (why.find(" at t = ") == std::string::npos ? " at t = " + FormatSeconds(r.report.t_end_s) : "");
  }
  return e;
}

std::string FaultText(const std::vector<FaultSpec>& faults) {
  std::string s;
  for (const FaultSpec& f : faults) {
    if (f.type == FaultType::kNone) continue;
    std::string one = ToString(f.type);
    switch (f.type) {
      case FaultType::kGyroOffset:
        one += " " + FormatNumber(RadToDeg(f.magnitude), "%.3g") + " deg";
        break;
      case FaultType::kGyroDrift:
        one += " " + FormatNumber(RadToDeg(f.magnitude), "%.3g") + " deg/s";
        break;
      case FaultType::kMotorDegradation:
        one += " " + FormatNumber(100 * f.magnitude, "%.3g") + " % torque lost";
        break;
      case FaultType::kFriction:
        one += " +" + FormatNumber(100 * f.magnitude, "%.3g") + " % viscous friction";
        break;
      case FaultType::kMotorFailure:
      case FaultType::kNone:
        break;
    }
    if (IsWheelFault(f.type)) one += std::string(", ") + WheelName(f.wheel) + " wheel";
    one += ", onset " + FormatSeconds(f.onset_s);
    s += (s.empty() ? "" : "; ") + one;
  }
  return s.empty() ? "none (fault-free run)" : s;
}

std::string DetectionVerdict(const DetectionResult& d) { return ToString(d.verdict); }

std::string BriefVerdict(const DetectionResult& d) {
  const std::string verdict = DetectionVerdict(d);
  switch (d.verdict) {
    case RunVerdict::kFalseAlarm:
      return verdict + " at " + FormatSeconds(d.first_alarm_s) + (d.fault_present ? " (before the onset)" : "");
    case RunVerdict::kDetected:
      return verdict + ", delay " + FormatSeconds(d.detection_delay_s);
    case RunVerdict::kMissed:
      return std::isfinite(d.detection_delay_s)
                 ? verdict + ", first alarm " + FormatSeconds(d.detection_delay_s) + " after the onset"
                 : verdict;
    case RunVerdict::kNoAlarm:
      break;
  }
  return verdict;
}

std::string FormatDetectionTable(const std::vector<FaultSpec>& faults, std::optional<double> onset_s,
                                 double window_s, const std::vector<DetectionRow>& rows) {
  std::string out = "fault: " + FaultText(faults) + "\n";
  if (onset_s) {
    out += "detection window: " + FormatNumber(window_s, "%.3g") + " s after the onset (detected = no alarm before " +
           FormatSeconds(*onset_s) + " and the first alarm in [" + FormatSeconds(*onset_s) + ", " +
           FormatSeconds(*onset_s + window_s) + "]; an alarm before the onset is a false alarm, not a detection)\n";
  } else {
    out += "detection window: none (fault-free run: any alarm is a false alarm)\n";
  }
  const size_t w_res = 15, w_kind = 10, w_verdict = 13, w_first = 16;  // "false alarm" + 2
  out += "  " + Pad("residual", w_res) + Pad("threshold", w_kind) + Pad("verdict", w_verdict) +
         Pad("first alarm", w_first) + "delay\n";
  for (const auto& [name, rd] : rows) {
    for (const auto& [kind, d] : {std::pair<const char*, const DetectionResult*>{"adaptive", &rd.adaptive},
                                  {"static", &rd.fixed}}) {
      std::string delay = "—";
      if (d->fault_present && d->false_alarm)
        delay = "— (false alarm: not scored)";
      else if (d->fault_present && std::isfinite(d->detection_delay_s))
        delay = FormatSeconds(d->detection_delay_s) + (d->detected ? "" : " (after the window)");
      out += "  " + Pad(name, w_res) + Pad(kind, w_kind) + Pad(DetectionVerdict(*d), w_verdict) +
             Pad(d->any_alarm ? FormatSeconds(d->first_alarm_s) : "—", w_first) + delay + "\n";
    }
  }
  return out;
}

namespace {

// "motor-failure, middle-left wheel, decided by the alarm at t = 12.00 s".
std::string DecisionText(const IsolationDecision& d) {
  if (d.fault == "none") return "none (no alarm)";
  std::string out = d.fault;
  if (d.wheel >= 0) out += std::string(", ") + WheelName(d.wheel) + " wheel";
  else if (d.side >= 0) out += std::string(", ") + SideName(d.side) + " side";
  return out + ", decided by the alarm at t = " + FormatSeconds(d.time_s);
}

}  // namespace

std::string IsolationText(const IsolationResult& iso) {
  std::string out = DecisionText(iso.Final());
  if (iso.Revisions() > 0)
    out += " (revised at t = " + FormatSeconds(iso.Final().decided_s) + "; first decision at t = " +
           FormatSeconds(iso.First().decided_s) + ": " + DecisionText(iso.First()) + "; " +
           std::to_string(iso.Revisions()) + (iso.Revisions() == 1 ? " revision)" : " revisions)");
  return out;
}

std::string IsolationDecisionsText(const IsolationResult& iso) {
  std::string out;
  for (size_t i = 0; i < iso.decisions.size(); ++i) {
    const IsolationDecision& d = iso.decisions[i];
    out += std::string("  ") + (i == 0 ? "first decision" : "revision") + " at t = " + FormatSeconds(d.decided_s) +
           ": " + DecisionText(d) + " (row " + std::to_string(d.row) + ", " + d.evidence + ")\n";
  }
  return out;
}

std::string RunIsolationText(const RunResult& r) {
  // Isolation reads the adaptive alarms of every channel: after a false alarm of those before
  // the onset, its answer was decided by it and is scored wrong (fault_isolation.h ScoreIsolation).
  const bool decided_by_false_alarm = r.fault_onset_s && IsFalseAlarm(r.detection.any.adaptive.alarms);
  return IsolationText(r.isolation) +
         (decided_by_false_alarm ? " (an alarm before the onset decided it: scored wrong)" : "");
}

std::string FormatMonitorVerdict(const RunResult& r, const RunConfig& config) {
  std::vector<DetectionRow> rows;
  for (ResidualFamily f : kResidualFamilies)
    if (!IsActuatorFamily(f) || config.monitor.actuator_residuals) rows.push_back({ToString(f), r.detection.of(f)});
  rows.push_back({"any", r.detection.any});
  return FormatDetectionTable(config.faults, r.fault_onset_s, config.scoring.detection.window_s, rows) +
         "isolation: " + RunIsolationText(r) + "\n" + (r.isolation.Revisions() > 0 ? IsolationDecisionsText(r.isolation) : "");
}

}  // namespace roverhm
