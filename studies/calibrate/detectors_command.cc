#include "studies/calibrate/detectors_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "calibration/threshold_scoring.h"
#include "studies/calibrate/ensemble.h"
#include "studies/calibrate/parameter_changes.h"
#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"
#include "studies/montecarlo/study_options.h"
#include "studies/run/run_outputs.h"

namespace roverhm {

namespace {

struct DetectorsOptions {
  StudySelection study;
  std::string out_dir = "results/detectors";
  std::string traces_dir;
  std::vector<double> rates = {0.1, 0.5, 2.0};
  bool force = false;
};

// One operating point of one detector on one group of runs.
struct GroupScore {
  long runs = 0, detected = 0;
  double delay_sum = 0.0;
};

struct OperatingPoint {
  std::string name;  // "calibrated" or "FA/h <= r"
  double scale = 1.0;
  long false_alarms = 0, fault_free = 0, fault_free_alarms = 0;
  double at_risk_h = 0.0;
  std::map<std::string, GroupScore> groups;
};

OperatingPoint Evaluate(const std::string& name, double s, const std::vector<AlarmProfile>& profiles,
                        const std::vector<std::string>& group_of, double window_s) {
  OperatingPoint p;
  p.name = name;
  p.scale = s;
  for (size_t i = 0; i < profiles.size(); ++i) {
    const AlarmProfile& a = profiles[i];
    const bool fa = a.FalseAlarmAt(s);
    p.false_alarms += fa;
    p.at_risk_h += a.AtRiskAt(s) / 3600.0;
    if (!a.fault_present) {
      ++p.fault_free;
      p.fault_free_alarms += fa;
      continue;
    }
    GroupScore& g = p.groups[group_of[i]];
    ++g.runs;
    if (a.DetectedAt(s, window_s)) {
      ++g.detected;
      g.delay_sum += a.DelayAt(s);
    }
  }
  return p;
}

double RatePerHour(const OperatingPoint& p) { return p.at_risk_h > 0 ? p.false_alarms / p.at_risk_h : NAN; }

// The smallest scale with F(s)/A(s) ≤ r. F(s) counts the runs whose largest pre-onset ratio
// exceeds s, so the candidates are those ratios (and 0); larger s never raises the rate.
double ScaleForRate(double r, const std::vector<AlarmProfile>& profiles, const std::vector<std::string>& group_of,
                    double window_s) {
  std::vector<double> cand = {0.0};
  for (const AlarmProfile& a : profiles)
    if (!a.before.empty()) cand.push_back(a.before.back().ratio);
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  // Binary search on the monotone rate over the sorted candidates.
  size_t lo = 0, hi = cand.size() - 1;  // cand[hi] (the largest ratio) has no false alarm at all
  if (!std::isfinite(cand[hi])) return cand[hi];
  if (RatePerHour(Evaluate("", cand[lo], profiles, group_of, window_s)) <= r) return cand[lo];
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (RatePerHour(Evaluate("", cand[mid], profiles, group_of, window_s)) <= r) hi = mid;
    else lo = mid;
  }
  return cand[hi];
}

void Detectors(DetectorsOptions o, const CLI::App& cmd) {
  StudySpec spec = o.study.Load();
  const Provenance provenance = o.study.ProvenanceOf(spec, cmd);
  const std::string& study_path = o.study.study_path;
  for (double r : o.rates)  // before anything is written
    if (!(r > 0) || !std::isfinite(r))
      throw std::invalid_argument("--rates: value " + FormatNumber(r) + " is not a positive rate per hour");
  PrepareOutputDirectory(o.out_dir, o.force);
  const HealthMonitorParams monitor = spec.CommonMonitor("detectors");
  const DetectionParams detection = spec.CommonScoring("detectors").detection;
  StudyExecutionOptions eo;
  eo.threads = o.study.Threads();
  eo.progress = !o.study.quiet;
  eo.label = "detectors";
  std::optional<TraceStore> store;
  if (!o.traces_dir.empty()) store.emplace(o.traces_dir);
  const Ensemble e = RunEnsemble(spec, eo, store ? &*store : nullptr);
  if (e.traces.empty()) throw std::runtime_error("detectors: no usable run in the ensemble");
  std::vector<std::string> group_of;
  for (size_t i = 0; i < e.traces.size(); ++i) group_of.push_back(e.RecordOf(i).group);
  const TraceScorer scorer(e.traces, monitor, detection);

  std::ostringstream md, csv;
  md << "# Detectors compared: " << study_path << "\n\n"
     << e.traces.size() << " usable runs (" << e.reused << " read from --traces), replayed with the monitor of "
     << MonitorSource(o.study, monitor) << "; detection within W = " << FormatNumber(detection.window_s)
     << " s, a pre-onset alarm is a false alarm (docs/model.md 8.1). Operating points: the levels in force "
        "(scale 1) and, for each rate r, the smallest common scale of the detector's levels with at most r "
        "false alarms per hour of driving (in-sample on these runs).\n\n";
  csv << "detector,point,scale,false_alarms,at_risk_h,false_alarms_per_h,fault_free_runs,fault_free_alarms,"
         "group,runs,detected,detection_rate,mean_detected_delay_s\n";
  for (DetectorKind d : {DetectorKind::kAdaptive, DetectorKind::kStatic, DetectorKind::kCusum}) {
    const std::vector<AlarmProfile> profiles = scorer.CalcAlarmProfiles(monitor, d);
    std::vector<OperatingPoint> points = {Evaluate("calibrated", 1.0, profiles, group_of, detection.window_s)};
    for (double r : o.rates)
      points.push_back(Evaluate("FA/h <= " + FormatNumber(r), ScaleForRate(r, profiles, group_of, detection.window_s),
                                profiles, group_of, detection.window_s));
    md << "## " << ToString(d) << "\n\n| group |";
    for (const OperatingPoint& p : points) md << " " << p.name << " (s = " << FormatNumber(p.scale) << ") |";
    md << "\n|---|";
    for (size_t i = 0; i < points.size(); ++i) md << "---|";
    md << "\n| false alarms / h (runs) |";
    for (const OperatingPoint& p : points)
      md << " " << FormatNumber(RatePerHour(p)) << " (" << p.false_alarms << " in " << FormatNumber(p.at_risk_h)
         << " h) |";
    md << "\n| fault-free runs alarmed |";
    for (const OperatingPoint& p : points) md << " " << p.fault_free_alarms << " / " << p.fault_free << " |";
    md << "\n";
    for (const auto& [group, g0] : points.front().groups) {
      md << "| " << group << " (" << g0.runs << ") |";
      for (const OperatingPoint& p : points) {
        const GroupScore& g = p.groups.at(group);
        md << " " << FormatNumber(100.0 * g.detected / g.runs) << " %, "
           << (g.detected ? FormatNumber(g.delay_sum / g.detected) + " s" : std::string("–")) << " |";
        csv << ToString(d) << "," << p.name << "," << p.scale << "," << p.false_alarms << "," << p.at_risk_h << ","
            << RatePerHour(p) << "," << p.fault_free << "," << p.fault_free_alarms << "," << group << "," << g.runs
            << "," << g.detected << "," << double(g.detected) / g.runs << ","
            << (g.detected ? g.delay_sum / g.detected : NAN) << "\n";
      }
      md << "\n";
    }
    md << "\nCells: detected within W, mean delay of the detected runs.\n\n";
  }
  md << provenance.ToMarkdown();
  WriteFileAtomically(o.out_dir + "/summary.md", md.str());
  WriteFileAtomically(o.out_dir + "/summary.csv", csv.str());
  if (!o.study.quiet) std::cout << md.str();
  std::cout << "detectors: wrote " << o.out_dir << "/summary.{md,csv}\n";
}

}  // namespace

void AddDetectorsCommand(CLI::App& app) {
  auto o = std::make_shared<DetectorsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "detectors",
      "Compare the adaptive threshold, the static level and the CUSUM on the same runs of a study by exact "
      "replay: false alarms per hour and detection within W per group, at the levels in force and at equal "
      "false-alarm rates");
  AddStudySelectionOptions(cmd, o->study, "Study file (montecarlo format)");
  cmd->add_option("--out", o->out_dir, "Report directory")->capture_default_str();
  cmd->add_option("--traces", o->traces_dir,
                  "Keep every run's trace in this directory and read the runs stored there under the same "
                  "configuration instead of simulating them again (shared with calibrate --traces)");
  cmd->add_option("--rates", o->rates, "False alarms per hour of the equal-rate operating points (comma-separated)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_flag("--force", o->force, "Overwrite an existing report directory");
  cmd->callback([o, cmd]() { Detectors(*o, *cmd); });
}

}  // namespace roverhm
