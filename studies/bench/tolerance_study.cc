#include "studies/bench/tolerance_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "core/guidance/angles.h"
#include "core/sim/signals.h"
#include "mission/mission_runner.h"
#include "studies/montecarlo/study_runner.h"
#include "studies/montecarlo/study_spec.h"

namespace roverhm {

namespace {

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

std::string Number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

// The per-group variation of the fault's parameters (onset always).
std::string FaultVary(FaultType f, const ToleranceStudyOptions& o) {
  // Item keys are quoted: '[' and ']' are flow indicators inside a YAML {...}.
  const std::string wheels =
      "'faults[0].wheel': {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}, ";
  std::string v = "{'faults[0].onset_s': {uniform: [" + Number(o.onset_min_s) + ", " + Number(o.onset_max_s) + "]}";
  switch (f) {
    case FaultType::kNone: return "{}";
    case FaultType::kGyroOffset: return v + ", 'faults[0].magnitude_deg': {uniform: [5, 15]}}";
    case FaultType::kGyroDrift: return v + ", 'faults[0].magnitude_deg': {uniform: [0.2, 1.0]}}";
    case FaultType::kMotorFailure: return v + ", " + wheels.substr(0, wheels.size() - 2) + "}";
    case FaultType::kMotorDegradation: return v + ", " + wheels + "'faults[0].magnitude': {uniform: [0.5, 0.9]}}";
    case FaultType::kFriction: return v + ", " + wheels + "'faults[0].magnitude': {uniform: [0.5, 2.0]}}";
  }
  return v + "}";
}

// The ensemble as a Monte Carlo study: one group per (mission, fault), the per-run variation
// of studies/montecarlo/paper.yaml (terrain, start pose, soil, observer model error).
StudySpec MakeToleranceStudySpec(const ToleranceStudyOptions& o) {
  std::string y = "seed: " + std::to_string(o.seed) +
                  "\n"
                  "vary:\n"
                  "  terrain.synthetic.seed: {uniform_int: [1, 4]}\n"
                  "  mission.start.x_m: {uniform: [-1, 1]}\n"
                  "  mission.start.y_m: {uniform: [-1, 1]}\n"
                  "  mission.start.heading_deg: {normal: [0, 5]}\n"
                  "  rover.peak_friction_coefficient: {uniform: [0.5, 0.7]}\n"
                  "  observer.mismatch.mass_scale: {truncated_normal: [1, 0.02, 0.95, 1.05]}\n"
                  "  observer.mismatch.motor_resistance_scale: {truncated_normal: [1, 0.03, 0.9, 1.1]}\n"
                  "  observer.mismatch.motor_torque_scale: {truncated_normal: [1, 0.02, 0.95, 1.05]}\n"
                  "  observer.mismatch.friction_scale: {truncated_normal: [1, 0.1, 0.7, 1.3]}\n"
                  "groups:\n";
  for (MissionKind m : o.missions)
    for (FaultType f : o.faults) {
      const std::string faults =
          f == FaultType::kNone ? "" : std::string(", faults: [{type: ") + ToString(f) + "}]";
      y += std::string("  - {name: ") + ToString(f) + "-" + ToString(m) +
           ", runs: " + std::to_string(o.runs_per_group) + ", config: {mission: {kind: " +
           ToString(m) + "}" + faults + "}, vary: " + FaultVary(f, o) + "}\n";
    }
  return ParseStudySpec(y, "bench --tolerance", ".");
}

// What one run at one tolerance leaves for the comparison.
struct Trace {
  RunStatus status = RunStatus::kError;
  std::vector<std::string> columns;  // alarm columns present
  std::vector<long> first_alarm;     // per column
  std::vector<double> t, R_psi, R_V, H;
  long steps = 0, nonlinear_conv_failures = 0, error_test_failures = 0, continuations = 0;
  double wall_s = 0.0, simulated_s = 0.0;
};

Trace SimulateTrace(RunConfig c, const RestartOptions& restart, double rtol, double atol_scale,
                    const TerrainProvider& terrain) {
  c.restart = restart;
  c.integrator.rtol = rtol;
  if (atol_scale > 0) c.atol_scale = atol_scale;
  Trace t;
  try {
    c.Validate();
    RunOptions ro;
    if (terrain) ro.terrain = terrain(c);
    RunResult r = RunMission(c, ro);
    t.status = r.status;
    t.steps = r.report.stats.steps;
    t.nonlinear_conv_failures = r.report.stats.nonlinear_conv_failures;
    t.error_test_failures = r.report.stats.error_test_failures;
    t.continuations = r.report.stats.continuations;
    t.wall_s = r.report.wall_s;
    t.simulated_s = r.report.t_end_s;
    if (r.monitored) {
      t.columns = AlarmColumns(r.series);
      t.first_alarm = FirstAlarmSamples(r.series, t.columns);
      t.t = r.series.Column(Signal::kTime);
      t.R_psi = r.series.Column(Signal::kHeadingResidual);
      t.R_V = r.series.Column(Signal::kVelocityResidual);
      t.H = r.series.Column(Signal::kHealth);
    }
  } catch (const std::invalid_argument&) {
    t.status = RunStatus::kInvalidConfiguration;
  } catch (const std::exception&) {
    t.status = RunStatus::kError;
  }
  return t;
}

// max_k |a_k − b_k| over the common samples; a NaN against a number is infinite.
double MaxError(const std::vector<double>& a, const std::vector<double>& b, bool angle) {
  double e = 0.0;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    if (std::isnan(a[k]) || std::isnan(b[k])) {
      if (std::isnan(a[k]) != std::isnan(b[k])) return std::numeric_limits<double>::infinity();
      continue;
    }
    const double d = angle ? WrapAngle(a[k] - b[k]) : a[k] - b[k];
    e = std::max(e, std::abs(d));
  }
  return e;
}

// One run compared at one candidate tolerance.
struct ColumnComparison {
  std::string name;
  bool same = false;
  long reference_sample = -1, candidate_sample = -1;
  double reference_time_s = NAN, candidate_time_s = NAN;
};

double TimeOf(const Trace& tr, long k) {
  return k >= 0 && static_cast<size_t>(k) < tr.t.size() ? tr.t[static_cast<size_t>(k)] : NAN;
}

struct Comparison {
  bool status_differs = false;
  std::vector<ColumnComparison> same_column;
  double e_psi = 0, e_V = 0, e_H = 0;
  long steps = 0, nonlinear_conv_failures = 0, error_test_failures = 0, continuations = 0;
  double wall_s = 0;
};

Comparison Compare(const Trace& ref, const Trace& c) {
  Comparison out;
  out.status_differs = ref.status != c.status;
  for (size_t i = 0; i < ref.columns.size(); ++i) {
    const auto it = std::find(c.columns.begin(), c.columns.end(), ref.columns[i]);
    const long k = it != c.columns.end() ? c.first_alarm[static_cast<size_t>(it - c.columns.begin())] : -1;
    out.same_column.push_back({ref.columns[i], it != c.columns.end() && k == ref.first_alarm[i],
                               ref.first_alarm[i], k, TimeOf(ref, ref.first_alarm[i]), TimeOf(c, k)});
  }
  for (size_t i = 0; i < c.columns.size(); ++i)  // a column the reference lacks never agrees
    if (std::find(ref.columns.begin(), ref.columns.end(), c.columns[i]) == ref.columns.end())
      out.same_column.push_back({c.columns[i], false, -1, c.first_alarm[i], NAN, TimeOf(c, c.first_alarm[i])});
  out.e_psi = MaxError(ref.R_psi, c.R_psi, /*angle=*/true);
  out.e_V = MaxError(ref.R_V, c.R_V, false);
  out.e_H = MaxError(ref.H, c.H, false);
  if (ref.H.size() != c.H.size()) {  // one stopped early: its missing samples are not compared,
    out.status_differs = true;       // but the run cannot count as identical
  }
  out.steps = c.steps;
  out.nonlinear_conv_failures = c.nonlinear_conv_failures;
  out.error_test_failures = c.error_test_failures;
  out.continuations = c.continuations;
  out.wall_s = c.wall_s;
  return out;
}

struct RunOutcome {
  std::string group;
  RunStatus reference_status = RunStatus::kError;
  long reference_steps = 0;
  double reference_wall_s = 0;
  std::vector<std::string> reference_columns;
  std::vector<Comparison> candidates;  // per options.restarts, then options.rtols
};

}  // namespace

