#include "studies/montecarlo/study_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>
#include <sstream>

#include "studies/io/finite_output.h"
#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"
#include "studies/plot/gnuplot.h"
#include "core/monitor/fault_isolation.h"
#include "core/plant/rover_state.h"

namespace roverhm {

namespace {

// Report order of the residual rows: the monitor as a whole first.
constexpr Residual kResidualOrder[] = {Residual::kAny,        Residual::kHeading,
                                       Residual::kVelocity,   Residual::kWheelSpeed,
                                       Residual::kMotorCurrent, Residual::kEffort};

bool IsFaulty(const RunRecord& r) { return r.fault_type != "none"; }

double NearestRank(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const size_t n = sorted.size();
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
  return sorted[std::min(n, std::max<size_t>(rank, 1)) - 1];
}


// ROC point of one run at scale j, residual "any".
void RocAt(const RunRecord& r, ThresholdKind kind, size_t j, bool& false_alarm, bool& detected) {
  const RocRecord& a = r.roc[int(Residual::kAny)][int(kind)];
  false_alarm = j < a.false_alarm.size() && a.false_alarm[j];
  detected = j < a.delay_s.size() && !std::isnan(a.delay_s[j]);
}

int WheelIndexOf(const std::string& name) {
  if (name.empty()) return -1;
  return Index(ParseWheel(name));
}

// The alarms fault isolation reads: adaptive, any channel.
const AlarmOutcome& IsolationAlarms(const RunRecord& r) {
  return r.at(Residual::kAny, ThresholdKind::kAdaptive).alarms;
}

Residual ResidualNamed(const std::string& name) {
  for (Residual r : kResidualOrder)
    if (name == ToString(r)) return r;
  throw std::invalid_argument("study report: unknown residual '" + name + "'");
}
ThresholdKind KindNamed(const std::string& name) {
  return name == "static" ? ThresholdKind::kStatic : ThresholdKind::kAdaptive;
}

// What every table and target counts of a selection of runs, for one residual and threshold
// kind: each run scored by the rule (core/monitor/detection_metrics.h) once, here.
struct Tally {
  long runs = 0, faulty = 0, false_alarms = 0, detected = 0, within_1s = 0, within_5s = 0;
  long class_right = 0, wheel_right = 0, side_right = 0;                    // the final decision
  long first_class_right = 0, first_wheel_right = 0, first_side_right = 0;  // the first decision
  long revised = 0;  // runs whose first decision was revised
  double at_risk_s = 0.0;
  std::vector<double> delays;  // detected runs
  void Add(const RunRecord& r, Residual residual, ThresholdKind kind) {
    const DetectionRecord& d = r.at(residual, kind);
    ++runs;
    false_alarms += d.false_alarm();
    at_risk_s += d.at_risk_s;
    if (IsFaulty(r)) {
      ++faulty;
      if (d.detected) {
        ++detected;
        delays.push_back(DetectionDelay(d.alarms));
      }
      within_1s += DetectedWithin(d.alarms, 1.0);
      within_5s += DetectedWithin(d.alarms, 5.0);
    }
    const int wheel = WheelIndexOf(r.fault_wheel);
    const IsolationScore score = ScoreIsolation(r.isolation.Final(), r.fault_type, wheel, IsolationAlarms(r));
    class_right += score.fault;
    wheel_right += score.wheel;
    side_right += score.side;
    const IsolationScore first = ScoreIsolation(r.isolation.First(), r.fault_type, wheel, IsolationAlarms(r));
    first_class_right += first.fault;
    first_wheel_right += first.wheel;
    first_side_right += first.side;
    revised += r.isolation.Revisions() > 0;
  }
};

template <class Select>
Tally TallyOf(const std::vector<const RunRecord*>& ok, Residual residual, ThresholdKind kind, Select select) {
  Tally t;
  for (const RunRecord* r : ok)
    if (select(*r)) t.Add(*r, residual, kind);
  return t;
}

std::string RateText(const RateEstimate& e) {
  if (e.trials == 0) return "–";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.3f [%.3f, %.3f] (%ld/%ld)", e.rate, e.ci.lower, e.ci.upper,
                e.successes, e.trials);
  return buf;
}

// "0.41 [0.05, 1.5] (2 in 4.9 h)"
std::string PerHourText(const PoissonRate& r) {
  if (r.exposure_h == 0.0 && r.events == 0) return "–";
  return FormatNumber(r.per_hour, "%.3g") + " [" + FormatNumber(r.lower, "%.3g") + ", " +
         FormatNumber(r.upper, "%.3g") + "] (" + std::to_string(r.events) + " in " +
         FormatNumber(r.exposure_h, "%.3g") + " h)";
}

nlohmann::json RateJson(const RateEstimate& e) {
  return {{"successes", e.successes}, {"trials", e.trials}, {"rate", JsonNumber(e.rate)},
          {"wilson95", {e.ci.lower, e.ci.upper}}};
}

nlohmann::json PerHourJson(const PoissonRate& r) {
  return {{"false_alarm_runs", r.events}, {"at_risk_h", r.exposure_h}, {"per_hour", JsonNumber(r.per_hour)},
          {"garwood95", {JsonNumber(r.lower), JsonNumber(r.upper)}}};
}

}  // namespace

