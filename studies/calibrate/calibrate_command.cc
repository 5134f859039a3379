#include "studies/calibrate/calibrate_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "calibration/detector_fit.h"
#include "calibration/vital_fit.h"
#include "core/faults/fault.h"
#include "studies/calibrate/ensemble.h"
#include "studies/calibrate/parameter_changes.h"
#include "studies/montecarlo/study_options.h"
#include "studies/io/finite_output.h"
#include "studies/io/atomic_file.h"
#include "studies/io/provenance.h"
#include "studies/io/number_format.h"
#include "studies/run/run_outputs.h"

namespace roverhm {

namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  StudySelection study;
  std::string out_path = "calibration.yaml";
  std::string report_dir;  // default: results/calibration
  std::string traces_dir;  // --traces: TraceStore directory (empty: none)
  bool force = false;
  bool accept_bounded = false;
  double quantile = 0.95, nominal_vital = 0.1;
  bool fit_vitals = true, fit_detector = true;  // --fit
  std::string fit = "all";
  double false_alarms_per_hour = DetectorFitOptions{}.false_alarms_per_hour;
  bool terrain_blind = false;  // --terrain-blind: β_s = β_q = 0 (the comparison of docs/model.md 7.8)
  int bootstrap = 200;
  int logistic_stride = 10;
};

// One calibrated parameter: the value in force before (old), the fit's estimate, and what the
// calibration file holds (new: the estimate when written, else old).
struct ParameterRow {
  ParameterRow(std::string n, std::string u, double o) : name(std::move(n)), unit(std::move(u)), old_value(o) {}
  std::string name, unit;
  double old_value = NAN, estimate = NAN, new_value = NAN;
  Uncertainty uncertainty;
  bool fitted = false;        // false: not fitted (reason in `summary`), old kept
  FitSummary fit;             // the fit's flags (shared by the parameters of one fit)
  bool written = false;       // the estimate is in the calibration file
  std::string summary;        // solver summary and sample counts
  std::string Flags() const { return fitted ? fit.Flags() : "not fitted"; }
  // What happened to the estimate, for the screen and the report.
  std::string Decision() const {
    if (!fitted) return "old kept: not fitted";
    if (fit.Trusted()) return "written";
    return written ? "written (--accept-bounded): " + fit.Flags()
                   : "old kept: estimate " + FormatNumber(estimate) + " " + fit.Flags() +
                         " (--accept-bounded writes it)";
  }
};

// Sets the row from a fit and returns whether its estimate goes into the calibration file.
bool Decide(ParameterRow& row, double estimate, const Uncertainty& u, const FitSummary& fit, bool accept_bounded) {
  row.fitted = true;
  row.estimate = estimate;
  row.uncertainty = u;
  row.fit = fit;
  row.written = fit.Trusted() || accept_bounded;
  row.new_value = row.written ? estimate : row.old_value;
  return row.written;
}

std::string IntervalText(const Uncertainty& u) {
  if (u.method == "none" || std::isnan(u.lower)) return "– (" + u.method + ")";
  return "[" + FormatNumber(u.lower) + ", " + FormatNumber(u.upper) + "] (" + u.method +
         (u.replicates ? ", " + std::to_string(u.replicates) + " replicates" : std::string()) + ")";
}

