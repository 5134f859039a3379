#include "studies/calibrate/calibrate_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "calibration/threshold_constant_fit.h"
#include "calibration/vital_fit.h"
#include "core/faults/fault.h"
#include "core/monitor/monitor_yaml.h"
#include "studies/calibrate/ensemble.h"
#include "studies/montecarlo/study_options.h"
#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"
#include "studies/run/run_outputs.h"

namespace roverhm {

namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  StudySelection study;
  std::string out_path = "calibration.yaml";
  std::string report_dir;  // default: results/calibration
  bool force = false;
  double quantile = 0.95, nominal_vital = 0.1;
  double margin = 0.1, c_quantile = 1.0;
  int bootstrap = 200;
  int logistic_stride = 10;
};

struct ParameterRow {
  ParameterRow(std::string n, std::string u, double s) : name(std::move(n)), unit(std::move(u)), start(s) {}
  std::string name, unit;
  double start = NAN, value = NAN;
  Uncertainty uncertainty;
  std::string summary;
};


std::string IntervalText(const Uncertainty& u) {
  if (u.method == "none" || std::isnan(u.lower)) return "– (" + u.method + ")";
  return "[" + FormatNumber(u.lower) + ", " + FormatNumber(u.upper) + "] (" + u.method +
         (u.replicates ? ", " + std::to_string(u.replicates) + " replicates" : std::string()) + ")";
}