RateEstimate EstimateRate(long successes, long trials) {
  RateEstimate e;
  e.successes = successes;
  e.trials = trials;
  e.rate = trials > 0 ? static_cast<double>(successes) / static_cast<double>(trials) : NAN;
  e.ci = WilsonScoreInterval(successes, trials);
  return e;
}

namespace {

// The confusion matrix of one decision of each run (the final or the first). Columns: every
// injected class in the same order, then any other answer (ambiguity groups) of a run without a
// false alarm, then "false alarm" when a run false-alarmed.
template <class Decision>
ConfusionMatrix MakeConfusion(const std::vector<const RunRecord*>& ok, const std::set<std::string>& faults,
                              Decision decision) {
  auto column = [&](const RunRecord& r) {
    return IsFalseAlarm(IsolationAlarms(r)) ? std::string(kFalseAlarmColumn) : decision(r).fault;
  };
  std::set<std::string> answers;
  for (const RunRecord* r : ok) answers.insert(column(*r));
  ConfusionMatrix m;
  m.injected.assign(faults.begin(), faults.end());
  m.isolated = m.injected;
  for (const std::string& a : answers)
    if (!faults.count(a) && a != kFalseAlarmColumn) m.isolated.push_back(a);
  if (answers.count(kFalseAlarmColumn)) m.isolated.push_back(kFalseAlarmColumn);
  m.counts.assign(m.injected.size(), std::vector<long>(m.isolated.size(), 0));
  for (const RunRecord* r : ok) {
    const size_t i = static_cast<size_t>(std::find(m.injected.begin(), m.injected.end(), r->fault_type) - m.injected.begin());
    const size_t j = static_cast<size_t>(std::find(m.isolated.begin(), m.isolated.end(), column(*r)) - m.isolated.begin());
    ++m.counts[i][j];
  }
  return m;
}

TargetRow JudgeTarget(const StudyTarget& t, const std::vector<const RunRecord*>& ok) {
  TargetRow row;
  row.target = t;
  const bool isolation = IsIsolationMetric(t.metric);
  const Residual residual = isolation ? Residual::kAny : ResidualNamed(t.residual);
  const ThresholdKind kind = isolation ? ThresholdKind::kAdaptive : KindNamed(t.threshold);
  const bool magnitude_range = std::isfinite(t.magnitude_min) || std::isfinite(t.magnitude_max);
  const Tally tally = TallyOf(ok, residual, kind, [&](const RunRecord& r) {
    if (t.fault ? r.fault_type != *t.fault : IsDetectionMetric(t.metric) && !IsFaulty(r)) return false;
    if (t.mission && r.mission_kind != *t.mission) return false;
    return !magnitude_range || (r.fault_magnitude >= t.magnitude_min && r.fault_magnitude <= t.magnitude_max);
  });
  row.runs = tally.runs;
  long k = 0;
  switch (t.metric) {
    case TargetMetric::kFalseAlarm: k = tally.false_alarms; break;
    case TargetMetric::kFalseAlarmsPerHour: k = tally.false_alarms; break;
    case TargetMetric::kDetected: k = tally.detected; break;
    case TargetMetric::kWithin1s: k = tally.within_1s; break;
    case TargetMetric::kWithin5s: k = tally.within_5s; break;
    case TargetMetric::kClassIsolated: k = tally.class_right; break;
    case TargetMetric::kWheelIsolated: k = tally.wheel_right; break;
    case TargetMetric::kSideIsolated: k = tally.side_right; break;
    case TargetMetric::kClassIsolatedFirst: k = tally.first_class_right; break;
    case TargetMetric::kWheelIsolatedFirst: k = tally.first_wheel_right; break;
    case TargetMetric::kSideIsolatedFirst: k = tally.first_side_right; break;
  }
  if (t.metric == TargetMetric::kFalseAlarmsPerHour) {
    row.per_hour = FalseAlarmsPerHour(k, tally.at_risk_s);
    row.measured = row.per_hour.per_hour;
    row.judged = row.per_hour.upper;
    row.judged_on = "Garwood upper";
  } else {
    row.rate = EstimateRate(k, tally.runs);
    row.measured = row.rate.rate;
    row.judged = IsAtMostMetric(t.metric) ? row.rate.ci.upper : row.rate.ci.lower;
    row.judged_on = IsAtMostMetric(t.metric) ? "Wilson upper" : "Wilson lower";
  }
  row.met = row.runs > 0 && (IsAtMostMetric(t.metric) ? row.judged <= t.bound : row.judged >= t.bound);
  return row;
}

}  // namespace

