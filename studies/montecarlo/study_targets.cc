#include "studies/montecarlo/study_targets.h"

#include <cmath>

#include "core/config/number_text.h"
#include "core/faults/fault.h"
#include "core/guidance/angles.h"
#include "core/sim/mission.h"

namespace roverhm {

namespace {

constexpr TargetMetric kMetrics[] = {TargetMetric::kFalseAlarm,    TargetMetric::kFalseAlarmsPerHour,
                                     TargetMetric::kDetected,      TargetMetric::kWithin1s,
                                     TargetMetric::kWithin5s,      TargetMetric::kClassIsolated,
                                     TargetMetric::kWheelIsolated, TargetMetric::kSideIsolated,
                                     TargetMetric::kClassIsolatedFirst, TargetMetric::kWheelIsolatedFirst,
                                     TargetMetric::kSideIsolatedFirst};
constexpr FaultType kFaultTypes[] = {FaultType::kNone,         FaultType::kGyroOffset,
                                     FaultType::kGyroDrift,    FaultType::kMotorFailure,
                                     FaultType::kMotorDegradation, FaultType::kFriction};

template <class Values>
std::vector<std::string> Names(const Values& values) {
  std::vector<std::string> names;
  for (const auto& v : values) names.push_back(ToString(v));
  return names;
}

// One bound of the magnitude range: the SI key or the degree key (gyro faults), not both.
void ReadMagnitudeBound(YamlMap& t, const char* si_key, const char* deg_key, FaultType fault,
                        double& bound, std::string& text, const char* relation) {
  const bool si = t.Has(si_key), deg = t.Has(deg_key);
  if (!si && !deg) return;
  if (si && deg) t.Fail(deg_key, std::string("give one of ") + si_key + " and " + deg_key + ", not both");
  const char* key = si ? si_key : deg_key;
  if (fault == FaultType::kNone || fault == FaultType::kMotorFailure)
    t.Fail(key, std::string("needs a fault with a magnitude (gyro-offset, gyro-drift, motor-degradation, "
                            "friction), got ") + (fault == FaultType::kNone ? "none or no fault" : ToString(fault)));
  if (deg && !IsSensorFault(fault))
    t.Fail(key, std::string("degrees apply to gyro-offset and gyro-drift only; ") + ToString(fault) +
                    " takes " + si_key);
  double v = NAN;
  t.Read(key, v);
  const char* unit = !deg ? (fault == FaultType::kGyroOffset   ? " rad"
                             : fault == FaultType::kGyroDrift ? " rad/s"
                                                              : "")
                          : (fault == FaultType::kGyroOffset ? " deg" : " deg/s");
  if (!text.empty()) text += ", ";
  text += std::string("magnitude ") + relation + " " + RoundTripText(v) + unit;
  bound = deg ? DegToRad(v) : v;  // as faults[0].magnitude_deg converts
}

StudyTarget ReadTarget(YamlMap& t) {
  StudyTarget s;
  s.where = t.Where(t.node());
  if (!t.Has("metric")) t.Fail("metric", "each target needs a metric (allowed: false_alarm|false_alarms_per_hour|detected|within_1s|within_5s|class_isolated|wheel_isolated|side_isolated|class_isolated_first|wheel_isolated_first|side_isolated_first)");
  std::string metric;
  t.Read("metric", metric, Names(kMetrics));
  for (TargetMetric m : kMetrics)
    if (metric == ToString(m)) s.metric = m;
  const bool at_most = IsAtMostMetric(s.metric);
  const char* bound_key = at_most ? "at_most" : "at_least";
  const char* other_key = at_most ? "at_least" : "at_most";
  if (t.Has(other_key))
    t.Fail(other_key, std::string("metric ") + metric + " takes " + bound_key + " (" +
                          (at_most ? "a rate it must stay below" : "a rate it must reach") + ")");
  if (!t.Has(bound_key)) t.Fail(bound_key, std::string("metric ") + metric + " needs " + bound_key);
  if (s.metric == TargetMetric::kFalseAlarmsPerHour)
    t.Read(bound_key, s.bound, 0.0, 1e300);
  else
    t.Read(bound_key, s.bound, 0.0, 1.0);

  FaultType fault = FaultType::kNone;
  if (t.Has("fault")) {
    std::string f;
    t.Read("fault", f, Names(kFaultTypes));
    fault = ParseFaultType(f, "fault");
    s.fault = f;
  }
  if (IsDetectionMetric(s.metric) && s.fault && fault == FaultType::kNone)
    t.Fail("fault", std::string("metric ") + metric + " is measured on faulty runs; fault none has none");
  if (t.Has("mission")) {
    std::string m;
    t.Read("mission", m, Names(std::vector<MissionKind>{MissionKind::kStraight, MissionKind::kSerpentine,
                                                        MissionKind::kWaypoints}));
    s.mission = m;
  }
  for (const char* key : {"residual", "threshold"})
    if (IsIsolationMetric(s.metric) && t.Has(key))
      t.Fail(key, std::string("metric ") + metric +
                      " takes no residual or threshold: fault isolation reads the adaptive alarms of every residual");
  t.Read("residual", s.residual, {"any", "heading", "velocity", "wheel_speed", "motor_current", "effort"});
  t.Read("threshold", s.threshold, {"adaptive", "static"});
  std::string magnitude_text;
  ReadMagnitudeBound(t, "magnitude_at_least", "magnitude_deg_at_least", fault, s.magnitude_min, magnitude_text, ">=");
  ReadMagnitudeBound(t, "magnitude_at_most", "magnitude_deg_at_most", fault, s.magnitude_max, magnitude_text, "<=");
  if (s.magnitude_min > s.magnitude_max)
    t.Fail(t.Has("magnitude_at_most") ? "magnitude_at_most" : "magnitude_deg_at_most",
           "the magnitude range is empty (its lower bound is above its upper bound)");
  t.Finish();

  std::string d = s.fault ? *s.fault : (IsDetectionMetric(s.metric) ? "every faulty run" : "every run");
  if (s.mission) d += ", " + *s.mission;
  if (!magnitude_text.empty()) d += ", " + magnitude_text;
  if (!IsIsolationMetric(s.metric) && (s.residual != "any" || s.threshold != "adaptive"))
    d += ", " + s.residual + " " + s.threshold;
  d += std::string(": ") + metric + (at_most ? " <= " : " >= ") + RoundTripText(s.bound);
  s.description = d;
  return s;
}

}  // namespace

const char* ToString(TargetMetric m) {
  switch (m) {
    case TargetMetric::kFalseAlarm: return "false_alarm";
    case TargetMetric::kFalseAlarmsPerHour: return "false_alarms_per_hour";
    case TargetMetric::kDetected: return "detected";
    case TargetMetric::kWithin1s: return "within_1s";
    case TargetMetric::kWithin5s: return "within_5s";
    case TargetMetric::kClassIsolated: return "class_isolated";
    case TargetMetric::kWheelIsolated: return "wheel_isolated";
    case TargetMetric::kSideIsolated: return "side_isolated";
    case TargetMetric::kClassIsolatedFirst: return "class_isolated_first";
    case TargetMetric::kWheelIsolatedFirst: return "wheel_isolated_first";
    case TargetMetric::kSideIsolatedFirst: return "side_isolated_first";
  }
  return "?";
}

bool IsAtMostMetric(TargetMetric m) {
  return m == TargetMetric::kFalseAlarm || m == TargetMetric::kFalseAlarmsPerHour;
}
bool IsDetectionMetric(TargetMetric m) {
  return m == TargetMetric::kDetected || m == TargetMetric::kWithin1s || m == TargetMetric::kWithin5s;
}
bool IsIsolationMetric(TargetMetric m) {
  return m == TargetMetric::kClassIsolated || m == TargetMetric::kWheelIsolated ||
         m == TargetMetric::kSideIsolated || m == TargetMetric::kClassIsolatedFirst ||
         m == TargetMetric::kWheelIsolatedFirst || m == TargetMetric::kSideIsolatedFirst;
}

std::vector<StudyTarget> ReadStudyTargets(YamlMap& root) {
  std::vector<StudyTarget> targets;
  if (!root.Has("targets")) return targets;
  const YAML::Node list = root.Raw("targets");
  if (!list.IsSequence()) root.Fail("targets", "expected a list of targets ({metric: ..., at_least|at_most: ...})");
  int i = 0;
  for (const YAML::Node& n : list) {
    YamlMap t(n, root.file(), "targets[" + std::to_string(i++) + "]");
    if (!n.IsMap()) t.Fail("metric", "each target must be a mapping ({metric: ..., at_least|at_most: ...})");
    targets.push_back(ReadTarget(t));
  }
  return targets;
}

}  // namespace roverhm
