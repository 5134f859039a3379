#include "studies/calibrate/tune_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "calibration/threshold_tuning.h"
#include "studies/calibrate/ensemble.h"
#include "studies/calibrate/parameter_changes.h"
#include "studies/montecarlo/study_options.h"
#include "studies/io/finite_output.h"
#include "studies/io/atomic_file.h"
#include "studies/io/provenance.h"
#include "studies/io/cli_number.h"
#include "studies/io/number_format.h"
#include "studies/montecarlo/study_report.h"
#include "studies/plot/gnuplot.h"
#include "studies/run/run_outputs.h"

namespace roverhm {

namespace {

namespace fs = std::filesystem;

struct TuneOptions {
  StudySelection study;
  std::string out_path = "tuned.yaml";
  std::string report_dir;  // default results/tuning
  std::string algorithm = "CRS2", detector = "adaptive";
  double alpha = 0.05;
  std::vector<double> pareto = {0.02, 0.05, 0.1, 0.2, 0.3};
  int max_evaluations = 400;
  uint64_t seed = 1;
  std::optional<uint64_t> holdout_seed;  // absent: the study seed + 1
  bool force = false;
};


struct Evaluation {
  std::string label, how;  // "replay" | "simulation"
  long runs = 0, faulty = 0, false_alarms = 0, detected = 0;
  double false_alarm_rate = NAN, false_alarm_upper = NAN, detection_rate = NAN;
  double mean_delay_s = NAN;           // a run not detected counts as the window
  double mean_detected_delay_s = NAN;  // over the detected runs only
};

Evaluation FromScore(const std::string& label, const CandidateScore& s) {
  Evaluation e;
  e.label = label;
  e.how = "replay";
  e.runs = s.runs;
  e.faulty = s.faulty_runs;
  e.false_alarms = s.false_alarm_runs;
  e.detected = s.detected_runs;
  e.false_alarm_rate = s.false_alarm_rate;
  e.false_alarm_upper = s.false_alarm_interval.upper;
  e.detection_rate = s.detection_rate;
  e.mean_delay_s = s.mean_delay_s;
  e.mean_detected_delay_s = s.mean_detected_delay_s;
  return e;
}

// The same statistics from simulated run records: the alarm facts of the monitor as a whole
// (residual "any": every channel the monitor computes, as the scorer replays them,
// threshold_scoring.h) for the detector's threshold kinds, scored by the rule
// (core/monitor/detection_metrics.h) with the scorer's window (a run not detected counts as the
// window). A record's first slot holds the monitor's detector's alarm (adaptive or CUSUM,
// monitor.detector), its second the static threshold's.
Evaluation FromRecords(const std::string& label, const std::vector<RunRecord>& records,
                       DetectorKind detector, double window_s) {
  Evaluation e;
  e.label = label;
  e.how = "simulation";
  double delay_sum = 0, detected_delay_sum = 0;
  for (const RunRecord& r : records) {
    if (!r.ok()) continue;
    const AlarmOutcome& a = r.at(Residual::kAny, ThresholdKind::kAdaptive).alarms;
    const AlarmOutcome& s = r.at(Residual::kAny, ThresholdKind::kStatic).alarms;
    const AlarmOutcome alarms = detector == DetectorKind::kStatic             ? s
                                : detector == DetectorKind::kAdaptiveOrStatic ? EitherAlarm(a, s)
                                                                              : a;
    ++e.runs;
    e.false_alarms += IsFalseAlarm(alarms);
    if (r.fault_type != "none") {
      ++e.faulty;
      const bool det = DetectedWithin(alarms, window_s);
      e.detected += det;
      delay_sum += det ? alarms.delay_s : window_s;
      if (det) detected_delay_sum += alarms.delay_s;
    }
  }
  e.false_alarm_rate = e.runs ? double(e.false_alarms) / e.runs : NAN;
  e.false_alarm_upper = WilsonScoreInterval(e.false_alarms, e.runs).upper;
  e.detection_rate = e.faulty ? double(e.detected) / e.faulty : NAN;
  e.mean_delay_s = e.faulty ? delay_sum / e.faulty : NAN;
  e.mean_detected_delay_s = e.detected ? detected_delay_sum / e.detected : NAN;
  return e;
}

void SetMonitor(StudySpec& spec, const HealthMonitorParams& m) {
  for (StudyGroup& g : spec.groups) g.config.monitor = m;
}

const char* Unit(TunedParameter p) {
  switch (p) {
    case TunedParameter::kHeadingC:
    case TunedParameter::kHeadingStatic:
      return "rad";
    case TunedParameter::kVelocityC:
    case TunedParameter::kVelocityStatic:
      return "m/s";
    case TunedParameter::kHpfCutoff:
    case TunedParameter::kLpfCutoff:
      return "Hz";
    case TunedParameter::kKappa:
      return "";
  }
  return "";
}

// α can be met only with at least MinRunsForFalseAlarmBound(α) runs (W⁺(0, n) ≤ α).
bool Attainable(double alpha, long runs) { return MaxFalseAlarmRuns(alpha, runs) >= 0; }

std::string ValuesText(const std::vector<TunedValue>& values) {
  std::string s;
  for (const TunedValue& v : values) s += (s.empty() ? "" : ", ") + std::string(ToString(v.parameter)) + " = " + FormatNumber(v.value);
  return s;
}

void Tune(TuneOptions o, const CLI::App& cmd) {
  StudySpec spec = o.study.Load();
  const Provenance provenance = o.study.ProvenanceOf(spec, cmd);
  const int threads = o.study.Threads();
  const bool quiet = o.study.quiet, quick = o.study.quick;
  const std::string& study_path = o.study.study_path;
  if (o.report_dir.empty()) o.report_dir = "results/tuning";
  CheckOutputFile("--out", o.out_path, o.force);  // before the ensemble, not after it
  const DetectorKind detector = ParseDetectorKind(o.detector, "--detector");
  const HealthMonitorParams start = spec.CommonMonitor("tune");
  const DetectionParams detection = spec.CommonScoring("tune").detection;
  TuningOptions to;
  to.algorithm = o.algorithm;
  to.detector = detector;
  to.max_false_alarm_rate = o.alpha;
  to.max_evaluations = o.max_evaluations;
  to.seed = o.seed;
  to.Validate();
  const TuningSpace space = TuningSpace::ForDetector(detector);
  const std::string old_source = MonitorSource(o.study, start);

  // Refuse an α no threshold can meet before simulating anything: even 0 false alarms in n runs
  // has a Wilson 95 % upper bound z²/(n + z²) > α when n is small.
  const long planned = spec.TotalRuns();
  if (!Attainable(o.alpha, planned))
    throw std::invalid_argument(
        "--alpha " + FormatNumber(o.alpha) + " cannot be met with " + std::to_string(planned) +
        " training runs: even 0 false alarms has a Wilson 95% upper bound of " +
        FormatNumber(WilsonScoreInterval(0, planned).upper) + " > " + FormatNumber(o.alpha) + "; it needs at least " +
        std::to_string(MinRunsForFalseAlarmBound(o.alpha)) + " runs (--runs sets the runs per group; the study has " +
        std::to_string(spec.groups.size()) + " group(s)), or a larger --alpha");
  std::vector<double> alphas;
  for (double a : o.pareto) {
    if (!(a > 0) || !(a < 1))
      throw std::invalid_argument("--pareto: value " + FormatNumber(a) + " is outside (0, 1) (a false-alarm rate bound)");
    if (Attainable(a, planned))
      alphas.push_back(a);
    else
      std::fprintf(stderr, "tune: --pareto value %s left out: it needs at least %ld runs, the study has %ld\n",
                   FormatNumber(a).c_str(), MinRunsForFalseAlarmBound(a), planned);
  }
  if (std::find(alphas.begin(), alphas.end(), o.alpha) == alphas.end()) alphas.push_back(o.alpha);

  PrepareOutputDirectory(o.report_dir, o.force);

  StudyExecutionOptions eo;
  eo.threads = threads;
  eo.progress = !quiet;
  eo.label = "tune: training";
  const Ensemble train = RunEnsemble(spec, eo);
  if (train.traces.empty()) throw std::runtime_error("tune: no usable training run");
  const TraceScorer scorer(train.traces, start, detection);

  // Pareto front (ε-constraint over α), then the chosen α. Failed runs can leave fewer usable
  // runs than planned: the check again on those.
  std::vector<double> valid;
  for (double a : alphas)
    if (Attainable(a, scorer.run_count())) valid.push_back(a);
    else std::fprintf(stderr, "tune: alpha %s left out: %ld usable training runs, it needs at least %ld\n",
                      FormatNumber(a).c_str(), scorer.run_count(), MinRunsForFalseAlarmBound(a));
  if (std::find(valid.begin(), valid.end(), o.alpha) == valid.end())
    throw std::invalid_argument("--alpha " + FormatNumber(o.alpha) + " cannot be met with the " +
                             std::to_string(scorer.run_count()) + " usable training runs (" +
                             std::to_string(planned - scorer.run_count()) + " failed): it needs at least " +
                             std::to_string(MinRunsForFalseAlarmBound(o.alpha)) + " runs");
  std::fprintf(stderr, "tune: %zu training runs; %s over %zu values of alpha\n", train.traces.size(),
               o.algorithm.c_str(), valid.size());
  const std::vector<ParetoPoint> front = TuneParetoFront(scorer, start, space, to, valid);
  const ParetoPoint* chosen = nullptr;
  for (const ParetoPoint& p : front)
    if (p.alpha == o.alpha) chosen = &p;
  const HealthMonitorParams tuned = chosen->params;

  // Held-out ensemble, simulated with the tuned parameters.
  StudySpec held = spec;
  held.seed = o.holdout_seed ? *o.holdout_seed : spec.seed + 1;
  SetMonitor(held, tuned);
  eo.label = "tune: held-out";
  const Ensemble hold = RunEnsemble(held, eo);
  std::vector<Evaluation> evals;
  const HealthMonitorParams defaults;
  const bool start_is_default = start == defaults;
  evals.push_back(FromScore(start_is_default ? "built-in defaults (= start)" : "built-in defaults",
                            TraceScorer(hold.traces, defaults, detection).Score(defaults, detector)));
  if (!start_is_default)
    evals.push_back(FromScore("start (" + old_source + ")",
                              TraceScorer(hold.traces, start, detection).Score(start, detector)));
  evals.push_back(FromScore("tuned", TraceScorer(hold.traces, tuned, detection).Score(tuned, detector)));
  evals.push_back(FromRecords("tuned", hold.records, detector, detection.window_s));

  // Outputs.
  std::ostringstream y;
  y << "# roverhm tune " << study_path << (quick ? " --quick" : "") << ": " << o.algorithm
    << ", detector " << o.detector << ", alpha " << o.alpha << " (Wilson 95% upper bound of the false-alarm rate)\n"
    << "# training: " << train.traces.size() << " runs, false-alarm rate " << FormatNumber(chosen->false_alarm_rate)
    << " (upper " << FormatNumber(chosen->false_alarm_upper) << "), detection rate " << FormatNumber(chosen->detection_rate)
    << ", mean delay " << FormatNumber(chosen->mean_delay_s) << " s (a run not detected counts as the "
    << FormatNumber(detection.window_s) << " s window; detected runs only: "
    << FormatNumber(chosen->mean_detected_delay_s) << " s)" << (chosen->feasible ? "" : "  ** NOT FEASIBLE **") << "\n"
    << "# old = " << old_source << "\n";
  for (const TunedValue& v : chosen->values)
    y << "#   " << ToString(v.parameter) << ": " << FormatNumber(TunedParameterValue(start, v.parameter)) << " -> "
      << FormatNumber(v.value) << " " << Unit(v.parameter) << "\n";
  y << "# " << provenance.ToLine() << "\n";
  y << WriteMonitorConfig(tuned);
  if (fs::path(o.out_path).has_parent_path()) fs::create_directories(fs::path(o.out_path).parent_path());
  WriteFileAtomically(o.out_path, y.str());

  std::ostringstream md;
  md << "# Threshold tuning: " << study_path << (quick ? " (--quick)" : "") << "\n\n"
     << "Algorithm " << o.algorithm << ", detector " << o.detector << ", training runs " << train.traces.size()
     << " (seed " << spec.seed << "), held-out runs " << hold.traces.size() << " (seed " << held.seed << ").\n"
     << "Start (old values): " << old_source << ".\n"
     << "Objective: mean detection delay, a run not detected counting as the " << FormatNumber(detection.window_s)
     << " s window (so read it with the detection rate beside it); constraint: Wilson 95% upper bound of the "
        "false-alarm rate <= alpha. Scoring (core/monitor/detection_metrics.h): a run with an alarm before the "
        "onset is a false alarm, never a detection; detected = no such alarm and the first alarm within the "
        "window after the onset.\n\n"
     << "## Pareto front (training)\n\n| alpha | feasible | false-alarm rate | Wilson upper | detection rate | "
        "mean delay [s] (not detected = window) | mean delay of detected [s] | parameters | NLopt |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::json js;
  js["study"] = study_path;
  js["algorithm"] = o.algorithm;
  js["detector"] = o.detector;
  js["alpha"] = o.alpha;
  for (const ParetoPoint& p : front) {
    md << "| " << FormatNumber(p.alpha) << " | " << (p.feasible ? "yes" : "no") << " | " << FormatNumber(p.false_alarm_rate) << " | "
       << FormatNumber(p.false_alarm_upper) << " | " << FormatNumber(p.detection_rate) << " | " << FormatNumber(p.mean_delay_s)
       << " | " << FormatNumber(p.mean_detected_delay_s) << " | " << ValuesText(p.values) << " | " << p.summary.BriefReport()
       << " |\n";
    nlohmann::json v;
    for (const TunedValue& t : p.values) v[ToString(t.parameter)] = t.value;
    js["pareto"].push_back({{"alpha", p.alpha}, {"feasible", p.feasible}, {"false_alarm_rate", p.false_alarm_rate},
                            {"false_alarm_upper", p.false_alarm_upper}, {"mean_delay_s", JsonNumber(p.mean_delay_s)},
                            {"mean_detected_delay_s", JsonNumber(p.mean_detected_delay_s)},
                            {"detection_rate", JsonNumber(p.detection_rate)}, {"parameters", v},
                            {"nlopt", p.summary.BriefReport()}});
  }
  md << "\n## Held-out comparison (alpha = " << FormatNumber(o.alpha) << ")\n\n"
     << "| parameters | scored by | runs | false alarms | false-alarm rate [Wilson upper] | faulty | detection rate | "
        "mean delay [s] (not detected = window) | mean delay of detected [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Evaluation& e : evals) {
    md << "| " << e.label << " | " << e.how << " | " << e.runs << " | " << e.false_alarms << " | "
       << FormatNumber(e.false_alarm_rate) << " [" << FormatNumber(e.false_alarm_upper) << "] | " << e.faulty << " | "
       << FormatNumber(e.detection_rate) << " | " << FormatNumber(e.mean_delay_s) << " | "
       << FormatNumber(e.mean_detected_delay_s) << " |\n";
    js["holdout"].push_back({{"parameters", e.label}, {"scored_by", e.how}, {"runs", e.runs},
                             {"false_alarms", e.false_alarms}, {"false_alarm_rate", JsonNumber(e.false_alarm_rate)},
                             {"false_alarm_upper", JsonNumber(e.false_alarm_upper)}, {"faulty", e.faulty},
                             {"detection_rate", JsonNumber(e.detection_rate)}, {"mean_delay_s", JsonNumber(e.mean_delay_s)},
                             {"mean_detected_delay_s", JsonNumber(e.mean_detected_delay_s)}});
  }
  md << "\nbuilt-in defaults: the toolkit's HealthMonitorParams (the toolkit's defaults, not the paper's: docs/model.md §10) with the study's detection "
        "window; start: the parameters the tuning started from (" << old_source << ").\n"
        "Both scorings count the alarms of the monitor as a whole (any channel: heading, velocity and, when "
        "they are on, the actuator residuals, whose thresholds the tuning leaves as they are). Replay and "
        "simulation of the tuned point then differ only where CVODE's integration of the threshold filters "
        "(rtol) and the exact ZOH replay put a sample on different sides of a threshold.\n";
  md << "\n" << provenance.ToMarkdown();
  js["provenance"] = provenance.ToJson();
  WriteFileAtomically(o.report_dir + "/summary.md", md.str());
  WriteJsonAtomically(o.report_dir + "/summary.json", js);