StudyReport MakeStudyReport(const std::vector<RunRecord>& runs, const std::vector<double>& roc_scales,
                            const std::vector<StudyTarget>& targets) {
  StudyReport rep;
  std::vector<const RunRecord*> ok;
  std::set<std::string> faults, missions;
  for (const RunRecord& r : runs) {
    ++rep.total_runs;
    ++rep.runs_by_status[r.status];
    rep.wall_s_sum += r.wall_s;
    rep.simulated_s_sum += r.simulated_s;
    if (!r.ok()) continue;
    ok.push_back(&r);
    faults.insert(r.fault_type);
    missions.insert(r.mission_kind);
  }
  rep.ok_runs = static_cast<long>(ok.size());
  std::vector<std::string> mission_keys = {"all"};
  if (missions.size() > 1) mission_keys.insert(mission_keys.end(), missions.begin(), missions.end());
  auto in = [](const std::string& fault, const std::string& mission) {
    return [fault, mission](const RunRecord& r) {
      return r.fault_type == fault && (mission == "all" || r.mission_kind == mission);
    };
  };

  for (const std::string& fault : faults)
    for (const std::string& mission : mission_keys)
      for (Residual residual : kResidualOrder)
        for (ThresholdKind kind : kThresholdKinds) {
          Tally t = TallyOf(ok, residual, kind, in(fault, mission));
          if (t.runs == 0) continue;
          ReportRow row;
          row.fault_type = fault;
          row.mission = mission;
          row.residual = ToString(residual);
          row.kind = ToString(kind);
          row.runs = t.runs;
          row.false_alarm = EstimateRate(t.false_alarms, t.runs);
          row.false_alarms_per_hour = FalseAlarmsPerHour(t.false_alarms, t.at_risk_s);
          if (fault != "none") {
            row.detection = EstimateRate(t.detected, t.runs);
            row.within_1s = EstimateRate(t.within_1s, t.runs);
            row.within_5s = EstimateRate(t.within_5s, t.runs);
            row.missed = t.runs - t.false_alarms - t.detected;
            std::sort(t.delays.begin(), t.delays.end());
            row.delay_median_s = NearestRank(t.delays, 0.5);
            row.delay_p90_s = NearestRank(t.delays, 0.9);
            row.delay_max_s = t.delays.empty() ? NAN : t.delays.back();
          }
          rep.rows.push_back(row);
        }
  for (Residual residual : kResidualOrder)
    for (ThresholdKind kind : kThresholdKinds) {
      const Tally t = TallyOf(ok, residual, kind, [](const RunRecord&) { return true; });
      if (t.runs == 0) continue;
      PooledFalseAlarmRow row;
      row.residual = ToString(residual);
      row.kind = ToString(kind);
      row.runs = t.runs;
      row.false_alarm = EstimateRate(t.false_alarms, t.runs);
      row.false_alarms_per_hour = FalseAlarmsPerHour(t.false_alarms, t.at_risk_s);
      rep.pooled_false_alarms.push_back(row);
    }

  for (const std::string& fault : faults) {
    HealthRow h;
    h.fault_type = fault;
    for (const RunRecord* r : ok)
      if (r->fault_type == fault) {
        const double v = fault == "none" ? r->health_min : r->health_min_after_onset;
        if (!std::isnan(v)) h.values.push_back(v);
      }
    std::sort(h.values.begin(), h.values.end());
    h.runs = static_cast<long>(h.values.size());
    if (!h.values.empty()) {
      h.min = h.values.front();
      h.p10 = NearestRank(h.values, 0.1);
      h.median = NearestRank(h.values, 0.5);
    }
    rep.health.push_back(h);
  }

  // Isolation accuracy and the confusion matrix.
  for (const std::string& fault : faults)
    for (const std::string& mission : mission_keys) {
      const Tally t = TallyOf(ok, Residual::kAny, ThresholdKind::kAdaptive, in(fault, mission));
      if (t.runs == 0) continue;
      IsolationRow row;
      row.fault_type = fault;
      row.mission = mission;
      row.runs = t.runs;
      row.fault = EstimateRate(t.class_right, t.runs);
      row.wheel = EstimateRate(t.wheel_right, t.runs);
      row.side = EstimateRate(t.side_right, t.runs);
      row.first_fault = EstimateRate(t.first_class_right, t.runs);
      row.first_wheel = EstimateRate(t.first_wheel_right, t.runs);
      row.first_side = EstimateRate(t.first_side_right, t.runs);
      row.revised = t.revised;
      rep.isolation.push_back(row);
    }
  rep.confusion = MakeConfusion(ok, faults, [](const RunRecord& r) -> const IsolationDecision& {
    return r.isolation.Final();
  });
  rep.confusion_first = MakeConfusion(ok, faults, [](const RunRecord& r) -> const IsolationDecision& {
    return r.isolation.First();
  });

  // ROC: false-alarm reference = fault-free runs if any, else faulty runs (pre-onset alarms).
  const bool have_nominal = faults.count("none") > 0;
  for (ThresholdKind kind : kThresholdKinds)
    for (const std::string& fault : faults) {
      if (fault == "none") continue;
      RocCurve c;
      c.fault_type = fault;
      c.kind = ToString(kind);
      for (size_t j = 0; j < roc_scales.size(); ++j) {
        long fa = 0, fa_n = 0, det = 0, det_n = 0;
        for (const RunRecord* r : ok) {
          bool f = false, d = false;
          RocAt(*r, kind, j, f, d);
          const bool reference = have_nominal ? !IsFaulty(*r) : r->fault_type == fault;
          if (reference) {
            ++fa_n;
            fa += f;
          }
          if (r->fault_type == fault) {
            ++det_n;
            det += d;  // detected within the run's window, as in the detection table
          }
        }
        c.scale.push_back(roc_scales[j]);
        c.false_alarm_rate.push_back(fa_n ? double(fa) / fa_n : NAN);
        c.detection_rate.push_back(det_n ? double(det) / det_n : NAN);
      }
      rep.roc.push_back(c);
    }
  for (const StudyTarget& t : targets) rep.targets.push_back(JudgeTarget(t, ok));
  return rep;
}