RestartOptions ParseRestartCandidate(const std::string& text) {
  const size_t colon = text.find(':');
  RestartOptions r;
  r.policy = ParseRestartPolicy(text.substr(0, colon), "bench --tolerance --restarts");
  if (colon != std::string::npos) {
    const std::string bound = text.substr(colon + 1);
    size_t used = 0;
    double b = NAN;
    try {
      b = std::stod(bound, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (r.policy != RestartPolicy::kOnJump || used == 0 || used != bound.size())
      throw std::invalid_argument("bench --tolerance --restarts: '" + text +
                                  "' (allowed: every-sample, on-jump, on-jump:BOUND)");
    r.jump_bound = b;
  }
  r.Validate();
  return r;
}

std::string RestartCandidateText(const RestartOptions& r) {
  if (r.policy == RestartPolicy::kEverySample) return ToString(r.policy);
  return std::string(ToString(r.policy)) + ":" + Number(r.jump_bound);
}

std::vector<ToleranceRow> ToleranceStudyReport::RowsOf(size_t i) const {
  const size_t n = options.rtols.size();
  return std::vector<ToleranceRow>(rows.begin() + static_cast<long>(i * n),
                                   rows.begin() + static_cast<long>((i + 1) * n));
}

bool ToleranceStudyReport::Recommended(const ToleranceRow& row) const {
  for (size_t i = 0; i < options.restarts.size() && i < recommended_rtol.size(); ++i) {
    const RestartOptions& r = options.restarts[i];
    if (r.policy == row.restart.policy && r.jump_bound == row.restart.jump_bound)
      return recommended_rtol[i] && *recommended_rtol[i] == row.rtol;
  }
  return false;
}

void ToleranceStudyOptions::Validate() const {
  auto fail = [](const std::string& m) { throw std::invalid_argument("bench --tolerance: " + m); };
  if (rtols.empty()) fail("rtols is empty (give at least one candidate)");
  if (restarts.empty()) fail("restarts is empty (give at least one restart policy)");
  for (const RestartOptions& r : restarts) r.Validate();
  for (double r : rtols)
    if (!(r > 0 && r < 1)) fail("rtols: " + Number(r) + " is not in (0, 1)");
  if (!(reference_rtol > 0 && reference_rtol < 1)) fail("reference_rtol = " + Number(reference_rtol) + " is not in (0, 1)");
  if (!(reference_atol_scale >= 0 && reference_atol_scale <= 1))
    fail("reference_atol_scale = " + Number(reference_atol_scale) + " is not in [0, 1]");
  if (missions.empty() || faults.empty()) fail("missions and faults must not be empty");
  if (runs_per_group < 1) fail("runs_per_group = " + std::to_string(runs_per_group) + " (must be >= 1)");
  if (!(onset_min_s >= 0 && onset_min_s < onset_max_s))
    fail("onsets [" + Number(onset_min_s) + ", " + Number(onset_max_s) + "] s: need 0 <= min < max");
  if (!(duration_s > onset_max_s))
    fail("duration " + Number(duration_s) + " s must exceed the latest onset " + Number(onset_max_s) + " s");
  if (threads < 1) fail("threads = " + std::to_string(threads) + " (must be >= 1)");
}

std::optional<double> RecommendRtol(const std::vector<ToleranceRow>& rows, const ToleranceRule& rule) {
  std::optional<double> best;
  for (const ToleranceRow& r : rows) {
    const bool passes = r.runs > 0 && r.IdenticalShare() >= rule.min_identical_share &&
                        r.max_error_H <= rule.max_health_error;  // false for NaN
    if (passes && (!best || r.rtol > *best)) best = r.rtol;
  }
  return best;
}

std::vector<std::string> AlarmColumns(const TimeSeries& series) {
  std::vector<std::string> names;
  for (const SignalColumn& col : SignalColumns(/*observer=*/true, /*monitor=*/true)) {
    const SignalSpec& spec = Spec(col.signal);
    if (spec.block != SignalBlock::kMonitor) continue;
    if (!StartsWith(spec.name, "alarm_") && !StartsWith(spec.name, "static_alarm_")) continue;
    if (series.Find(col.name) >= 0) names.push_back(col.name);
  }
  std::sort(names.begin(), names.end(),
            [&](const std::string& a, const std::string& b) { return series.Find(a) < series.Find(b); });
  return names;
}

std::vector<long> FirstAlarmSamples(const TimeSeries& series, const std::vector<std::string>& columns) {
  std::vector<long> first(columns.size(), -1);
  const int active = series.Find(Signal::kMonitorActive);
  for (size_t i = 0; i < columns.size(); ++i) {
    const int c = series.Find(columns[i]);
    if (c < 0 || active < 0) continue;
    for (long k = 0; k < series.RowCount(); ++k)
      if (series.At(k, active) > 0.5 && series.At(k, c) > 0.5) {
        first[i] = k;
        break;
      }
  }
  return first;
}

ToleranceStudyReport RunToleranceStudy(const ToleranceStudyOptions& options) {
  options.Validate();
  const StudySpec spec = MakeToleranceStudySpec(options);
  const std::vector<uint64_t> indices = spec.RunIndices();
  std::map<uint64_t, size_t> slot;
  for (size_t i = 0; i < indices.size(); ++i) slot[indices[i]] = i;
  std::vector<RunOutcome> outcomes(indices.size());

  StudyExecutionOptions eo;
  eo.threads = options.threads;
  eo.progress = options.progress;
  eo.label = "bench --tolerance";
  const auto start = std::chrono::steady_clock::now();
  ForEachRun(
      indices,
      [&](uint64_t index, const TerrainProvider& terrain) {
        StudyRun run = MakeStudyRun(spec, index);
        run.config.mission.duration_s = options.duration_s;
        RunOutcome& out = outcomes[slot.at(index)];  // one slot per worker call: no sharing
        out.group = run.group;
        const Trace ref = SimulateTrace(run.config, RestartOptions{}, options.reference_rtol,
                                   options.reference_atol_scale, terrain);
        out.reference_status = ref.status;
        out.reference_steps = ref.steps;
        out.reference_wall_s = ref.wall_s;
        out.reference_columns = ref.columns;
        double simulated = ref.simulated_s;
        for (const RestartOptions& restart : options.restarts)
          for (double rtol : options.rtols) {
            const Trace c = SimulateTrace(run.config, restart, rtol, 0.0, terrain);
            simulated += c.simulated_s;
            out.candidates.push_back(Compare(ref, c));
          }
        RunRecord rec;
        rec.run_index = index;
        rec.status = ref.status;
        rec.simulated_s = simulated;
        return rec;
      },
      eo);

  ToleranceStudyReport report;
  report.options = options;
  report.runs = static_cast<long>(indices.size());
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const RunOutcome& o : outcomes) {
    for (const std::string& c : o.reference_columns)
      if (std::find(report.alarm_columns.begin(), report.alarm_columns.end(), c) == report.alarm_columns.end())
        report.alarm_columns.push_back(c);
    if (!RanToEnd(o.reference_status)) ++report.reference_not_to_end;
    report.reference_steps += static_cast<double>(o.reference_steps);
    report.reference_wall_s += o.reference_wall_s;
  }
  const size_t n_rtols = options.rtols.size();
  for (size_t j = 0; j < options.restarts.size() * n_rtols; ++j) {
    ToleranceRow row;
    row.restart = options.restarts[j / n_rtols];
    row.rtol = options.rtols[j % n_rtols];
    row.identical_per_column.assign(report.alarm_columns.size(), 0);
    for (size_t i = 0; i < outcomes.size(); ++i) {
      const RunOutcome& o = outcomes[i];
      const Comparison& c = o.candidates[j];
      ++row.runs;
      bool all_same = !c.status_differs;
      if (c.status_differs)
        report.mismatches.push_back({row.restart, row.rtol, indices[i], o.group, "status", -1, -1, NAN, NAN});
      for (const ColumnComparison& cc : c.same_column) {
        all_same = all_same && cc.same;
        const auto it = std::find(report.alarm_columns.begin(), report.alarm_columns.end(), cc.name);
        if (cc.same && it != report.alarm_columns.end())
          ++row.identical_per_column[static_cast<size_t>(it - report.alarm_columns.begin())];
        if (!cc.same)
          report.mismatches.push_back({row.restart, row.rtol, indices[i], o.group, cc.name,
                                       cc.reference_sample, cc.candidate_sample, cc.reference_time_s,
                                       cc.candidate_time_s});
      }
      if (all_same) ++row.identical;
      if (c.status_differs) ++row.status_differs;
      row.max_error_R_psi_rad = std::max(row.max_error_R_psi_rad, c.e_psi);
      row.max_error_R_V_m_s = std::max(row.max_error_R_V_m_s, c.e_V);
      row.max_error_H = std::max(row.max_error_H, c.e_H);
      row.steps += c.steps;
      row.nonlinear_conv_failures += c.nonlinear_conv_failures;
      row.error_test_failures += c.error_test_failures;
      row.continuations += c.continuations;
      row.wall_s += c.wall_s;
    }
    report.rows.push_back(row);
  }
  for (size_t i = 0; i < options.restarts.size(); ++i)
    report.recommended_rtol.push_back(RecommendRtol(report.RowsOf(i), report.rule));
  return report;
}

namespace {

std::string RuleText(const ToleranceRule& r) {
  char b[160];
  std::snprintf(b, sizeof b, "the loosest rtol with >= %.1f %% identical first alarms and H error <= %.0e",
                100 * r.min_identical_share, r.max_health_error);
  return b;
}

std::string RecommendationText(const ToleranceStudyReport& rep) {
  std::string s;
  for (size_t i = 0; i < rep.options.restarts.size(); ++i) {
    s += (i ? "; " : "") + RestartCandidateText(rep.options.restarts[i]) + ": ";
    if (!rep.recommended_rtol[i]) {
      s += "no candidate meets the rule";
      continue;
    }
    char b[64];
    std::snprintf(b, sizeof b, "recommended rtol %.0e", *rep.recommended_rtol[i]);
    s += b;
  }
  return s;
}

std::string Setup(const ToleranceStudyReport& rep) {
  const ToleranceStudyOptions& o = rep.options;
  char b[512];
  std::snprintf(b, sizeof b,
                "%ld runs (%zu missions x %zu fault types x %ld), %.0f s missions, onsets uniform "
                "[%.0f, %.0f] s, study seed %llu; reference rtol %.0e%s, restarting at every "
                "sample; every candidate with the default atol scale",
                rep.runs, o.missions.size(), o.faults.size(), o.runs_per_group, o.duration_s,
                o.onset_min_s, o.onset_max_s, static_cast<unsigned long long>(o.seed), o.reference_rtol,
                o.reference_atol_scale > 0 ? (", atol scale " + Number(o.reference_atol_scale)).c_str()
                                           : " (same atol scale)");
  return b;
}

std::string Cost(const ToleranceStudyReport& rep) {
  double integration_s = rep.reference_wall_s;
  for (const ToleranceRow& r : rep.rows) integration_s += r.wall_s;
  char b[320];
  std::snprintf(b, sizeof b, "cost: %.0f s wall on %d thread(s) for %ld missions at %zu settings; "
                "integration %.0f thread-seconds in all (reference runs %.0f s, %.0f steps per run)",
                rep.wall_s, rep.options.threads, rep.runs, rep.rows.size() + 1, integration_s,
                rep.reference_wall_s, rep.runs > 0 ? rep.reference_steps / static_cast<double>(rep.runs) : 0.0);
  return b;
}

// One line per mismatch (the first 20): which run, which column, which samples.
std::string MismatchText(const ToleranceStudyReport& rep, const char* bullet) {
  std::string s;
  size_t shown = 0;
  for (const ToleranceMismatch& m : rep.mismatches) {
    if (++shown > 20) break;
    char b[256];
    const std::string who = RestartCandidateText(m.restart);
    if (m.column == "status")
      std::snprintf(b, sizeof b, "%s%s, rtol %.0e: run %llu (%s) ended differently from the reference\n",
                    bullet, who.c_str(), m.rtol, static_cast<unsigned long long>(m.run_index),
                    m.group.c_str());
    else
      std::snprintf(b, sizeof b, "%s%s, rtol %.0e: run %llu (%s) %s first alarm at sample %ld (%.2f s), reference %ld (%.2f s)\n",
                    bullet, who.c_str(), m.rtol, static_cast<unsigned long long>(m.run_index),
                    m.group.c_str(), m.column.c_str(), m.candidate_sample, m.candidate_time_s,
                    m.reference_sample, m.reference_time_s);
    s += b;
  }
  if (rep.mismatches.size() > 20) s += std::string(bullet) + "... " + std::to_string(rep.mismatches.size() - 20) + " more\n";
  return s;
}

}  // namespace

std::string ToleranceTable(const ToleranceStudyReport& rep) {
  std::string s = Setup(rep) + "\nalarm columns: ";
  for (size_t i = 0; i < rep.alarm_columns.size(); ++i) s += (i ? ", " : "") + rep.alarm_columns[i];
  s += "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %8s %6s %9s %9s %7s %11s %11s %10s %10s %9s %9s %8s\n",
                "restart", "rtol", "runs", "identical", "share %", "status", "R_psi err", "R_V err",
                "H err", "steps/run", "ncf/run", "cont/run", "wall s");
  s += line;
  for (const ToleranceRow& r : rep.rows) {
    const double runs = r.runs ? static_cast<double>(r.runs) : 1.0;
    std::snprintf(line, sizeof line,
                  "%-14s %8.0e %6ld %9ld %9.2f %7ld %11.2e %11.2e %10.2e %10.0f %9.2f %9.0f %8.1f%s\n",
                  RestartCandidateText(r.restart).c_str(), r.rtol, r.runs, r.identical,
                  100 * r.IdenticalShare(), r.status_differs, r.max_error_R_psi_rad, r.max_error_R_V_m_s,
                  r.max_error_H, static_cast<double>(r.steps) / runs,
                  static_cast<double>(r.nonlinear_conv_failures) / runs,
                  static_cast<double>(r.continuations) / runs, r.wall_s,
                  rep.Recommended(r) ? "  <- recommended" : "");
    s += line;
  }
  s += MismatchText(rep, "");
  s += "rule: " + RuleText(rep.rule) + ": " + RecommendationText(rep) + "\n" + Cost(rep) + "\n";
  if (rep.reference_not_to_end > 0)
    s += std::to_string(rep.reference_not_to_end) +
         " reference run(s) stopped early (tip-over, left terrain, solver failure); compared over "
         "the samples they recorded\n";
  return s;
}