  plot::Figure fig;
  fig.title = "roverhm tune: false alarms versus detection delay (training, " + o.algorithm + ")";
  plot::Panel p;
  p.title = "Pareto front over alpha (detector " + o.detector + ")";
  p.x_label = "false-alarm rate";
  p.y_label = "mean detection delay [s] (not detected = the " + FormatNumber(detection.window_s) + " s window)";
  plot::Series s;
  s.label = "tuned, training";
  s.color = "#d62728";
  plot::Series u;
  u.label = "Wilson 95% upper bound";
  u.color = "#7f7f7f";
  u.dashed = true;
  for (const ParetoPoint& q : front) {
    if (!q.feasible) continue;
    s.x.push_back(q.false_alarm_rate);
    s.y.push_back(q.mean_delay_s);
    u.x.push_back(q.false_alarm_upper);
    u.y.push_back(q.mean_delay_s);
  }
  p.series = {s, u};
  for (const Evaluation& e : evals) {
    if (e.how != "replay") continue;
    plot::Series h;
    h.label = "held-out: " + e.label;
    h.line = false;
    h.point_type = e.label == "tuned" ? 7 : 5;
    h.x = {e.false_alarm_rate};
    h.y = {e.mean_delay_s};
    p.series.push_back(h);
  }
  fig.panels.push_back(p);
  const plot::RenderReport rr = plot::RenderFigure(fig, o.report_dir + "/pareto");
  if (!rr.ok) std::fprintf(stderr, "tune: pareto plot not rendered: %s\n", rr.message.c_str());
  if (!quiet) {
    std::vector<ParameterChange> changes;
    for (const TunedValue& v : chosen->values)
      changes.push_back({ToString(v.parameter), Unit(v.parameter), TunedParameterValue(start, v.parameter), v.value,
                         chosen->feasible ? "" : "NOT FEASIBLE: least infeasible point"});
    std::cout << md.str() << "\n"
              << FormatParameterChanges("tune: old (" + old_source + ") → new (" + o.out_path + ", alpha " +
                                            FormatNumber(o.alpha) + "):",
                                        changes);
  }
  std::cout << "tune: wrote " << o.out_path << " and " << o.report_dir << "/summary.{md,json}, pareto.{png,svg}\n";
}

}  // namespace

