#include "studies/calibrate/identify_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "calibration/observer_identification.h"
#include "studies/io/finite_output.h"
#include "studies/io/atomic_file.h"
#include "studies/io/provenance.h"
#include "studies/io/exit_codes.h"
#include "studies/io/number_format.h"
#include "studies/io/telemetry_input.h"
#include "studies/monitor/monitor_command.h"

namespace roverhm {

namespace {

namespace fs = std::filesystem;

struct IdentifyOptions {
  std::string log_path, config_path, out_path = "observer.yaml", report_path;
  double duration_s = 0.0;
  std::vector<std::string> fit = {"mass", "resistance", "torque", "friction"};
  ObserverIdentificationOptions id;
  bool force = false;
  bool quiet = false;
};


void Identify(IdentifyOptions o, const CLI::App& cmd) {
  // The config's `log:` section (column names, units, gap limits) is read as `monitor` reads it.
  LogSection section;
  const RunConfig config =
      ResolveMonitorConfig(o.config_path.empty() ? std::vector<std::string>{} : std::vector<std::string>{o.config_path},
                           section);
  Provenance provenance{cmd.get_name(), {}};
  provenance.AddPresets(config);
  provenance.Add("log", o.log_path);
  provenance.Add("file", o.config_path);
  provenance.AddFlags(cmd);
  // Output paths first: a wrong --out must not wait for the fit.
  CheckOutputFile("--out", o.out_path, o.force);
  if (!o.report_path.empty()) CheckOutputDirectory("--report", o.report_path);
  o.id.fit_mass = o.id.fit_resistance = o.id.fit_torque = o.id.fit_friction = false;
  for (const std::string& f : o.fit) {
    if (f == "mass") o.id.fit_mass = true;
    else if (f == "resistance") o.id.fit_resistance = true;
    else if (f == "torque") o.id.fit_torque = true;
    else if (f == "friction") o.id.fit_friction = true;
    else throw std::invalid_argument("--fit: unknown factor '" + f + "' (allowed: mass, resistance, torque, friction)");
  }
  o.id.speed_noise_m_s = config.sensors.speed_noise_m_s;
  o.id.yaw_rate_noise_rad_s = config.sensors.yaw_rate_noise_rad_s;
  const TelemetryInput input = LoadTelemetryInput(o.log_path, section);
  for (const std::string& w : input.warnings) std::fprintf(stderr, "identify: warning: %s\n", w.c_str());
  const DriveLog log = DriveLogFromSeries(input.series, input.map, section.options, o.duration_s, o.log_path);
  long held = 0;
  for (size_t k = 0; k < log.t_s.size(); ++k) held += !log.Measured(k);
  std::fprintf(stderr, "identify: %zu samples (%.1f s, period %g s, %ld held) from %s\n", log.t_s.size(),
               log.t_s.back() - log.t_s.front(), log.sample_period_s, held, o.log_path.c_str());
  // Progress: one line per solver iteration (each costs 2 simulations per fitted factor).
  const auto start = std::chrono::steady_clock::now();
  o.id.progress = [&](int iteration, double cost) {
    if (o.quiet) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "identify: iteration %d of at most %d, cost %.6g, %.0f s\n", iteration,
                 o.id.max_iterations, cost, s);
  };
  ObserverIdentification id;
  try {
    id = IdentifyObserver(log, config, o.id);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("drive log", 0) != 0) throw;  // about the config or the options
    throw std::invalid_argument(o.log_path + ": " + what);
  }

  std::ostringstream md;
  md << "# Observer identification: " << o.log_path << "\n\n" << id.samples << " samples; "
     << id.summary.BriefReport() << "\n\nVerdict: " << id.verdict << "\n\n| factor | identified (× current model) | 95% interval | observer mismatch after |\n"
     << "|---|---|---|---|\n";
  const double after[4] = {id.mismatch.mass_scale, id.mismatch.motor_resistance_scale,
                           id.mismatch.motor_torque_scale, id.mismatch.friction_scale};
  nlohmann::json js;
  for (size_t i = 0; i < id.factors.size(); ++i) {
    const IdentifiedFactor& f = id.factors[i];
    // An interval exists only for a fitted factor with a covariance: else "–" and null.
    const bool interval = f.fitted && std::isfinite(f.uncertainty.lower) && std::isfinite(f.uncertainty.upper);
    md << "| " << f.name << " | " << (f.fitted ? FormatNumber(f.value) : "not fitted") << " | "
       << (interval ? "[" + FormatNumber(f.uncertainty.lower) + ", " + FormatNumber(f.uncertainty.upper) + "]" : "–") << " | "
       << FormatNumber(after[i]) << " |\n";
    js["factors"].push_back({{"name", f.name}, {"fitted", f.fitted}, {"value", f.value},
                             {"lower", interval ? nlohmann::json(f.uncertainty.lower) : nlohmann::json()},
                             {"upper", interval ? nlohmann::json(f.uncertainty.upper) : nlohmann::json()},
                             {"mismatch_after", after[i]}});
  }
  md << "\nRMS simulated − logged: speed " << FormatNumber(id.rms_speed_before_m_s) << " → " << FormatNumber(id.rms_speed_after_m_s)
     << " m/s, yaw rate " << FormatNumber(id.rms_yaw_rate_before_rad_s) << " → " << FormatNumber(id.rms_yaw_rate_after_rad_s) << " rad/s\n";
  js["rms"] = {{"speed_before_m_s", id.rms_speed_before_m_s}, {"speed_after_m_s", id.rms_speed_after_m_s},
               {"yaw_rate_before_rad_s", id.rms_yaw_rate_before_rad_s}, {"yaw_rate_after_rad_s", id.rms_yaw_rate_after_rad_s}};
  js["solver"] = id.summary.BriefReport();
  js["identified"] = id.identified;
  js["verdict"] = id.verdict;