RocPoint BestWithinBudget(const RocCurve& c, double false_alarm_budget) {
  RocPoint best;
  for (size_t j = 0; j < c.scale.size(); ++j)
    if (c.false_alarm_rate[j] <= false_alarm_budget &&
        (best.scale == 0 || c.detection_rate[j] > best.detection_rate))
      best = RocPoint{c.scale[j], c.false_alarm_rate[j], c.detection_rate[j]};
  return best;
}

nlohmann::json StudyReport::ToJson() const {
  nlohmann::json j;
  nlohmann::json by_status = nlohmann::json::object();
  for (const auto& [s, n] : runs_by_status) by_status[ToString(s)] = n;
  j["runs"] = {{"total", total_runs}, {"ok", ok_runs}, {"by_status", by_status},
               {"planned", planned_runs}, {"complete", !Incomplete()}};
  j["throughput"] = {{"wall_s_sum", wall_s_sum}, {"simulated_s_sum", simulated_s_sum}};
  for (const ReportRow& r : rows)
    j["detection"].push_back({{"fault_type", r.fault_type},
                              {"mission", r.mission},
                              {"residual", r.residual},
                              {"threshold", r.kind},
                              {"runs", r.runs},
                              {"false_alarm", RateJson(r.false_alarm)},
                              {"false_alarms_per_hour", PerHourJson(r.false_alarms_per_hour)},
                              {"detection", RateJson(r.detection)},
                              {"missed", r.missed},
                              {"within_1s", RateJson(r.within_1s)},
                              {"within_5s", RateJson(r.within_5s)},
                              {"delay_s", {{"median", JsonNumber(r.delay_median_s)},
                                           {"p90", JsonNumber(r.delay_p90_s)},
                                           {"max", JsonNumber(r.delay_max_s)}}}});
  for (const PooledFalseAlarmRow& r : pooled_false_alarms)
    j["false_alarms_all_runs"].push_back({{"residual", r.residual}, {"threshold", r.kind}, {"runs", r.runs},
                                          {"false_alarm", RateJson(r.false_alarm)},
                                          {"false_alarms_per_hour", PerHourJson(r.false_alarms_per_hour)}});
  for (const IsolationRow& i : isolation)
    j["isolation"].push_back({{"fault_type", i.fault_type}, {"mission", i.mission}, {"runs", i.runs},
                              {"fault", RateJson(i.fault)}, {"wheel", RateJson(i.wheel)},
                              {"side", RateJson(i.side)}, {"first_fault", RateJson(i.first_fault)},
                              {"first_wheel", RateJson(i.first_wheel)}, {"first_side", RateJson(i.first_side)},
                              {"revised", i.revised}});
  // "confusion": the final decision; "confusion_first": the first decision.
  j["confusion"] = {{"injected", confusion.injected}, {"isolated", confusion.isolated},
                    {"counts", confusion.counts}};
  j["confusion_first"] = {{"injected", confusion_first.injected}, {"isolated", confusion_first.isolated},
                          {"counts", confusion_first.counts}};
  j["targets"] = nlohmann::json::array();
  for (const TargetRow& t : targets) {
    const bool per_hour = t.target.metric == TargetMetric::kFalseAlarmsPerHour;
    nlohmann::json e = {{"target", t.target.description},
                        {"metric", ToString(t.target.metric)},
                        {"fault", t.target.fault ? nlohmann::json(*t.target.fault) : nlohmann::json()},
                        {"mission", t.target.mission ? nlohmann::json(*t.target.mission) : nlohmann::json()},
                        {IsAtMostMetric(t.target.metric) ? "at_most" : "at_least", t.target.bound},
                        {"runs", t.runs},
                        {"measured", JsonNumber(t.measured)},
                        {"judged_on", t.judged_on},
                        {"judged", JsonNumber(t.judged)},
                        {"met", t.met}};
    if (!IsIsolationMetric(t.target.metric)) {
      e["residual"] = t.target.residual;
      e["threshold"] = t.target.threshold;
    }
    if (std::isfinite(t.target.magnitude_min)) e["magnitude_at_least"] = t.target.magnitude_min;
    if (std::isfinite(t.target.magnitude_max)) e["magnitude_at_most"] = t.target.magnitude_max;
    if (per_hour) e["false_alarms_per_hour"] = PerHourJson(t.per_hour);
    else e["rate"] = RateJson(t.rate);
    j["targets"].push_back(e);
  }
  for (const HealthRow& h : health)
    j["health_min"].push_back({{"fault_type", h.fault_type}, {"runs", h.runs}, {"min", JsonNumber(h.min)},
                               {"p10", JsonNumber(h.p10)}, {"median", JsonNumber(h.median)}});
  for (const RocCurve& c : roc) {
    nlohmann::json fa = nlohmann::json::array(), dr = nlohmann::json::array();
    for (double v : c.false_alarm_rate) fa.push_back(JsonNumber(v));
    for (double v : c.detection_rate) dr.push_back(JsonNumber(v));
    j["roc"].push_back({{"fault_type", c.fault_type}, {"threshold", c.kind}, {"scale", c.scale},
                        {"false_alarm_rate", fa}, {"detection_rate", dr}});
  }
  return j;
}