void AddTuneCommand(CLI::App& app) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "NLopt tuning of the threshold parameters (c per residual, HPF/LPF cut-offs, kappa, static levels) "
      "to minimise mean detection delay subject to a false-alarm bound, on replayed traces of a training "
      "ensemble; Pareto front over alpha; held-out confirmation by re-simulation");
  AddStudySelectionOptions(cmd, o->study, "Study file (montecarlo format) with fault-free and faulty groups");
  cmd->add_option("--out", o->out_path, "Tuned parameter file to write")->capture_default_str();
  cmd->add_option("--report", o->report_dir, "Report directory (default results/tuning)");
  cmd->add_option("--alpha", o->alpha, "Bound on the Wilson 95% upper limit of the false-alarm rate")
      ->capture_default_str()->check(CLI::Range(1e-4, 0.9999));
  cmd->add_option("--pareto", o->pareto, "Values of alpha for the Pareto front")->delimiter(',')->capture_default_str();
  cmd->add_option("--algorithm", o->algorithm, "COBYLA | BOBYQA | CRS2 | ISRES | DIRECT")->capture_default_str();
  cmd->add_option("--detector", o->detector, "adaptive | static | adaptive-or-static")->capture_default_str();
  cmd->add_option("--max-evals", o->max_evaluations, "Candidate evaluations per alpha")->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  AddUint64Option(cmd, "--seed", o->seed, "NLopt seed (stochastic algorithms)");
  AddUint64Option(cmd, "--holdout-seed", o->holdout_seed, "Study seed of the held-out ensemble (default: study seed + 1)");
  cmd->add_flag("--force", o->force, "Overwrite an existing output file / report directory");
  cmd->callback([o, cmd]() { Tune(*o, *cmd); });
}

}  // namespace roverhm