  std::ostringstream y;
  y << "# roverhm identify " << o.log_path << (o.config_path.empty() ? "" : " " + o.config_path) << "\n"
    << "# " << provenance.ToLine() << "\n";
  for (const IdentifiedFactor& f : id.factors)
    if (f.fitted && std::isfinite(f.uncertainty.lower) && std::isfinite(f.uncertainty.upper))
      y << "#   " << f.name << " x " << FormatNumber(f.value) << "  95% [" << FormatNumber(f.uncertainty.lower) << ", "
        << FormatNumber(f.uncertainty.upper) << "]\n";
  y << "# " << id.summary.BriefReport() << "\n# " << id.verdict << "\n"
    << "observer:\n  mismatch:\n    mass_scale: " << std::setprecision(17) << id.mismatch.mass_scale
    << "\n    motor_resistance_scale: " << id.mismatch.motor_resistance_scale
    << "\n    motor_torque_scale: " << id.mismatch.motor_torque_scale
    << "\n    friction_scale: " << id.mismatch.friction_scale << "\n";
  if (fs::path(o.out_path).has_parent_path()) fs::create_directories(fs::path(o.out_path).parent_path());
  WriteFileAtomically(o.out_path, y.str());
  if (!o.report_path.empty()) {
    fs::create_directories(o.report_path);
    js["provenance"] = provenance.ToJson();
    WriteFileAtomically(o.report_path + "/summary.md", md.str() + "\n" + provenance.ToMarkdown());
    WriteJsonAtomically(o.report_path + "/summary.json", js);
  }
  std::cout << md.str() << "identify: wrote " << o.out_path << "\n";
  if (!id.identified)
    throw WorkFailedError("identify: " + o.log_path + ": " + id.verdict + " (" + o.out_path +
                          " written for inspection, do not use it as a calibration)");
}

}  // namespace

void AddIdentifyCommand(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Observer identification: fit the observer's model-error factors (mass, motor R, Kt, friction) to "
      "a nominal telemetry log with Ceres; writes an observer.yaml overlay");
  std::string columns;
  for (Signal c : kDriveLogSignals) columns += (columns.empty() ? "" : ", ") + ColumnName(c);
  cmd->add_option("log", o->log_path, "Telemetry CSV (timeseries.csv layout: " + columns + "; " +
                  ColumnName(Signal::kX) + ", " + ColumnName(Signal::kY) + ", " +
                  ColumnName(Signal::kYaw) + " of the first row give the start pose) or a ROS 1 bag "
                  "(mapped by the config's log.topics)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("config", o->config_path, "Run config of the logged rover: terrain, rover, the observer's current mismatch")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out_path, "Overlay to write")->capture_default_str();
  cmd->add_option("--report", o->report_path, "Directory for summary.md / summary.json");
  cmd->add_option("--duration", o->duration_s, "Use only the first S seconds of the log (0 = all)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--fit", o->fit, "Factors to fit: mass, resistance, torque, friction")->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--lower", o->id.scale_lower, "Lower bound of every factor")->capture_default_str();
  cmd->add_option("--upper", o->id.scale_upper, "Upper bound of every factor")->capture_default_str();
  cmd->add_option("--max-iterations", o->id.max_iterations, "Ceres iterations")->capture_default_str();
  cmd->add_flag("--force", o->force, "Overwrite an existing output file");
  cmd->add_flag("--quiet", o->quiet, "No progress output");
  cmd->callback([o, cmd]() { Identify(*o, *cmd); });
}

}  // namespace roverhm
