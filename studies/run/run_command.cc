#include "studies/run/run_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "studies/io/finite_output.h"
#include "studies/io/atomic_file.h"
#include "studies/io/directory_lock.h"
#include "studies/io/exit_codes.h"
#include "studies/io/progress.h"
#include "studies/plot/gnuplot.h"
#include "studies/run/run_flags.h"
#include "studies/run/run_outputs.h"
#include "studies/run/run_report.h"

namespace roverhm {

namespace {

RunResult Execute(const RunConfig& config, bool quiet, std::shared_ptr<const Terrain> terrain) {
  ProgressReporter progress("simulating", config.mission.duration_s, "s simulated", !quiet);
  RunOptions ro;
  ro.terrain = std::move(terrain);
  ro.progress = [&](double t, double) { progress.Update(t); };
  RunResult r = RunMission(config, ro);
  progress.Finish();
  return r;
}

// The path over a height map of the terrain around it (east right, north up).
void RenderPathPlot(const RunResult& r, const RunConfig& c, const Terrain& terrain,
                    const std::string& stem) {
  const auto x = r.series.Column(Signal::kX), y = r.series.Column(Signal::kY);
  double x0 = c.mission.start.x_m, x1 = x0, y0 = c.mission.start.y_m, y1 = y0;
  auto grow = [&](double px, double py) {
    x0 = std::min(x0, px); x1 = std::max(x1, px); y0 = std::min(y0, py); y1 = std::max(y1, py);
  };
  for (size_t i = 0; i < x.size(); ++i) grow(x[i], y[i]);
  for (const Waypoint& w : c.mission.waypoints) grow(w.x_m, w.y_m);
  const double margin = 3.0;
  x0 -= margin; x1 += margin; y0 -= margin; y1 += margin;
  plot::Panel p;
  p.title = "Rover path over the terrain height map";
  p.x_label = "east y [m]";
  p.y_label = "north x [m]";
  p.equal_axes = true;
  const double step = std::max({0.1, (x1 - x0) / 200, (y1 - y0) / 200});
  p.raster.nx = static_cast<int>((y1 - y0) / step) + 1;
  p.raster.ny = static_cast<int>((x1 - x0) / step) + 1;
  p.raster.x0 = y0;
  p.raster.dx = step;
  p.raster.y0 = x0;
  p.raster.dy = step;
  p.raster.label = "height [m]";
  for (int j = 0; j < p.raster.ny; ++j)
    for (int i = 0; i < p.raster.nx; ++i) {
      const TerrainSample ts = terrain.Sample(x0 + j * step, y0 + i * step);
      p.raster.values.push_back(ts.valid ? ts.height_m : NAN);
    }
  plot::Series path;
  path.label = "rover path";
  path.x = y;
  path.y = x;
  path.color = "#1f77b4";
  path.points = false;
  p.series.push_back(path);
  plot::Series wp;
  wp.label = "waypoints";
  wp.color = "#d62728";
  wp.point_type = 7;
  wp.line = false;
  for (const Waypoint& w : c.mission.waypoints) {
    wp.x.push_back(w.y_m);
    wp.y.push_back(w.x_m);
  }
  p.series.push_back(wp);
  plot::Figure f;
  f.panels.push_back(p);
  f.panel_width_px = 900;
  f.panel_height_px = 720;
  const plot::RenderReport rr = plot::RenderFigure(f, stem);
  if (!rr.ok) std::fprintf(stderr, "simulate: path plot not rendered: %s\n", rr.message.c_str());
}

void Report(const RunResult& r, const RunConfig& config, const std::string& out) {
  std::printf("outcome: %s\n", DescribeRunEnd(r).Text().c_str());
  if (r.monitored) {
    std::printf("%s", FormatMonitorVerdict(r, config).c_str());
    std::printf("health: min %.3f at t = %.2f s", r.health_min, r.health_min_time_s);
    if (std::isfinite(r.health_min_after_onset))
      std::printf("; after the onset min %.3f at t = %.2f s", r.health_min_after_onset,
                  r.health_min_after_onset_time_s);
    std::printf("\n");
  } else {
    std::printf("fault: %s (no monitor: simulate runs the plant alone)\n", FaultText(config.faults).c_str());
  }
  const IntegratorStats& s = r.report.stats;
  std::printf("solver: %ld steps, %ld RHS (+%ld for Jacobians), %ld Jacobians, %ld restarts, "
              "%ld samples continued, %.3f s wall (%.0fx real time)\n",
              s.steps, s.rhs_evals, s.rhs_evals_jacobian, s.jac_evals, s.restarts, s.continuations,
              r.report.wall_s, r.report.wall_s > 0 ? r.report.t_end_s / r.report.wall_s : 0.0);
  std::printf("wrote %s/timeseries.csv and %s/summary.json\n", out.c_str(), out.c_str());
}

// The exit-code decision (studies/io/exit_codes.h), taken after the outputs are written (the
// timeseries of a failed run shows where it failed): a solver failure, or a mission stopped at
// its first sample (it could not start, e.g. a start pose off the terrain), fails the command.
void ThrowIfWorkFailed(const char* command, const RunResult& r, const std::string& out) {
  if (!r.ok())
    throw WorkFailedError(std::string(command) + ": the solver failed (" + r.BriefReport() +
                          "); " + out + "/ holds the run up to the failure");
  if (r.report.status != HybridStatus::kCompleted && r.series.RowCount() <= 1)
    throw WorkFailedError(std::string(command) + ": the mission could not start (" +
                          r.BriefReport() + ")");
}

// Locks --out for this process (studies/io/directory_lock.h), drops temporaries left by a
// killed run, then applies the usual non-empty / --force rule.
std::unique_ptr<DirectoryLock> LockOutputDirectory(const RunFlags& flags) {
  auto lock = std::make_unique<DirectoryLock>("--out", flags.out_dir);
  RemoveStaleTemporaries(flags.out_dir);
  PrepareOutputDirectory(flags.out_dir, flags.force);
  return lock;
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto flags = std::make_shared<RunFlags>();
  CLI::App* cmd = app.add_subcommand(
      "run", "One mission with the health monitor (rover, observer, residuals, health, thresholds)");
  flags->Register(cmd);
  cmd->callback([flags]() {
    RunConfig config = flags->Resolve();
    if (config.observer == ObserverMode::kNone)
      throw std::invalid_argument("--observer none: `run` needs an observer (use `simulate` "
                                  "for the plant alone)");
    const auto lock = LockOutputDirectory(*flags);
    RunResult r = Execute(config, flags->quiet, nullptr);
    RequireFiniteComputedColumns(r.series, "run");
    const Provenance provenance = flags->ProvenanceOf(config);
    RequireFiniteJson(SummaryJson(r, config, provenance), flags->out_dir + "/summary.json");
    WriteRunOutputs(r, config, provenance, flags->out_dir);
    Report(r, config, flags->out_dir);
    ThrowIfWorkFailed("run", r, flags->out_dir);
  });
}

void AddSimulateCommand(CLI::App& app) {
  auto flags = std::make_shared<RunFlags>();
  flags->out_dir = "out/simulate";
  CLI::App* cmd = app.add_subcommand("simulate", "One rover on a mission, no monitor: timeseries and path plot");
  flags->Register(cmd);
  cmd->callback([flags]() {
    RunConfig config = flags->Resolve();
    config.observer = ObserverMode::kNone;
    const auto lock = LockOutputDirectory(*flags);
    const std::shared_ptr<const Terrain> terrain = BuildTerrain(config.terrain);
    RunResult r = Execute(config, flags->quiet, terrain);
    const Provenance provenance = flags->ProvenanceOf(config);
    WriteRunOutputs(r, config, provenance, flags->out_dir);
    RenderPathPlot(r, config, *terrain, flags->out_dir + "/path");
    Report(r, config, flags->out_dir);
    std::printf("wrote %s/path.png and %s/path.svg\n", flags->out_dir.c_str(), flags->out_dir.c_str());
    ThrowIfWorkFailed("simulate", r, flags->out_dir);
  });
}

}  // namespace roverhm