std::string StudyReport::ToMarkdown() const {
  std::ostringstream os;
  if (Incomplete())
    os << "**Incomplete: " << total_runs << " of " << planned_runs << " planned runs are stored** (the study was "
       << "stopped; `--resume` runs the rest). Every rate below is over the stored runs only.\n\n";
  // Headline: one row per fault type, both missions, the monitor as a whole (adaptive).
  os << "| fault | runs | false alarm (alarm before the onset) per run | false alarms per hour of "
        "pre-onset driving | detected within 1 s | detected within 5 s | isolated (class) | "
        "isolated (wheel) | isolated (side) |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : rows) {
    if (r.mission != "all" || r.residual != "any" || r.kind != "adaptive") continue;
    const IsolationRow* iso = nullptr;
    for (const IsolationRow& i : isolation)
      if (i.fault_type == r.fault_type && i.mission == "all") iso = &i;
    const bool faulty = r.fault_type != "none";
    os << "| " << r.fault_type << " | " << r.runs << " | " << RateText(r.false_alarm) << " | "
       << PerHourText(r.false_alarms_per_hour) << " | "
       << (faulty ? RateText(r.within_1s) : "–") << " | " << (faulty ? RateText(r.within_5s) : "–") << " | "
       << (iso ? RateText(iso->fault) : "–") << " | " << (iso && faulty ? RateText(iso->wheel) : "–")
       << " | " << (iso && faulty ? RateText(iso->side) : "–") << " |\n";
  }
  for (const PooledFalseAlarmRow& p : pooled_false_alarms)
    if (p.residual == "any" && p.kind == "adaptive")
      os << "| all runs | " << p.runs << " | " << RateText(p.false_alarm) << " | "
         << PerHourText(p.false_alarms_per_hour) << " | – | – | – | – | – |\n";
  os << "\nScoring (core/monitor/detection_metrics.h, one rule everywhere): a run with an alarm before "
        "the onset (a fault-free run: any alarm) is a false alarm; it is not a detection and its "
        "isolation counts as wrong. Detected within W = no alarm before the onset and the first alarm "
        "in [onset, onset + W]. False alarms per hour = runs with a false alarm / their monitored time "
        "at risk (active driving before the onset, up to the run's first false alarm), with Garwood's "
        "exact 95 % Poisson interval; \"all runs\" pools the fault-free runs and the pre-onset parts of "
        "the faulty runs. Rates with Wilson 95 % intervals [lower, upper] (successes/trials). Wheel and "
        "side columns: for sensor faults, the class is the whole answer; a side-level answer counts for "
        "the side only.\n\n";
  if (!targets.empty()) {
    long met = 0;
    for (const TargetRow& t : targets) met += t.met;
    os << "## Targets\n\n" << met << " of " << targets.size()
       << " met. A \"≥ p\" target is met when the lower end of the rate's 95 % interval is ≥ p, a "
          "\"≤ p\" target when the upper end is ≤ p (Wilson for rates, Garwood for false alarms per "
          "hour); a target without runs is missed.\n\n"
       << "| target | runs | measured [95 % interval] | judged on | bound | verdict |\n"
       << "|---|---|---|---|---|---|\n";
    for (const TargetRow& t : targets) {
      const bool per_hour = t.target.metric == TargetMetric::kFalseAlarmsPerHour;
      os << "| " << t.target.description << " | " << t.runs << " | "
         << (per_hour ? PerHourText(t.per_hour) : RateText(t.rate)) << " | " << t.judged_on << " "
         << FormatNumber(t.judged, "%.4g") << " | " << (IsAtMostMetric(t.target.metric) ? "≤ " : "≥ ")
         << FormatNumber(t.target.bound, "%.4g") << " | "
         << (t.met ? "met" : t.runs == 0 ? "**missed** (no runs)" : "**missed**") << " |\n";
    }
    os << "\n";
  }
  os << "Runs: " << total_runs << " (";
  const char* sep = "";
  for (const auto& [s, n] : runs_by_status) {
    os << sep << ToString(s) << " " << n;
    sep = ", ";
  }
  os << "); " << ok_runs << " ran to their end and enter the statistics below.\n\n";
  os << "Per row, a faulty run is exactly one of: false alarm, detected (within its scoring window, "
        "scoring.detection.window_s), missed.\n\n"
     << "| fault | mission | residual | threshold | runs | false alarm (before the onset) [Wilson 95%] | "
        "false alarms per hour [Garwood 95%] | detected within the window [Wilson 95%] | missed | "
        "within 1 s | within 5 s | delay median / p90 / max [s] (detected runs) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : rows)
    os << "| " << r.fault_type << " | " << r.mission << " | " << r.residual << " | " << r.kind
       << " | " << r.runs << " | " << RateText(r.false_alarm) << " | " << PerHourText(r.false_alarms_per_hour)
       << " | " << RateText(r.detection) << " | " << (r.fault_type == "none" ? "–" : std::to_string(r.missed))
       << " | " << RateText(r.within_1s) << " | " << RateText(r.within_5s) << " | "
       << FormatNumber(r.delay_median_s, "%.3g") << " / " << FormatNumber(r.delay_p90_s, "%.3g") << " / " << FormatNumber(r.delay_max_s, "%.3g") << " |\n";
  os << "\nFalse alarms over all runs (fault-free runs and the pre-onset parts of faulty runs):\n\n"
     << "| residual | threshold | runs | false alarm per run [Wilson 95%] | false alarms per hour [Garwood 95%] |\n"
     << "|---|---|---|---|---|\n";
  for (const PooledFalseAlarmRow& p : pooled_false_alarms)
    os << "| " << p.residual << " | " << p.kind << " | " << p.runs << " | " << RateText(p.false_alarm) << " | "
       << PerHourText(p.false_alarms_per_hour) << " |\n";
  os << "\nFault isolation (signature table, core/monitor/fault_isolation.h; a run that false-alarmed "
        "counts as wrong). Final = the decision after its revisions by later evidence (what the targets' "
        "*_isolated metrics score); first = the decision at the end of the window after the first alarm "
        "(*_isolated_first); revised = runs whose first decision was replaced:\n\n"
     << "| fault | mission | runs | class right (final) | wheel right (final) | side right (final) | "
        "class right (first) | wheel right (first) | side right (first) | revised |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const IsolationRow& i : isolation)
    os << "| " << i.fault_type << " | " << i.mission << " | " << i.runs << " | " << RateText(i.fault)
       << " | " << RateText(i.wheel) << " | " << RateText(i.side) << " | " << RateText(i.first_fault) << " | "
       << RateText(i.first_wheel) << " | " << RateText(i.first_side) << " | " << i.revised << " |\n";
  auto matrix = [&](const ConfusionMatrix& m, const char* which) {
    os << "\nConfusion matrix of the " << which << " decision (rows: injected fault; columns: isolated answer; "
          "counts, both missions; column \"" << kFalseAlarmColumn
       << "\": runs with an alarm before the onset, whatever their answer):\n\n| injected \\ isolated |";
    for (const std::string& c : m.isolated) os << " " << c << " |";
    os << "\n|---|";
    for (size_t j = 0; j < m.isolated.size(); ++j) os << "---|";
    os << "\n";
    for (size_t i = 0; i < m.injected.size(); ++i) {
      os << "| " << m.injected[i] << " |";
      for (long n : m.counts[i]) os << " " << n << " |";
      os << "\n";
    }
  };
  matrix(confusion, "final");
  matrix(confusion_first, "first");
  if (!roc.empty()) {
    // The ROC read at a false-alarm budget: the best detection rate over the swept scales whose
    // false-alarm rate is within it (the scale that gives it in brackets).
    os << "\nROC at a false-alarm budget (best detection rate over the swept threshold scales with a "
          "false-alarm rate within the budget; the scale in brackets):\n\n"
       << "| fault | adaptive, FA ≤ 1 % | static, FA ≤ 1 % | adaptive, FA ≤ 5 % | static, FA ≤ 5 % |\n"
       << "|---|---|---|---|---|\n";
    std::map<std::string, std::map<std::string, const RocCurve*>> by_fault;
    for (const RocCurve& c : roc) by_fault[c.fault_type][c.kind] = &c;
    for (const auto& [fault, kinds] : by_fault) {
      os << "| " << fault << " |";
      for (double budget : {0.01, 0.05})
        for (const char* kind : {"adaptive", "static"}) {
          const auto it = kinds.find(kind);
          const RocPoint p = it == kinds.end() ? RocPoint{} : BestWithinBudget(*it->second, budget);
          os << " " << (p.scale > 0 ? FormatNumber(p.detection_rate, "%.3f") + " (" + FormatNumber(p.scale, "%.3g") + ")" : "–")
             << " |";
        }
      os << "\n";
    }
  }
  os << "\nMinimum health per run (after onset for faulty runs):\n\n"
     << "| fault | runs | min | p10 | median |\n|---|---|---|---|---|\n";
  for (const HealthRow& h : health)
    os << "| " << h.fault_type << " | " << h.runs << " | " << FormatNumber(h.min, "%.3g") << " | " << FormatNumber(h.p10, "%.3g")
       << " | " << FormatNumber(h.median, "%.3g") << " |\n";
  return os.str();
}