std::string ToleranceCsv(const ToleranceStudyReport& rep) {
  std::string s = "restart,rtol,reference_rtol,runs,identical,identical_share,status_differs,"
                  "max_error_R_psi_rad,max_error_R_V_m_s,max_error_H,steps,nonlinear_conv_failures,"
                  "error_test_failures,continuations,wall_s";
  for (const std::string& c : rep.alarm_columns) s += ",identical_" + c;
  s += ",recommended\n";
  char b[512];
  for (const ToleranceRow& r : rep.rows) {
    std::snprintf(b, sizeof b, "%s,%.6g,%.6g,%ld,%ld,%.6f,%ld,%.6e,%.6e,%.6e,%ld,%ld,%ld,%ld,%.6g",
                  RestartCandidateText(r.restart).c_str(), r.rtol, rep.options.reference_rtol, r.runs,
                  r.identical, r.IdenticalShare(), r.status_differs, r.max_error_R_psi_rad,
                  r.max_error_R_V_m_s, r.max_error_H, r.steps, r.nonlinear_conv_failures,
                  r.error_test_failures, r.continuations, r.wall_s);
    s += b;
    for (long n : r.identical_per_column) s += "," + std::to_string(n);
    s += rep.Recommended(r) ? ",1\n" : ",0\n";
  }
  return s;
}