void Calibrate(CalibrateOptions o) {
  StudySpec spec = o.study.Load();
  const int threads = o.study.Threads();
  const bool quiet = o.study.quiet, quick = o.study.quick;
  const std::string& study_path = o.study.study_path;
  if (o.report_dir.empty()) o.report_dir = "results/calibration";
  CheckOutputFile("--out", o.out_path, o.force);  // before the ensemble, not after it
  PrepareOutputDirectory(o.report_dir, o.force);
  const HealthMonitorParams start = spec.CommonMonitor("calibrate");

  StudyExecutionOptions eo;
  eo.threads = threads;
  eo.progress = !quiet;
  eo.label = "calibrate";
  const Ensemble e = RunEnsemble(spec, eo);
  long nominal_runs = 0, faulty_runs = 0;
  for (const RunTrace& t : e.traces) (t.fault_free() ? nominal_runs : faulty_runs)++;
  std::fprintf(stderr, "calibrate: %zu runs simulated (%zu usable: %ld fault-free, %ld faulty) in %.1f s\n",
               e.records.size(), e.traces.size(), nominal_runs, faulty_runs, e.execution.wall_s);
  if (e.traces.empty()) throw std::runtime_error("calibrate: no usable run in the ensemble");

  HealthMonitorParams cal = start;
  std::vector<ParameterRow> rows;

  // σ of the three Gaussian vitals.
  GaussianVitalFitOptions go;
  go.quantile = o.quantile;
  go.nominal_vital = o.nominal_vital;
  go.bootstrap_replicates = o.bootstrap;
  go.seed = spec.seed;
  const GaussianVitalsCalibration gv = CalibrateGaussianVitals(e.traces, cal.vitals, go);
  const struct {
    const char* name;
    const char* unit;
    double start;
    const GaussianVitalFit& fit;
  } sigmas[] = {{"vitals.sigma_accel", "m/s^2", start.vitals.sigma_accel, gv.accel},
                {"vitals.sigma_heading_rate", "rad/s", start.vitals.sigma_heading_rate, gv.heading_rate},
                {"vitals.sigma_voltage_rate", "V/s", start.vitals.sigma_voltage_rate, gv.voltage_rate}};
  cal.vitals = gv.vitals;
  for (const auto& s : sigmas) {
    ParameterRow row{s.name, s.unit, s.start};
    row.value = s.fit.sigma;
    row.uncertainty = s.fit.sigma_uncertainty;
    row.summary = s.fit.summary.BriefReport() + "; " + std::to_string(s.fit.inliers) + "/" +
                  std::to_string(s.fit.samples) + " samples inliers";
    rows.push_back(row);
  }

  // k, x0 of the logistic distance-rate vital.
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
      rk.value = rk.start;
      rx.value = rx.start;
      rk.summary = rx.summary = "not fitted: the study has no wheel-fault runs (degraded samples); start value kept";
    } else {
      const LogisticVitalFit f = FitLogisticVital(x, y);
      cal.vitals.k_distance_rate = rk.value = f.k;
      cal.vitals.x0_distance_rate_m_s = rx.value = f.x0;
      rk.uncertainty = f.k_uncertainty;
      rx.uncertainty = f.x0_uncertainty;
      rk.summary = rx.summary = f.summary.BriefReport() + "; " + std::to_string(f.samples) + " samples (" +
                                std::to_string(f.degraded_samples) + " degraded, every " +
                                std::to_string(o.logistic_stride) + "th)";
    }
    rows.push_back(rk);
    rows.push_back(rx);
  }

  // c of each residual, with the calibrated vitals' health.
  ThresholdConstantFitOptions co;
  co.margin = o.margin;
  co.quantile = o.c_quantile;
  co.bootstrap_replicates = o.bootstrap;
  co.seed = spec.seed;
  for (ResidualChannel r : {ResidualChannel::kHeading, ResidualChannel::kVelocity}) {
    double& c = r == ResidualChannel::kHeading ? cal.heading_threshold.c : cal.velocity_threshold.c;
    ParameterRow row{std::string(ToString(r)) + "_threshold.c", r == ResidualChannel::kHeading ? "rad" : "m/s", c};
    const ThresholdConstantFit f = FitThresholdConstant(e.traces, cal, r, co);
    c = row.value = f.c;
    row.uncertainty = f.c_uncertainty;
    char cov[64];
    std::snprintf(cov, sizeof cov, "; coverage %.4f of %ld samples", f.coverage, f.samples);
    row.summary = f.summary.BriefReport() + cov;
    rows.push_back(row);
  }
  cal.Validate();

  // Calibration file: a run-config overlay with the monitor section.
  std::ostringstream y;
  y << "# roverhm calibrate " << study_path << (quick ? " --quick" : "") << ": "
    << e.traces.size() << " runs (" << nominal_runs << " fault-free, " << faulty_runs << " faulty)\n"
    << "# Targets: " << o.quantile * 100 << "% of nominal samples with each Gaussian vital <= " << o.nominal_vital
    << "; nominal |R| <= threshold / (1 + " << o.margin << ") on " << o.c_quantile * 100 << "% of samples.\n";
  for (const ParameterRow& r : rows)
    y << "#   " << r.name << " = " << FormatNumber(r.value) << " " << r.unit << "  95% " << IntervalText(r.uncertainty)
      << "  (start " << FormatNumber(r.start) << ")\n";
  y << "# Use: roverhm run FILE | roverhm reproduce FILE | roverhm montecarlo STUDY --config FILE\n";
  y << "monitor:\n" << WriteHealthMonitorParams(cal, 2);
  if (fs::path(o.out_path).has_parent_path()) fs::create_directories(fs::path(o.out_path).parent_path());
  WriteFileAtomically(o.out_path, y.str());

  // Report.
  std::ostringstream md;
  md << "# Calibration: " << study_path << (quick ? " (--quick)" : "") << "\n\n"
     << e.traces.size() << " usable runs (" << nominal_runs << " fault-free, " << faulty_runs
     << " faulty), simulated in " << FormatNumber(e.execution.wall_s) << " s on " << threads << " threads.\n\n"
     << "| parameter | unit | start | calibrated | 95% interval | solver |\n|---|---|---|---|---|---|\n";
  nlohmann::json js;
  js["study"] = study_path;
  js["runs"] = {{"usable", e.traces.size()}, {"fault_free", nominal_runs}, {"faulty", faulty_runs}};
  js["targets"] = {{"quantile", o.quantile}, {"nominal_vital", o.nominal_vital}, {"margin", o.margin},
                   {"c_quantile", o.c_quantile}};
  for (const ParameterRow& r : rows) {
    md << "| " << r.name << " | " << r.unit << " | " << FormatNumber(r.start) << " | " << FormatNumber(r.value) << " | "
       << IntervalText(r.uncertainty) << " | " << r.summary << " |\n";
    js["parameters"].push_back({{"name", r.name}, {"unit", r.unit}, {"start", JsonNumber(r.start)},
                                {"value", JsonNumber(r.value)},
                                {"uncertainty", {{"method", r.uncertainty.method},
                                                 {"std_error", JsonNumber(r.uncertainty.std_error)},
                                                 {"lower", JsonNumber(r.uncertainty.lower)},
                                                 {"upper", JsonNumber(r.uncertainty.upper)},
                                                 {"replicates", r.uncertainty.replicates}}},
                                {"solver", r.summary}});
  }
  md << "\nGaussian vitals use the normalised form V = 1 − exp(−x²/2σ²) after calibration.\n";
  WriteFileAtomically(o.report_dir + "/summary.md", md.str());
  WriteFileAtomically(o.report_dir + "/summary.json", js.dump(2) + "\n");
  if (!quiet) std::cout << md.str();
  std::cout << "calibrate: wrote " << o.out_path << " and " << o.report_dir << "/summary.{md,json}\n";
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the vital sigmas (Ceres, robust), the logistic k and x0 (Ceres, Bernoulli ML) and the "
      "threshold constants c to the nominal runs of a study; writes a calibration.yaml that run, "
      "reproduce, montecarlo --config and tune --config accept");
  AddStudySelectionOptions(cmd, o->study, "Study file (montecarlo format): fault-free groups give the nominal samples, wheel-fault groups the degraded samples of the logistic fit");
  cmd->add_option("--out", o->out_path, "Calibration file to write")->capture_default_str();
  cmd->add_option("--report", o->report_dir, "Report directory (default results/calibration)");
  cmd->add_option("--quantile", o->quantile, "q: fraction of nominal samples with each Gaussian vital <= v_nom")
      ->capture_default_str()->check(CLI::Range(0.5, 0.9999));
  cmd->add_option("--nominal-vital", o->nominal_vital, "v_nom: the vital level at the q-quantile")
      ->capture_default_str()->check(CLI::Range(1e-4, 0.9));
  cmd->add_option("--margin", o->margin, "m: nominal |R| must stay below threshold/(1+m)")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--c-quantile", o->c_quantile, "fraction of nominal samples the threshold must cover (1 = envelope)")
      ->capture_default_str()->check(CLI::Range(0.5, 1.0));
  cmd->add_option("--bootstrap", o->bootstrap, "bootstrap replicates for the intervals (0 = none)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--logistic-stride", o->logistic_stride, "use every n-th sample in the logistic fit")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_flag("--force", o->force, "Overwrite an existing calibration file / report directory");
  cmd->callback([o]() { Calibrate(*o); });
}

}  // namespace roverhm