std::string StudyReport::ToCsv() const {
  std::ostringstream os;
  os << "fault_type,mission,residual,threshold,runs,false_alarm_runs,false_alarm_rate,false_alarm_lo,"
        "false_alarm_hi,at_risk_h,false_alarms_per_hour,false_alarms_per_hour_lo,false_alarms_per_hour_hi,"
        "detected_runs,detection_rate,detection_lo,detection_hi,missed,within_1s_rate,within_1s_lo,"
        "within_1s_hi,within_5s_rate,within_5s_lo,within_5s_hi,delay_median_s,delay_p90_s,delay_max_s\n";
  auto n = [](double v) { return std::isnan(v) ? std::string() : FormatNumber(v, "%.9g"); };
  auto rate = [&](const RateEstimate& e) {
    return e.trials == 0 ? std::string(",,") : n(e.rate) + "," + n(e.ci.lower) + "," + n(e.ci.upper);
  };
  for (const ReportRow& r : rows) {
    const bool faulty = r.detection.trials > 0;
    const PoissonRate& h = r.false_alarms_per_hour;
    os << r.fault_type << "," << r.mission << "," << r.residual << "," << r.kind << "," << r.runs << ","
       << r.false_alarm.successes << "," << rate(r.false_alarm) << "," << n(h.exposure_h) << ","
       << n(h.per_hour) << "," << n(h.lower) << "," << n(h.upper) << ","
       << (faulty ? std::to_string(r.detection.successes) : "") << "," << rate(r.detection) << ","
       << (faulty ? std::to_string(r.missed) : "") << "," << rate(r.within_1s) << "," << rate(r.within_5s)
       << "," << n(r.delay_median_s) << "," << n(r.delay_p90_s) << "," << n(r.delay_max_s) << "\n";
  }
  return os.str();
}

