#include "studies/reproduce/reproduce_command.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <utility>

#include "core/guidance/angles.h"
#include "studies/io/finite_output.h"
#include "studies/io/atomic_file.h"
#include "studies/io/exit_codes.h"
#include "studies/io/number_format.h"
#include "studies/plot/gnuplot.h"
#include "studies/run/run_outputs.h"
#include "studies/run/run_report.h"

namespace roverhm {

namespace {

struct ReproduceOptions {
  std::string config_path;
  std::string out_dir = "results/paper";
  int threads = 2;
  bool force = false;
  bool quiet = false;
};

struct Case {
  std::string mission, name, label;
  RunConfig config;
  RunResult result;
};

std::vector<Case> MakeCases(const RunConfig& base) {
  std::vector<Case> cases;
  for (MissionKind kind : {MissionKind::kStraight, MissionKind::kSerpentine}) {
    for (int c = 0; c < 3; ++c) {
      Case k;
      k.mission = ToString(kind);
      k.config = base;
      k.config.mission = MakeMission(kind);
      k.config.faults.clear();
      FaultSpec f;
      f.onset_s = 5.0;
      if (c == 0) {
        k.name = "A";
        k.label = "A: no fault";
      } else if (c == 1) {
        k.name = "B";
        k.label = "B: gyro offset 10 deg at 5 s";
        f.type = FaultType::kGyroOffset;
        f.magnitude = DegToRad(10.0);
        k.config.faults.push_back(f);
      } else {
        k.name = "C";
        k.label = "C: front-left motor failure at 5 s";
        f.type = FaultType::kMotorFailure;
        f.wheel = Wheel::kFrontLeft;
        k.config.faults.push_back(f);
      }
      cases.push_back(std::move(k));
    }
  }
  return cases;
}

plot::Series Line(const std::string& label, std::vector<double> x, std::vector<double> y,
                  const std::string& color, bool dashed = false) {
  plot::Series s;
  s.label = label;
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.dashed = dashed;
  s.points = false;
  return s;
}

std::vector<double> Scaled(std::vector<double> v, double k) {
  for (double& x : v) x *= k;
  return v;
}

// A spike of the heading residual can reach 180 deg while the static threshold is 5 deg: when
// the data exceed kClipRatio static thresholds, the panel's y range stops there and the
// clipped excursions are marked (studies/plot/gnuplot.h), so the thresholds stay readable.
constexpr double kClipRatio = 8.0;

// Vertical lines at the fault onset and at the first alarm of each threshold kind (a note in
// the key when a kind never alarms).
void MarkOnsetAndAlarms(const Case& c, const ResidualDetection& d, plot::Panel& p) {
  if (c.result.fault_onset_s) {
    plot::Marker onset;
    onset.x = *c.result.fault_onset_s;
    onset.label = "fault onset " + FormatSeconds(onset.x);
    onset.color = "#000000";
    onset.dash_type = 2;
    p.markers.push_back(onset);
  }
  const std::pair<const DetectionResult*, const char*> kinds[] = {{&d.adaptive, "adaptive"},
                                                                  {&d.fixed, "static"}};
  for (const auto& [result, name] : kinds) {
    if (!result->any_alarm) {
      p.notes.push_back(std::string("no ") + name + " alarm");
      continue;
    }
    plot::Marker alarm;
    alarm.x = result->first_alarm_s;
    alarm.label = std::string("first ") + name + " alarm " + FormatSeconds(alarm.x);
    alarm.color = result == &d.adaptive ? "#d62728" : "#555555";
    alarm.dash_type = result == &d.adaptive ? 3 : 4;
    p.markers.push_back(alarm);
  }
}

plot::Panel ResidualPanel(const Case& c, const std::string& which, double scale,
                          const std::string& unit) {
  const TimeSeries& s = c.result.series;
  const auto t = s.Column(Signal::kTime);
  const bool heading = which == "psi";
  const Signal rc = heading ? Signal::kHeadingResidual : Signal::kVelocityResidual;
  const Signal tc = heading ? Signal::kHeadingThreshold : Signal::kVelocityThreshold;
  const Signal sc = heading ? Signal::kHeadingStaticThreshold : Signal::kVelocityStaticThreshold;
  plot::Panel p;
  p.title = "Test case " + c.name + ": " + (heading ? "heading" : "velocity") +
            " residual (" + c.mission + ")";
  p.x_label = "t [s]";
  p.y_label = ColumnName(rc) + " [" + unit + "]";
  auto r = s.Column(rc);
  for (double& v : r) v = std::abs(v) * scale;
  const std::vector<double> adaptive = Scaled(s.Column(tc), scale);
  const auto fixed = Scaled(s.Column(sc), scale);
  p.series.push_back(Line("|R|", t, r, "#1f77b4"));
  p.series.push_back(Line("adaptive threshold", t, adaptive, "#d62728"));
  p.series.push_back(Line("static threshold", t, fixed, "#7f7f7f", true));
  p.y_min = 0.0;
  double static_level = 0.0, data_max = 0.0;
  for (double v : fixed)
    if (std::isfinite(v)) static_level = std::max(static_level, v);
  for (const std::vector<double>* column : {static_cast<const std::vector<double>*>(&r), &adaptive})
    for (double v : *column)
      if (std::isfinite(v)) data_max = std::max(data_max, v);
  if (static_level > 0.0 && data_max > kClipRatio * static_level) {
    p.y_max = kClipRatio * static_level;
    p.mark_clipped = true;
  }
  MarkOnsetAndAlarms(c, heading ? c.result.heading() : c.result.velocity(), p);
  return p;
}

void RenderMissionFigure(const std::vector<Case>& cases, const std::string& mission,
                         const std::string& out_dir) {
  std::vector<const Case*> mc;
  for (const Case& c : cases)
    if (c.mission == mission) mc.push_back(&c);
  plot::Figure fig;
  fig.title = "roverhm reproduce: " + mission + " mission";
  fig.columns = 3;
  fig.panel_width_px = 600;
  fig.panel_height_px = 480;
  const char* colors[] = {"#2ca02c", "#1f77b4", "#d62728"};
  // (a) paths (x east, y north so the map reads like a map), waypoints.
  plot::Panel path;
  path.title = "Rover paths and waypoints";
  path.x_label = "east y [m]";
  path.y_label = "north x [m]";
  path.equal_axes = true;
  for (size_t i = 0; i < mc.size(); ++i)
    path.series.push_back(Line(mc[i]->label, mc[i]->result.series.Column(Signal::kY),
                               mc[i]->result.series.Column(Signal::kX), colors[i]));
  plot::Series wp;
  wp.label = "waypoints";
  wp.color = "#000000";
  wp.point_type = 7;
  wp.line = false;
  for (const Waypoint& w : mc[0]->config.mission.waypoints) {
    wp.x.push_back(w.y_m);
    wp.y.push_back(w.x_m);
  }
  path.series.push_back(wp);
  const double deg = 180.0 / M_PI;
  fig.panels.push_back(path);
  fig.panels.push_back(ResidualPanel(*mc[1], "psi", deg, "deg"));
  fig.panels.push_back(ResidualPanel(*mc[1], "V", 1.0, "m/s"));
  plot::Panel health;
  health.title = "Rover health H (" + mission + ")";
  health.x_label = "t [s]";
  health.y_label = ColumnName(Signal::kHealth);
  health.y_min = 0.0;
  health.y_max = 1.0;
  for (size_t i = 0; i < mc.size(); ++i)
    health.series.push_back(Line(mc[i]->label, mc[i]->result.series.Column(Signal::kTime),
                                 mc[i]->result.series.Column(Signal::kHealth), colors[i]));
  if (mc[1]->result.fault_onset_s) {
    plot::Marker onset;
    onset.x = *mc[1]->result.fault_onset_s;
    onset.label = "fault onset (B, C) " + FormatSeconds(onset.x);
    onset.color = "#000000";
    health.markers.push_back(onset);
  }
  fig.panels.push_back(health);
  fig.panels.push_back(ResidualPanel(*mc[2], "psi", deg, "deg"));
  fig.panels.push_back(ResidualPanel(*mc[2], "V", 1.0, "m/s"));
  const plot::RenderReport rr = plot::RenderFigure(fig, out_dir + "/fig_" + mission);
  if (!rr.ok) std::fprintf(stderr, "reproduce: figure not rendered: %s\n", rr.message.c_str());
}

std::string Fmt(double v, const char* f = "%.2f") {
  if (!std::isfinite(v)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

void WriteTables(const std::vector<Case>& cases, const Provenance& provenance, const std::string& out_dir) {
  std::string md =
      "Detection window " + Fmt(cases.front().config.scoring.detection.window_s, "%.3g") +
      " s after the onset.\n\n"
      "| mission | case | outcome | time [s] | heading adaptive: verdict (first alarm [s] / delay [s]) | "
      "heading static | velocity adaptive | velocity static | any residual adaptive | isolation | "
      "min health (t [s]) | min health after onset (t [s]) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string csv =
      "mission,case,completed,time_s,heading_adaptive_first_alarm_s,heading_adaptive_delay_s,"
      "heading_adaptive_false_alarm,heading_static_first_alarm_s,heading_static_delay_s,"
      "heading_static_false_alarm,velocity_adaptive_first_alarm_s,velocity_adaptive_delay_s,"
      "velocity_adaptive_false_alarm,velocity_static_first_alarm_s,velocity_static_delay_s,"
      "velocity_static_false_alarm,health_min,health_min_time_s,health_min_after_onset,"
      "health_min_after_onset_time_s,any_adaptive_first_alarm_s,any_adaptive_delay_s,any_adaptive_false_alarm,"
      "isolated_fault,isolated_wheel,isolated_side,isolation_time_s,isolated_first_fault,isolation_revisions,"
      "status\n";
  // The verdict in run's words (studies/run/run_report.h); a delay beyond the window is a miss.
  auto cell = [](const DetectionResult& d) {
    const std::string verdict = DetectionVerdict(d);
    const std::string first = d.any_alarm ? Fmt(d.first_alarm_s) : "none";
    const std::string delay = std::isfinite(d.detection_delay_s) ? Fmt(d.detection_delay_s) : "—";
    const bool bad = d.false_alarm || d.missed_detection;
    return (bad ? "**" + verdict + "**" : verdict) + " (" + first + " / " + delay + ")";
  };
  auto csvd = [](const DetectionResult& d) {
    return (d.any_alarm ? Fmt(d.first_alarm_s, "%.3f") : std::string("")) + "," +
           (d.detected ? Fmt(d.detection_delay_s, "%.3f") : std::string("")) + "," +
           (d.false_alarm ? "true" : "false");
  };
  for (const Case& c : cases) {
    const RunResult& r = c.result;
    const IsolationDecision& iso = r.isolation.Final();
    const IsolationDecision& first = r.isolation.First();
    const double time = r.outcome.completed ? r.outcome.completion_time_s : r.report.t_end_s;
    md += "| " + c.mission + " | " + c.label + " | " + DescribeRunEnd(r).word + " | " +
          Fmt(time) + " | " + cell(r.heading().adaptive) + " | " + cell(r.heading().fixed) + " | " +
          cell(r.velocity().adaptive) + " | " + cell(r.velocity().fixed) + " | " +
          cell(r.detection.any.adaptive) + " | " + RunIsolationText(r) + " | " +
          Fmt(r.health_min, "%.3f") + " (" + Fmt(r.health_min_time_s) + ") | " +
          (std::isfinite(r.health_min_after_onset)
               ? Fmt(r.health_min_after_onset, "%.3f") + " (" + Fmt(r.health_min_after_onset_time_s) + ")"
               : std::string("—")) + " |\n";
    csv += c.mission + "," + c.name + "," + (r.outcome.completed ? "true" : "false") + "," +
           Fmt(time, "%.3f") + "," + csvd(r.heading().adaptive) + "," + csvd(r.heading().fixed) + "," +
           csvd(r.velocity().adaptive) + "," + csvd(r.velocity().fixed) + "," +
           Fmt(r.health_min, "%.4f") + "," + Fmt(r.health_min_time_s, "%.3f") + "," +
           (std::isfinite(r.health_min_after_onset) ? Fmt(r.health_min_after_onset, "%.4f") : "") + "," +
           (std::isfinite(r.health_min_after_onset) ? Fmt(r.health_min_after_onset_time_s, "%.3f") : "") + "," +
           csvd(r.detection.any.adaptive) + "," + iso.fault + "," +
           (iso.wheel >= 0 ? WheelName(iso.wheel) : "") + "," + (iso.side >= 0 ? SideName(iso.side) : "") + "," +
           (std::isfinite(iso.time_s) ? Fmt(iso.time_s, "%.3f") : "") + "," + first.fault + "," +
           std::to_string(r.isolation.Revisions()) + ",\"" +
           DescribeRunEnd(r).Text() + "\"\n";
  }
  md += "\nOutcome: completed = every waypoint reached; time limit = the mission duration ran out "
        "first; stopped = tip-over or left the terrain; solver failure. Verdicts (core/monitor/detection_metrics.h): "
        "false alarm = an alarm before the onset, or any alarm in a fault-free run — never a detection, and "
        "its isolation is scored wrong; detected = no alarm before the onset and the first alarm within the "
        "detection window after it; missed otherwise (the delay of a later alarm is shown).\n";
  WriteFileAtomically(out_dir + "/summary.md", md + "\n" + provenance.ToMarkdown());
  WriteFileAtomically(out_dir + "/summary.csv", csv);
}

void Reproduce(const ReproduceOptions& o, const CLI::App& cmd) {
  // The paper's observer is an idealised copy of the rover that shares its world (docs/model.md,
  // "What the onboard model knows"): the six runs start from the oracle, which a config may change.
  RunConfig base;
  base.observer_knowledge.SetAll(false);
  if (!o.config_path.empty()) {
    YamlMap root = YamlMap::LoadFile(o.config_path);
    ReadRunConfig(root, base);
  }
  // Layers: the paper's oracle observer, then the config file, then each case's own settings.
  Provenance provenance{"reproduce", {{"built-in", "observer.knowledge: oracle"}}};
  provenance.AddPresets(base);
  provenance.Add("file", o.config_path);
  provenance.AddFlags(cmd);
  std::vector<Case> cases = MakeCases(base);
  PrepareOutputDirectory(o.out_dir, o.force);
  for (const Case& c : cases) std::filesystem::create_directories(o.out_dir + "/" + c.mission + "/" + c.name);
  // One terrain for all six runs (same config), shared read-only across threads.
  RunOptions ro;
  ro.terrain = BuildTerrain(base.terrain);
  std::atomic<size_t> next{0};
  std::mutex io;
  std::vector<std::exception_ptr> errors(cases.size());  // whole: the class is the exit code
  auto worker = [&]() {
    for (size_t i; (i = next++) < cases.size();) {
      try {
        cases[i].result = RunMission(cases[i].config, ro);
        RequireFiniteComputedColumns(cases[i].result.series, "reproduce");
        WriteRunOutputs(cases[i].result, cases[i].config, provenance,
                        o.out_dir + "/" + cases[i].mission + "/" + cases[i].name);
        if (!o.quiet) {
          std::lock_guard<std::mutex> lock(io);
          std::fprintf(stderr, "reproduce: %-10s %-36s %s (%.2f s wall)\n", cases[i].mission.c_str(),
                       cases[i].label.c_str(), DescribeRunEnd(cases[i].result).Text().c_str(),
                       cases[i].result.report.wall_s);
        }
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, o.threads); ++t) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  for (size_t i = 0; i < cases.size(); ++i)
    if (errors[i]) RethrowWithContext(errors[i], "reproduce: " + cases[i].mission + " " + cases[i].name + ": ");
  RenderMissionFigure(cases, "straight", o.out_dir);
  RenderMissionFigure(cases, "serpentine", o.out_dir);
  WriteTables(cases, provenance, o.out_dir);
  for (const Case& c : cases) {
    const RunResult& r = c.result;
    std::printf("%-10s %-36s %s\n  heading (adaptive): %s; velocity (adaptive): %s; min H %.3f\n",
                c.mission.c_str(), c.label.c_str(), DescribeRunEnd(r).Text().c_str(),
                BriefVerdict(r.heading().adaptive).c_str(), BriefVerdict(r.velocity().adaptive).c_str(),
                r.health_min);
  }
  std::printf("wrote %s/{summary.md,summary.csv,fig_straight.png,fig_serpentine.png} and per-run outputs\n",
              o.out_dir.c_str());
}

}  // namespace

void AddReproduceCommand(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand("reproduce", "The paper's six runs (2 missions x 3 test cases) with figures and tables");
  cmd->add_option("config", o->config_path,
                  "Base YAML configuration applied to all six runs, over observer.knowledge: oracle (the paper's observer)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--threads", o->threads, "Runs in parallel")->capture_default_str()->check(CLI::Range(1, 64));
  cmd->add_flag("--force", o->force, "Overwrite a non-empty output directory");
  cmd->add_flag("--quiet", o->quiet, "No per-run progress lines");
  cmd->callback([o, cmd]() { Reproduce(*o, *cmd); });
}

}  // namespace roverhm
