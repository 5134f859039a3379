#include "studies/monitor/monitor_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

#include "core/config/yaml_reader.h"
#include "mission/telemetry_runner.h"
#include "studies/io/finite_output.h"
#include "studies/io/telemetry_input.h"
#include "studies/io/atomic_file.h"
#include "studies/io/directory_lock.h"
#include "studies/io/exit_codes.h"
#include "studies/io/number_format.h"
#include "studies/io/progress.h"
#include "studies/io/provenance.h"
#include "studies/plot/gnuplot.h"
#include "studies/run/run_outputs.h"
#include "studies/run/run_report.h"

namespace roverhm {

namespace {

struct MonitorFlags {
  std::string log_path;
  std::vector<std::string> config_paths;
  std::optional<std::string> observer;
  std::string out_dir = "out/monitor";
  bool force = false;
  bool quiet = false;
};

plot::Series Line(const std::string& label, const std::vector<double>& x, std::vector<double> y,
                  const std::string& color, bool dashed = false) {
  plot::Series s;
  s.label = label;
  s.x = x;
  s.y = std::move(y);
  s.color = color;
  s.dashed = dashed;
  s.points = false;
  return s;
}

void MarkOnsetAndFirstAlarm(const RunResult& r, const DetectionResult& d, plot::Panel& p) {
  if (r.fault_onset_s) {
    plot::Marker m;
    m.x = *r.fault_onset_s;
    m.label = "stated fault onset";
    m.color = "#000000";
    p.markers.push_back(m);
  }
  if (d.any_alarm) {
    plot::Marker m;
    m.x = d.first_alarm_s;
    char b[64];
    std::snprintf(b, sizeof b, "first adaptive alarm %.2f s", d.first_alarm_s);
    m.label = b;
    m.color = "#d62728";
    m.dash_type = 3;
    p.markers.push_back(m);
  } else {
    p.notes.push_back("no adaptive alarm");
  }
}

// Heading and velocity residuals against their thresholds, the actuator residuals as
// max |R|/ΔR_tol per family (an alarm where it exceeds 1), the health H and the observer's soil.
void RenderMonitorFigure(const RunResult& r, const std::string& stem, const std::string& title) {
  const TimeSeries& s = r.series;
  const auto t = s.Column(Signal::kTime);
  plot::Figure f;
  f.title = title;
  f.columns = 2;
  f.panel_width_px = 720;
  f.panel_height_px = 420;
  const double deg = 180.0 / M_PI;
  const struct {
    Signal residual, threshold, fixed;
    double scale;
    const char* name;
    const char* unit;
    ResidualFamily family;
  } paper[] = {{Signal::kHeadingResidual, Signal::kHeadingThreshold, Signal::kHeadingStaticThreshold, deg,
                "heading", "deg", ResidualFamily::kHeading},
               {Signal::kVelocityResidual, Signal::kVelocityThreshold, Signal::kVelocityStaticThreshold, 1.0,
                "velocity", "m/s", ResidualFamily::kVelocity}};
  for (const auto& q : paper) {
    plot::Panel p;
    p.title = std::string(q.name) + " residual";
    p.x_label = "t [s]";
    p.y_label = "|" + ColumnName(q.residual) + "| [" + q.unit + "]";
    auto res = s.Column(q.residual), thr = s.Column(q.threshold), fix = s.Column(q.fixed);
    for (auto* v : {&res, &thr, &fix})
      for (double& x : *v) x = std::abs(x) * q.scale;
    double level = 0.0, data_max = 0.0;
    for (double v : fix) if (std::isfinite(v)) level = std::max(level, v);
    for (double v : res) if (std::isfinite(v)) data_max = std::max(data_max, v);
    p.series.push_back(Line("|R|", t, res, "#1f77b4"));
    p.series.push_back(Line("adaptive threshold", t, thr, "#d62728"));
    p.series.push_back(Line("static threshold", t, fix, "#7f7f7f", true));
    p.y_min = 0.0;
    if (level > 0 && data_max > 8 * level) {
      p.y_max = 8 * level;
      p.mark_clipped = true;
    }
    MarkOnsetAndFirstAlarm(r, r.detection.of(q.family).adaptive, p);
    f.panels.push_back(p);
  }
  plot::Panel act;
  act.title = "actuator residuals: max over channels of |R| / adaptive threshold";
  act.x_label = "t [s]";
  act.y_label = "|R| / threshold";
  const char* colors[] = {"#1f77b4", "#2ca02c", "#9467bd"};
  int ci = 0;
  for (ResidualFamily fam : kResidualFamilies) {
    if (!IsActuatorFamily(fam)) continue;
    std::vector<double> ratio(t.size(), 0.0);
    for (int i = 0; i < ChannelCount(fam); ++i) {
      const ResidualSignals cols = ResidualSignalsOf(ChannelIndex(fam, i));
      const auto res = cols.wheel < 0 ? s.Column(cols.residual) : s.Column(ColumnName(cols.residual, cols.wheel));
      const auto thr = cols.wheel < 0 ? s.Column(cols.threshold) : s.Column(ColumnName(cols.threshold, cols.wheel));
      for (size_t k = 0; k < t.size(); ++k)
        if (thr[k] > 0) ratio[k] = std::max(ratio[k], std::abs(res[k]) / thr[k]);
    }
    act.series.push_back(Line(ToString(fam), t, ratio, colors[ci++ % 3]));
  }
  act.series.push_back(Line("alarm level", t, std::vector<double>(t.size(), 1.0), "#d62728", true));
  act.y_min = 0.0;
  act.y_max = 4.0;
  act.mark_clipped = true;
  MarkOnsetAndFirstAlarm(r, r.detection.any.adaptive, act);
  f.panels.push_back(act);
  plot::Panel h;
  h.title = "health";
  h.x_label = "t [s]";
  h.y_label = "H";
  h.series.push_back(Line("H (filtered)", t, s.Column(Signal::kHealth), "#1f77b4"));
  h.series.push_back(Line("H_raw", t, s.Column(Signal::kHealthRaw), "#aec7e8", true));
  h.y_min = 0.0;
  h.y_max = 1.05;
  MarkOnsetAndFirstAlarm(r, r.detection.any.adaptive, h);
  f.panels.push_back(h);
  // The soil the observer runs on: its online estimate (observer.soil.estimate) or its fixed
  // soil, μ̂_max and Ĉ_rr (docs/model.md §2.12).
  plot::Panel soil;
  soil.title = "observer soil: peak friction and rolling resistance";
  soil.x_label = "t [s]";
  soil.y_label = "coefficient";
  soil.series.push_back(Line("peak friction", t, s.Column(Signal::kObserverPeakFriction), "#1f77b4"));
  soil.series.push_back(Line("rolling resistance", t, s.Column(Signal::kObserverRollingResistance), "#2ca02c"));
  soil.y_min = 0.0;
  MarkOnsetAndFirstAlarm(r, r.detection.any.adaptive, soil);
  f.panels.push_back(soil);
  const plot::RenderReport rr = plot::RenderFigure(f, stem);
  if (!rr.ok) std::fprintf(stderr, "monitor: figure not rendered: %s\n", rr.message.c_str());
}

nlohmann::json LogJson(const TelemetryLog& log, const TelemetryInput& input, const TelemetryRunResult& tr,
                       const RunConfig& c, const LogSection& section) {
  const LogGrid& g = log.grid;
  nlohmann::json j;
  j["source"] = log.source;
  j["format"] = ToString(input.format);
  j["bag"] = BagInputJson(input, section);
  j["rows"] = log.t_s.size();
  j["t0_s"] = log.t0_s;
  j["t_end_s"] = log.t_s.back();
  j["samples"] = g.Samples();
  j["period_s"] = log.period_s;
  j["log_period_s"] = g.log_period_s;
  j["configured_period_s"] = section.options.nominal_period_s;
  j["max_timestamp_offset_s"] = g.max_offset_s;
  j["dropped_samples"] = g.dropped_samples;
  j["gap_s"] = section.options.gap_s;
  j["gap_samples"] = g.GapSamples();
  nlohmann::json gaps = nlohmann::json::array();
  for (const LogGap& gap : g.gaps)
    gaps.push_back({{"t_start_s", gap.t_before_s}, {"t_end_s", gap.t_after_s}, {"duration_s", gap.DurationS()},
                    {"row_before", gap.row_before}, {"first_sample", gap.first_sample}, {"samples", gap.samples}});
  j["gaps"] = gaps;
  j["reconverge_s"] = section.options.reconverge_s;
  j["blanked_samples"] = g.BlankedSamples();
  j["blanked_s"] = static_cast<double>(g.BlankedSamples()) * g.period_s;
  nlohmann::json blanks = nlohmann::json::array();
  for (const LogBlank& b : g.blanks)
    blanks.push_back({{"t_start_s", b.t_start_s}, {"t_resume_s", b.t_resume_s},
                      {"duration_s", static_cast<double>(b.Samples()) * g.period_s}, {"first_sample", b.first_sample},
                      {"resume_sample", b.resume_sample}, {"samples", b.Samples()}, {"gaps", b.gaps},
                      {"resumed", b.resumed}});
  j["blanked"] = blanks;
  j["held_samples"] = tr.held_samples;
  j["heading_command_logged"] = log.has_heading_command;
  j["velocity_command_logged"] = log.has_velocity_command;
  j["observer"] = ToString(c.observer);
  j["warnings"] = log.warnings;
  return j;
}

void Execute(const MonitorFlags& flags, const CLI::App& cmd) {
  LogSection section;
  RunConfig config = ResolveMonitorConfig(flags.config_paths, section);
  if (flags.observer) config.observer = ParseObserverMode(*flags.observer, "--observer");
  if (config.observer == ObserverMode::kNone)
    throw std::invalid_argument("--observer none: the monitor needs an observer (closed_loop|open_loop)");
  const TelemetryInput input = LoadTelemetryInput(flags.log_path, section);
  TelemetryLog log = ReadTelemetryLog(input.series, input.map, section.options, flags.log_path);
  log.warnings.insert(log.warnings.begin(), input.warnings.begin(), input.warnings.end());
  CheckOnsetInLog(config, log);
  for (const std::string& w : log.warnings) std::fprintf(stderr, "monitor: warning: %s\n", w.c_str());
  DirectoryLock lock("--out", flags.out_dir);
  RemoveStaleTemporaries(flags.out_dir);
  PrepareOutputDirectory(flags.out_dir, flags.force);

  const double span = log.t_s.back() - log.t0_s;
  ProgressReporter progress("monitoring", span, "s of log", !flags.quiet);
  RunOptions ro;
  ro.progress = [&](double t, double) { progress.Update(t - log.t0_s); };
  const TelemetryRunResult tr = MonitorTelemetry(config, log, ro);
  progress.Finish();
  const RunResult& r = tr.run;
  config.sample_period_s = log.period_s;  // the period the monitor ran at, in summary.json

  // Checked before anything is written (the rover block keeps its NaN for unlogged columns).
  RequireFiniteComputedColumns(r.series, "monitor");
  Provenance provenance{"monitor", {}};
  provenance.AddPresets(config);
  provenance.Add("log", flags.log_path);
  for (const std::string& path : flags.config_paths) provenance.Add("file", path);
  provenance.AddFlags(cmd);
  nlohmann::json summary = SummaryJson(r, config, provenance);
  summary["log"] = LogJson(log, input, tr, config, section);
  RequireFiniteJson(summary, flags.out_dir + "/summary.json");
  WriteFileAtomically(flags.out_dir + "/timeseries.csv", r.series.ToCsv());
  WriteJsonAtomically(flags.out_dir + "/summary.json", summary);
  RenderMonitorFigure(r, flags.out_dir + "/monitor",
                      "roverhm monitor " + flags.log_path + " (" + ToString(config.observer) + " observer)");

  if (input.format == LogFormat::kRosBag) {
    const MergedTelemetry& b = input.bag;
    std::printf("bag: rows = the messages of the %s topic (%s times, %s frame); %ld leading and %ld trailing "
                "rows left out, %zu gaps of other topics\n",
                ToString(section.topics.clock), ToString(section.topics.stamp), ToString(section.topics.frame),
                b.skipped_leading_rows, b.removed_trailing_rows, b.stream_gaps.size());
    for (const StreamGap& g : b.stream_gaps)
      std::printf("  %s: no message from %.3f s to %.3f s (%ld rows left out)\n", g.stream.c_str(), g.t_before_s,
                  g.t_after_s, g.rows_removed);
  }
  std::printf("log: %zu rows, %.3f s to %.3f s, period %.4f s; %ld dropped samples (bridged by holding "
              "the last row), %zu gaps longer than %g s (%ld samples)\n",
              log.t_s.size(), log.t0_s, log.t_s.back(), log.period_s, log.grid.dropped_samples,
              log.grid.gaps.size(), section.options.gap_s, log.grid.GapSamples());
  for (const LogGap& g : log.grid.gaps)
    std::printf("  gap: %.3f s to %.3f s (%.3f s, %ld samples) after row %ld\n", g.t_before_s, g.t_after_s,
                g.DurationS(), g.samples, g.row_before);
  for (const LogBlank& b : log.grid.blanks) {
    std::printf("  monitor blanked: %.3f s to %.3f s (%ld samples, %ld gap%s)", b.t_start_s, b.t_resume_s,
                b.Samples(), b.gaps, b.gaps == 1 ? "" : "s");
    if (b.resumed) std::printf(", resumed %g s after the row after the gap (log.reconverge_s)\n", section.options.reconverge_s);
    else std::printf(", to the end of the log\n");
  }
  std::printf("observer: %s; outcome: %s\n", ToString(config.observer), r.BriefReport().c_str());
  std::printf("%s", FormatMonitorVerdict(r, config).c_str());
  std::printf("health: min %.3f at t = %.2f s\n", r.health_min, r.health_min_time_s);
  std::printf("wrote %s/timeseries.csv, %s/summary.json and %s/monitor.png\n", flags.out_dir.c_str(),
              flags.out_dir.c_str(), flags.out_dir.c_str());
  if (!r.ok())
    throw WorkFailedError("monitor: the solver failed (" + r.BriefReport() + "); " + flags.out_dir +
                          "/ holds the series up to the failure");
}

}  // namespace

RunConfig ResolveMonitorConfig(const std::vector<std::string>& config_paths, LogSection& log) {
  RunConfig c;
  for (const std::string& path : config_paths) {
    YamlMap root = YamlMap::LoadFile(path);
    ReadLogSection(root, log);
    ReadRunConfig(root, c, /*complete=*/false);
  }
  c.ValidateFields();
  log.options.nominal_period_s = c.sample_period_s;
  log.options.waypoint_count = static_cast<int>(c.mission.waypoints.size());
  log.options.Validate();
  return c;
}

void CheckOnsetInLog(const RunConfig& config, const TelemetryLog& log) {
  for (size_t i = 0; i < config.faults.size(); ++i) {
    const FaultSpec& f = config.faults[i];
    if (f.type == FaultType::kNone) continue;
    const double t_end = log.t_s.back();
    if (f.onset_s >= log.t0_s && f.onset_s <= t_end) continue;
    std::ostringstream os;
    os.precision(12);
    os << "faults[" << i << "].onset_s = " << f.onset_s << " is outside the log's time span [" << log.t0_s
       << ", " << t_end << "] s of " << log.source << " (the onset is a time of the log's own clock";
    if (log.t0_s != 0) os << "; " << f.onset_s << " s after its first row is t = " << log.t0_s + f.onset_s << " s";
    os << ")";
    throw std::invalid_argument(os.str());
  }
}

void AddMonitorCommand(CLI::App& app) {
  auto flags = std::make_shared<MonitorFlags>();
  CLI::App* cmd = app.add_subcommand(
      "monitor", "The health monitor on recorded telemetry: LOG.csv|BAG.bag [CONFIG...] (README \"Monitoring recorded telemetry\")");
  cmd->add_option("log", flags->log_path,
                  "Telemetry log: CSV (the timeseries.csv of `run` is one) or a ROS 1 bag (mapped by log.topics)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("config", flags->config_paths,
                  "YAML run configurations (observer rover, mission, monitor) applied in order; a "
                  "`log:` section maps column names and units (CSV) or topics (bag)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--observer", flags->observer, "Observer mode: closed_loop|open_loop (default: the config's)")
      ->check(CLI::IsMember({"closed_loop", "open_loop"}));
  cmd->add_option("--out", flags->out_dir, "Output directory")->capture_default_str();
  cmd->add_flag("--force", flags->force, "Overwrite a non-empty output directory");
  cmd->add_flag("--quiet", flags->quiet, "No progress output");
  cmd->callback([flags, cmd]() { Execute(*flags, *cmd); });
}

}  // namespace roverhm