void Calibrate(CalibrateOptions o, const CLI::App& cmd) {
  o.fit_vitals = o.fit != "detector";
  o.fit_detector = o.fit != "vitals";
  StudySpec spec = o.study.Load();
  const Provenance provenance = o.study.ProvenanceOf(spec, cmd);
  const int threads = o.study.Threads();
  const bool quiet = o.study.quiet, quick = o.study.quick;
  const std::string& study_path = o.study.study_path;
  if (o.report_dir.empty()) o.report_dir = "results/calibration";
  CheckOutputFile("--out", o.out_path, o.force);  // before the ensemble, not after it
  PrepareOutputDirectory(o.report_dir, o.force);
  const HealthMonitorParams start = spec.CommonMonitor("calibrate");
  const std::string old_source = MonitorSource(o.study, start);

  StudyExecutionOptions eo;
  eo.threads = threads;
  eo.progress = !quiet;
  eo.label = "calibrate";
  std::optional<TraceStore> store;
  if (!o.traces_dir.empty()) store.emplace(o.traces_dir);
  const Ensemble e = RunEnsemble(spec, eo, store ? &*store : nullptr);
  long nominal_runs = 0, faulty_runs = 0;
  for (const RunTrace& t : e.traces) (t.fault_free() ? nominal_runs : faulty_runs)++;
  std::fprintf(stderr, "calibrate: %zu runs (%ld read from --traces, %zu usable: %ld fault-free, %ld faulty) in %.1f s\n",
               e.records.size(), e.reused, e.traces.size(), nominal_runs, faulty_runs, e.execution.wall_s);
  if (e.traces.empty()) throw std::runtime_error("calibrate: no usable run in the ensemble");

  // `cal` holds what the calibration file will hold: each later fit uses the earlier written
  // values (the c fits replay the health with the vitals of the file).
  HealthMonitorParams cal = start;
  std::vector<ParameterRow> rows;

  if (o.fit_vitals) {
    // σ of the three Gaussian vitals, fitted for the normalised form (which the file then sets
    // when at least one σ is written).
    GaussianVitalFitOptions go;
    go.quantile = o.quantile;
    go.nominal_vital = o.nominal_vital;
    go.bootstrap_replicates = o.bootstrap;
    go.seed = spec.seed;
    const GaussianVitalsCalibration gv = CalibrateGaussianVitals(e.traces, cal.vitals, go);
    const struct {
      const char* name;
      const char* unit;
      double& value;
      const GaussianVitalFit& fit;
    } sigmas[] = {{"vitals.sigma_accel", "m/s^2", cal.vitals.sigma_accel, gv.accel},
                  {"vitals.sigma_heading_rate", "rad/s", cal.vitals.sigma_heading_rate, gv.heading_rate},
                  {"vitals.sigma_voltage_rate", "V/s", cal.vitals.sigma_voltage_rate, gv.voltage_rate}};
    for (const auto& sg : sigmas) {
      ParameterRow row{sg.name, sg.unit, sg.value};
      if (Decide(row, sg.fit.sigma, sg.fit.sigma_uncertainty, sg.fit.summary, o.accept_bounded)) {
        sg.value = sg.fit.sigma;
        cal.vitals.gaussian_form = GaussianForm::kNormalised;
      }
      row.summary = sg.fit.summary.BriefReport() + "; " + std::to_string(sg.fit.inliers) + "/" +
                    std::to_string(sg.fit.samples) + " samples inliers";
      rows.push_back(row);
    }

    // k, x0 of the logistic distance-rate vital (one fit: both written or neither).
    {
      ParameterRow rk{"vitals.k_distance_rate", "s/m", start.vitals.k_distance_rate};
      ParameterRow rx{"vitals.x0_distance_rate_m_s", "m/s", start.vitals.x0_distance_rate_m_s};
      std::vector<double> x;
      std::vector<uint8_t> y;
      auto add = [&](const std::vector<RunTrace>& runs, SampleSelection sel, uint8_t label) {
        for (const auto& run : CollectSignal(runs, VitalChannel::kDistanceRate, sel))
          for (size_t i = 0; i < run.size(); i += static_cast<size_t>(o.logistic_stride)) {
            x.push_back(run[i]);
            y.push_back(label);
          }
      };
      // Degraded samples: after onset in runs with a wheel fault (the rover is slowed or stalled);
      // a sensor fault leaves ḋ nominal and would only blur the classes.
      std::set<uint64_t> wheel_fault_runs;
      for (const RunRecord& r : e.records)
        if (r.fault_type != "none" && IsWheelFault(ParseFaultType(r.fault_type, "fault_type")))
          wheel_fault_runs.insert(r.run_index);
      std::vector<RunTrace> degraded;
      for (size_t i = 0; i < e.traces.size(); ++i)
        if (wheel_fault_runs.count(e.trace_run_index[i])) degraded.push_back(e.traces[i]);
      add(e.traces, SampleSelection::kNominal, 0);
      add(degraded, SampleSelection::kAfterOnset, 1);
      if (degraded.empty()) {
        rk.new_value = rk.old_value;
        rx.new_value = rx.old_value;
        rk.summary = rx.summary = "not fitted: the study has no wheel-fault runs (degraded samples)";
      } else {
        const LogisticVitalFit f = FitLogisticVital(x, y);
        Decide(rk, f.k, f.k_uncertainty, f.summary, o.accept_bounded);
        if (Decide(rx, f.x0, f.x0_uncertainty, f.summary, o.accept_bounded)) {
          cal.vitals.k_distance_rate = f.k;
          cal.vitals.x0_distance_rate_m_s = f.x0;
        }
        rk.summary = rx.summary = f.summary.BriefReport() + "; " + std::to_string(f.samples) + " samples (" +
                                  std::to_string(f.degraded_samples) + " degraded, every " +
                                  std::to_string(o.logistic_stride) + "th)";
      }
      rows.push_back(rk);
      rows.push_back(rx);
    }
  }

  // Every channel's detector constants (calibration/detector_fit.h) on the nominal samples, to
  // the false-alarm budget per hour, with the health of the vitals the file holds. One fit per
  // residual family: its parameters are written together or not at all.
  if (o.fit_detector) {
    DetectorFitOptions dfo;
    dfo.false_alarms_per_hour = o.false_alarms_per_hour;
    dfo.bootstrap_replicates = o.bootstrap;
    dfo.seed = spec.seed;
    if (o.terrain_blind) dfo.terrain_share_grid = {0.0};
    const DetectorFit df = FitDetectors(e.traces, cal, dfo);
    std::fprintf(stderr, "calibrate: detector fit on %ld runs, %.3f h of nominal driving, budget %g false alarms/h\n",
                 df.runs, df.exposure_h, o.false_alarms_per_hour);
    for (const FamilyFit& ff : df.families) {
      const ThresholdParams old_tp = cal.Threshold(ff.family);
      const std::string key = ThresholdKey(ff.family) + ".";
      const std::string unit = UnitOf(ff.family);
      const Uncertainty none;
      const struct {
        std::string name, unit;
        double old_value, estimate;
        const Uncertainty& u;
      } fitted[] = {
          {key + "c", unit, old_tp.c, ff.threshold.c, ff.adaptive.uncertainty},
          {key + "kappa", "1", old_tp.kappa, ff.threshold.kappa, none},
          {key + "hpf.cutoff_hz", "Hz", old_tp.hpf.cutoff_hz, ff.threshold.hpf.cutoff_hz, none},
          {key + "lpf.cutoff_hz", "Hz", old_tp.lpf.cutoff_hz, ff.threshold.lpf.cutoff_hz, none},
          {key + "terrain_slope_gain", "1", old_tp.terrain_slope_gain, ff.threshold.terrain_slope_gain, none},
          {key + "terrain_roughness_gain_per_m", "1/m", old_tp.terrain_roughness_gain_per_m,
           ff.threshold.terrain_roughness_gain_per_m, none},
          {key + "cusum.drift", "1", old_tp.cusum.drift, ff.threshold.cusum.drift, none},
          {key + "cusum.threshold", "1", old_tp.cusum.threshold, ff.threshold.cusum.threshold, ff.cusum.uncertainty},
          {"static_thresholds." + StaticLevelKey(ff.family), unit, cal.Static(ff.family).level, ff.static_level,
           ff.fixed.uncertainty}};
      bool written = false;
      for (const auto& fp : fitted) {
        ParameterRow row{fp.name, fp.unit, fp.old_value};
        written = Decide(row, fp.estimate, fp.u, ff.summary, o.accept_bounded);
        row.summary = ff.summary.message;
        rows.push_back(row);
      }
      if (written) {
        cal.Threshold(ff.family) = ff.threshold;
        cal.Static(ff.family).level = ff.static_level;
      }
    }
  }
  cal.Validate();
  long kept = 0;
  for (const ParameterRow& r : rows) kept += r.fitted && !r.written;
  long flagged = 0;
  for (const ParameterRow& r : rows) flagged += r.fitted && !r.fit.Trusted();

  // Calibration file: a run-config overlay with the monitor section (the old values where an
  // estimate was not written).
  std::ostringstream y;
  y << "# roverhm calibrate " << study_path << (quick ? " --quick" : "")
    << (o.study.runs > 0 ? " --runs " + std::to_string(o.study.runs) : std::string())
    << (o.fit != "all" ? " --fit " + o.fit : std::string()) << (o.terrain_blind ? " --terrain-blind" : "")
    << (o.accept_bounded ? " --accept-bounded" : "")
    << ": " << e.traces.size() << " runs (" << nominal_runs << " fault-free, " << faulty_runs << " faulty)\n"
    << "# Targets: " << o.quantile * 100 << "% of nominal samples with each Gaussian vital <= " << o.nominal_vital
    << "; detector: " << o.false_alarms_per_hour << " false alarms per hour of nominal driving (fitted: " << o.fit
    << ").\n"
    << "# old = " << old_source << "\n";
  for (const ParameterRow& r : rows)
    y << "#   " << r.name << ": " << FormatNumber(r.old_value) << " -> " << FormatNumber(r.new_value) << " " << r.unit
      << "  95% " << IntervalText(r.uncertainty) << "  " << r.Decision() << "\n";
  y << "# Use: roverhm run FILE | roverhm reproduce FILE | roverhm montecarlo STUDY --config FILE\n";
  y << "# " << provenance.ToLine() << "\n";
  y << WriteMonitorConfig(cal);
  if (fs::path(o.out_path).has_parent_path()) fs::create_directories(fs::path(o.out_path).parent_path());
  WriteFileAtomically(o.out_path, y.str());

  // Report.
  std::ostringstream md;
  md << "# Calibration: " << study_path << (quick ? " (--quick)" : "") << "\n\n"
     << e.traces.size() << " usable runs (" << nominal_runs << " fault-free, " << faulty_runs
     << " faulty), simulated in " << FormatNumber(e.execution.wall_s) << " s on " << threads << " threads. "
     << "Old values: " << old_source << ".\n\n";
  if (flagged > 0)
    md << "**" << flagged << " estimate(s) flagged** (at a bound of the fit's search interval, or without a "
       << "covariance / interval, or not usable: see flags); "
       << (o.accept_bounded ? "written anyway (--accept-bounded).\n\n"
                            : "the calibration file keeps their old values (--accept-bounded writes them).\n\n");
  md << "| parameter | unit | old | estimate | 95% interval | flags | new (file) | solver |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  nlohmann::json js;
  js["study"] = study_path;
  js["old_values"] = old_source;
  js["accept_bounded"] = o.accept_bounded;
  js["flagged"] = flagged;
  js["kept_old"] = kept;
  js["runs"] = {{"usable", e.traces.size()}, {"fault_free", nominal_runs}, {"faulty", faulty_runs}};
  js["targets"] = {{"quantile", o.quantile}, {"nominal_vital", o.nominal_vital},
                   {"false_alarms_per_hour", o.false_alarms_per_hour}, {"fit", o.fit}};
  std::vector<ParameterChange> changes;
  for (const ParameterRow& r : rows) {
    const std::string flags = r.Flags();
    md << "| " << r.name << " | " << r.unit << " | " << FormatNumber(r.old_value) << " | "
       << (r.fitted ? FormatNumber(r.estimate) : "–") << " | " << IntervalText(r.uncertainty) << " | "
       << (flags.empty() ? "–" : "**" + flags + "**") << " | " << FormatNumber(r.new_value)
       << (r.fitted && !r.written ? " (old kept)" : "") << " | " << r.summary << " |\n";
    js["parameters"].push_back({{"name", r.name}, {"unit", r.unit}, {"old", JsonNumber(r.old_value)},
                                {"estimate", JsonNumber(r.estimate)}, {"new", JsonNumber(r.new_value)},
                                {"fitted", r.fitted}, {"written", r.written},
                                {"flags", {{"at_bound", r.fit.at_bound}, {"no_covariance", r.fit.no_covariance},
                                           {"usable", r.fit.usable}, {"text", flags}}},
                                {"uncertainty", {{"method", r.uncertainty.method},
                                                 {"std_error", JsonNumber(r.uncertainty.std_error)},
                                                 {"lower", JsonNumber(r.uncertainty.lower)},
                                                 {"upper", JsonNumber(r.uncertainty.upper)},
                                                 {"replicates", r.uncertainty.replicates}}},
                                {"solver", r.summary}});
    changes.push_back({r.name, r.unit, r.old_value, r.new_value, r.written && r.fit.Trusted() ? "" : r.Decision()});
  }
  md << "\nold: the value in force before calibration (" << old_source << "); new: the value " << o.out_path
     << " holds. Gaussian vitals use the normalised form V = 1 − exp(−x²/2σ²) once a σ is written.\n";
  md << "\n" << provenance.ToMarkdown();
  js["provenance"] = provenance.ToJson();
  WriteFileAtomically(o.report_dir + "/summary.md", md.str());
  WriteJsonAtomically(o.report_dir + "/summary.json", js);
  if (!quiet) {
    std::cout << md.str() << "\n"
              << FormatParameterChanges("calibrate: old (" + old_source + ") → new (" + o.out_path + "):", changes);
  }
  for (const ParameterRow& r : rows)
    if (r.fitted && !r.fit.Trusted())
      std::fprintf(stderr, "calibrate: warning: %s: %s\n", r.name.c_str(), r.Decision().c_str());
  std::cout << "calibrate: wrote " << o.out_path << " and " << o.report_dir << "/summary.{md,json}\n";
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the vital sigmas (Ceres, robust), the logistic k and x0 (Ceres, Bernoulli ML) and every residual "
      "channel's detector constants (c, kappa, filter cut-offs, terrain gains, CUSUM, static level; to a "
      "false-alarm budget per hour) to the nominal runs of a study; writes a calibration.yaml that run, "
      "reproduce, montecarlo --config and tune --config accept");
  AddStudySelectionOptions(cmd, o->study, "Study file (montecarlo format): fault-free groups give the nominal samples, wheel-fault groups the degraded samples of the logistic fit");
  cmd->add_option("--out", o->out_path, "Calibration file to write")->capture_default_str();
  cmd->add_option("--report", o->report_dir, "Report directory (default results/calibration)");
  cmd->add_option("--traces", o->traces_dir,
                  "Keep every run's trace in this directory (one file per run, written as it finishes) and read "
                  "the runs stored there under the same configuration instead of simulating them again");
  cmd->add_option("--quantile", o->quantile, "q: fraction of nominal samples with each Gaussian vital <= v_nom")
      ->capture_default_str()->check(CLI::Range(0.5, 0.9999));
  cmd->add_option("--nominal-vital", o->nominal_vital, "v_nom: the vital level at the q-quantile")
      ->capture_default_str()->check(CLI::Range(1e-4, 0.9));
  cmd->add_option("--fit", o->fit,
                  "What to fit: all, vitals (sigmas, k, x0) or detector (every channel's c, kappa, filter cut-offs, "
                  "terrain gains, CUSUM drift and threshold, static level); what is not fitted keeps its old value")
      ->capture_default_str()->check(CLI::IsMember({"all", "vitals", "detector"}));
  cmd->add_option("--false-alarms-per-hour", o->false_alarms_per_hour,
                  "B: the detector's false-alarm budget per hour of nominal driving, for the whole monitor, split "
                  "across the channels in proportion to their number (calibration/detector_fit.h)")
      ->capture_default_str()->check(CLI::Range(1e-6, 1e3));
  cmd->add_flag("--terrain-blind", o->terrain_blind,
                "Fit the detector without the terrain factor (terrain gains 0): the terrain-blind threshold the "
                "terrain-aware one is compared with");
  cmd->add_option("--bootstrap", o->bootstrap, "bootstrap replicates for the intervals (0 = none)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--logistic-stride", o->logistic_stride, "use every n-th sample in the logistic fit")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_flag("--accept-bounded", o->accept_bounded,
               "Write estimates that ended on a bound of their fit or have no covariance/interval to the "
               "calibration file (default: flag them and keep the old value)");
  cmd->add_flag("--force", o->force, "Overwrite an existing calibration file / report directory");
  cmd->callback([o, cmd]() { Calibrate(*o, *cmd); });
}

}  // namespace roverhm