void WriteStudyReport(const StudyReport& report, const Provenance& provenance, const std::string& dir,
                      const std::string& title) {
  nlohmann::json js = report.ToJson();
  js["provenance"] = provenance.ToJson();
  WriteJsonAtomically(dir + "/summary.json", js);
  WriteFileAtomically(dir + "/summary.md",
                      "# " + title + "\n\n" + report.ToMarkdown() + "\n" + provenance.ToMarkdown());
  WriteFileAtomically(dir + "/summary.csv", report.ToCsv());
  if (report.ok_runs == 0) return;
  const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  auto render = [&](const plot::Figure& f, const std::string& stem) {
    const plot::RenderReport rr = plot::RenderFigure(f, dir + "/" + stem);
    if (!rr.ok) std::fprintf(stderr, "montecarlo: %s not rendered: %s\n", stem.c_str(), rr.message.c_str());
  };
  // Confusion matrices (confusion: the final decision; confusion_first: the first): the share
  // of each injected fault's runs per isolated answer, as a heat map with the counts printed in
  // the cells.
  for (const auto& [m, which, stem] : {std::tuple{&report.confusion, "final", "confusion"},
                                       std::tuple{&report.confusion_first, "first", "confusion_first"}}) {
    if (m->injected.empty()) continue;
    plot::Panel p;
    p.title = std::string("fault isolation, ") + which +
              " decision: injected (rows) vs isolated (columns), share of the row's runs";
    p.key = plot::KeyPlacement::kNone;
    plot::Raster& ra = p.raster;
    ra.palette = plot::Raster::Palette::kHeat;
    ra.nx = static_cast<int>(m->isolated.size());
    ra.ny = static_cast<int>(m->injected.size());
    ra.value_min = 0;
    ra.value_max = 1;
    ra.label = "share of runs";
    for (size_t i = 0; i < m->injected.size(); ++i) {
      long row = 0;
      for (long n : m->counts[i]) row += n;
      for (size_t j = 0; j < m->isolated.size(); ++j) {
        ra.values.push_back(row ? double(m->counts[i][j]) / row : NAN);
        ra.cell_labels.push_back(std::to_string(m->counts[i][j]));
      }
    }
    // Cells centred on the integer ticks: the axes span half a cell beyond the first and last.
    p.x_min = -0.5;
    p.x_max = static_cast<double>(m->isolated.size()) - 0.5;
    p.y_min = -0.5;
    p.y_max = static_cast<double>(m->injected.size()) - 0.5;
    for (size_t j = 0; j < m->isolated.size(); ++j) p.x_tick_labels.push_back({double(j), m->isolated[j]});
    for (size_t i = 0; i < m->injected.size(); ++i) p.y_tick_labels.push_back({double(i), m->injected[i]});
    plot::Figure f;
    f.title = title;
    f.panels.push_back(p);
    f.panel_width_px = 1100;
    f.panel_height_px = 560;
    render(f, stem);
  }
  // ROC: one panel per fault type, adaptive vs static, each with its default operating point
  // (threshold scale factor 1, the thresholds as configured) marked.
  if (!report.roc.empty()) {
    plot::Figure fig;
    fig.title = title + ": ROC (threshold scale factor swept; residual = either)";
    fig.columns = 3;
    std::map<std::string, plot::Panel> panels;
    for (const RocCurve& c : report.roc) {
      plot::Panel& p = panels[c.fault_type];
      p.title = c.fault_type;
      p.x_label = "false-alarm rate";
      p.y_label = "detection rate";
      // A little beyond [0, 1] so that points on the bounds (rates 0 and 1) show whole.
      p.x_min = p.y_min = -0.02;
      p.x_max = p.y_max = 1.02;
      const bool adaptive = c.kind == "adaptive";
      plot::Series s;
      s.label = c.kind + " (scale swept)";
      s.x = c.false_alarm_rate;
      s.y = c.detection_rate;
      s.color = adaptive ? palette[1] : palette[0];
      s.dashed = !adaptive;
      p.series.push_back(s);
      const auto one = std::find_if(c.scale.begin(), c.scale.end(),
                                    [](double v) { return std::abs(v - 1.0) < 1e-12; });
      if (one == c.scale.end()) {
        p.notes.push_back(c.kind + ": scale 1 not among roc_scales");
        continue;
      }
      const size_t j = static_cast<size_t>(one - c.scale.begin());
      plot::Series op;
      op.label = c.kind + " at scale 1 (default)";
      op.x = {c.false_alarm_rate[j]};
      op.y = {c.detection_rate[j]};
      op.color = s.color;
      op.line = false;
      op.point_type = adaptive ? 7 : 5;  // filled circle / filled square
      op.point_size = 2.0;
      p.series.push_back(op);
    }
    for (auto& [k, p] : panels) fig.panels.push_back(p);
    render(fig, "roc");
  }
  // Minimum-health empirical CDFs.
  {
    plot::Figure fig;
    fig.title = title + ": minimum health per run";
    plot::Panel p;
    p.title = "empirical CDF (after onset for faulty runs)";
    p.x_label = "minimum H";
    p.y_label = "fraction of runs";
    p.y_min = 0.0;
    p.y_max = 1.0;
    int i = 0;
    for (const HealthRow& h : report.health) {
      plot::Series s;
      s.label = h.fault_type + " (" + std::to_string(h.runs) + " runs)";
      s.color = palette[i++ % 6];
      s.points = false;
      s.steps = true;
      if (!h.values.empty()) {  // the staircase starts at 0
        s.x.push_back(h.values.front());
        s.y.push_back(0.0);
      }
      for (size_t j = 0; j < h.values.size(); ++j) {
        s.x.push_back(h.values[j]);
        s.y.push_back(double(j + 1) / double(h.values.size()));
      }
      if (!s.x.empty()) p.series.push_back(s);
    }
    if (!p.series.empty()) {
      fig.panels.push_back(p);
      render(fig, "health");
    }
  }
  // Detection delay (residual "any", all missions): median and p90 per fault type (a category
  // on the x axis) and threshold kind (side by side). Without any detected faulty run the
  // figure says why in its title.
  {
    std::vector<std::string> fault_types;
    for (const ReportRow& r : report.rows)
      if (r.residual == "any" && r.mission == "all" && r.fault_type != "none" &&
          std::find(fault_types.begin(), fault_types.end(), r.fault_type) == fault_types.end())
        fault_types.push_back(r.fault_type);
    plot::Figure fig;
    plot::Panel p;
    p.title = "median (filled) and p90 (open) over the detected runs";
    p.x_label = "fault type";
    p.y_label = "detection delay [s]";
    p.x_min = -0.5;
    p.x_max = std::max<double>(0.5, static_cast<double>(fault_types.size()) - 0.5);
    for (size_t i = 0; i < fault_types.size(); ++i) p.x_tick_labels.push_back({double(i), fault_types[i]});
    bool missing = false;
    for (ThresholdKind kind : kThresholdKinds)
      for (int q = 0; q < 2; ++q) {
        const bool adaptive = kind == ThresholdKind::kAdaptive;
        plot::Series s;
        s.label = std::string(ToString(kind)) + (q ? " p90" : " median");
        s.color = adaptive ? palette[1] : palette[0];
        s.line = false;
        s.point_size = q ? 2.4 : 1.4;  // an open p90 ring stays visible around an equal median
        s.point_type = adaptive ? (q ? 6 : 7) : (q ? 4 : 5);  // circles / squares, open = p90
        for (const ReportRow& r : report.rows)
          if (r.residual == "any" && r.mission == "all" && r.kind == ToString(kind) && r.fault_type != "none") {
            const double x = double(std::find(fault_types.begin(), fault_types.end(), r.fault_type) -
                                    fault_types.begin());
            const double y = q ? r.delay_p90_s : r.delay_median_s;
            missing = missing || std::isnan(y);
            s.x.push_back(x + (adaptive ? -0.12 : 0.12));
            s.y.push_back(y);
          }
        p.series.push_back(s);
      }
    if (missing) p.notes.push_back("no point: no run of that fault type detected");
    fig.title = title + ": detection delay (either residual, all missions)";
    bool any_delay = false;
    double max_delay = 0.0;
    for (const plot::Series& s : p.series)
      for (double y : s.y)
        if (std::isfinite(y)) {
          any_delay = true;
          max_delay = std::max(max_delay, y);
        }
    p.y_min = -0.04 * std::max(max_delay, 1.0);  // delays of 0 s show whole above the axis
    if (fault_types.empty())
      fig.title += " - no data: the study has no faulty runs";
    else if (!any_delay)
      fig.title += " - no data: no faulty run was detected within its detection window";
    fig.panels.push_back(p);
    render(fig, "delay");
  }
}

}  // namespace roverhm