std::string ToleranceReadmeSection(const ToleranceStudyReport& rep) {
  std::string s = std::string(kToleranceSectionBegin) + "\n";
  s += "## Tolerance chosen by detection (`tolerance.csv`)\n\n";
  s += "```sh\n./build/roverhm bench --tolerance          # writes tolerance.csv and this section\n```\n\n";
  s += "Each run of the ensemble is integrated at the reference tolerance (restarting at every "
       "sample) and, with each restart policy (`integrator.restart`; `on-jump:B` is `on-jump` "
       "with `restart_jump_bound` B), at every candidate rtol (same seed, so the same sensor "
       "noise). A run counts as identical when every alarm "
       "column (each `alarm_*` and `static_alarm_*` column of the monitor block, scored where "
       "`monitor_active` is 1) has its first alarm at the same sample as the reference, and the "
       "run ends the same way. Errors are the largest differences from the reference over all "
       "samples of all runs.\n\n";
  s += Setup(rep) + ". Alarm columns: ";
  for (size_t i = 0; i < rep.alarm_columns.size(); ++i) s += (i ? ", `" : "`") + rep.alarm_columns[i] + "`";
  s += ".\n\n| restart | rtol | identical first alarms | share | R_ψ error [rad] | R_V error [m/s] | "
       "H error | steps / run | Newton failures / run | samples continued / run | wall / run [s] |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  char b[320];
  for (const ToleranceRow& r : rep.rows) {
    const bool rec = rep.Recommended(r);
    const double runs = r.runs ? static_cast<double>(r.runs) : 1.0;
    std::snprintf(b, sizeof b,
                  "| %s | %s%.0e%s | %ld / %ld | %.2f %% | %.2e | %.2e | %.2e | %.0f | %.2f | %.0f | %.3f |\n",
                  RestartCandidateText(r.restart).c_str(), rec ? "**" : "", r.rtol, rec ? "**" : "",
                  r.identical, r.runs, 100 * r.IdenticalShare(), r.max_error_R_psi_rad,
                  r.max_error_R_V_m_s, r.max_error_H, static_cast<double>(r.steps) / runs,
                  static_cast<double>(r.nonlinear_conv_failures) / runs,
                  static_cast<double>(r.continuations) / runs, r.wall_s / runs);
    s += b;
  }
  if (!rep.mismatches.empty()) s += "\nFirst alarms that moved:\n\n" + MismatchText(rep, "- ");
  s += "\nRule, per restart policy: " + RuleText(rep.rule) + ". Result: **" + RecommendationText(rep) +
       "**. The study does not change the defaults (`integrator.rtol`, `integrator.restart`); that "
       "is a separate commit.\n\n";
  s += Cost(rep) + ".\n" + kToleranceSectionEnd + "\n";
  return s;
}

std::string ReplaceToleranceSection(const std::string& readme, const std::string& section) {
  const size_t begin = readme.find(kToleranceSectionBegin);
  const size_t end = begin == std::string::npos ? std::string::npos : readme.find(kToleranceSectionEnd, begin);
  if (begin == std::string::npos || end == std::string::npos) {
    if (readme.empty()) return section;
    std::string s = readme;
    if (s.back() != '\n') s += '\n';
    return s + "\n" + section;
  }
  size_t after = end + std::string(kToleranceSectionEnd).size();
  if (after < readme.size() && readme[after] == '\n') ++after;
  return readme.substr(0, begin) + section + readme.substr(after);
}

}  // namespace roverhm
