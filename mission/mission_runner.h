// RunMission: one complete simulated mission with health monitoring, from a RunConfig to
// results: build (or reuse) the terrain, the rover and observer models, the coupled
// MissionSystem, a CVODE integrator with per-component tolerances, run the hybrid driver,
// and score detection (core/monitor/detection_metrics.h) per residual and threshold kind —
// over the samples where the monitor is active (the observer is still on its mission).
// Used by `simulate`, `run`, `reproduce`, Monte Carlo workers and calibration alike.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/monitor/detection_metrics.h"
#include "core/monitor/fault_isolation.h"
#include "core/sim/mission_system.h"
#include "core/sim/time_series.h"
#include "integrators/hybrid_driver.h"
#include "mission/run_config.h"
#include "terrain/terrain.h"

namespace roverhm {

// Builds the terrain a config names: the synthetic generator or a DTM through GDAL. Throws
// std::runtime_error / std::invalid_argument with the reason (file path, field) on failure.
std::shared_ptr<const Terrain> BuildTerrain(const TerrainConfig& config);

struct ResidualDetection {
  DetectionResult adaptive;
  DetectionResult fixed;  // static threshold
};

// Detection of one monitored run: every residual channel (core/monitor/residuals.h), every
// family (an alarm of any of its channels) and the monitor as a whole (an alarm of any channel),
// each for the adaptive and the static thresholds, over the samples where the monitor is active.
struct RunDetection {
  std::array<ResidualDetection, kResidualChannelCount> channel;
  std::array<ResidualDetection, kResidualFamilyCount> family;
  ResidualDetection any;
  const ResidualDetection& of(ResidualFamily f) const { return family[static_cast<int>(f)]; }
};
RunDetection ScoreDetection(const TimeSeries& series, std::optional<double> onset_s,
                            const DetectionParams& p);
// The traces fault isolation reads, from a monitored series (residuals, thresholds, adaptive
// alarms, the observer's values of the actuator quantities, monitor_active).
IsolationTraces IsolationTracesOf(const TimeSeries& series);

struct RunResult {
  // How the run ended: the system's stop (completed, tip-over-roll/-pitch, left-terrain), a
  // solver failure, or time-limit / completed when it reached the mission's duration.
  RunStatus status = RunStatus::kCompleted;
  HybridReport report;        // driver status, time reached, solver statistics, wall time
  MissionOutcome outcome;     // completed, completion time, stop reason
  TimeSeries series;          // one row per sample
  bool monitored = false;
  RunDetection detection;     // valid when monitored
  IsolationResult isolation;  // valid when monitored
  const ResidualDetection& heading() const { return detection.of(ResidualFamily::kHeading); }
  const ResidualDetection& velocity() const { return detection.of(ResidualFamily::kVelocity); }
  double health_min = 1.0, health_min_time_s = 0.0;
  // Minimum of H at or after the first fault onset (NaN when fault-free): the start-up turn
  // dominates health_min, this isolates the fault's effect.
  double health_min_after_onset = NAN, health_min_after_onset_time_s = NAN;
  std::optional<double> fault_onset_s;
  std::string terrain_description;
  bool ok() const { return report.ok(); }
  // "completed: mission complete at t = 48.3 s", "time-limit: reached t_final",
  // "solver-failure: CVODE failed with CV_CONV_FAILURE at t = ..."
  std::string BriefReport() const;
};

struct RunOptions {
  // Called after every sample (progress bars); may be empty.
  std::function<void(double t, double t_final)> progress;
  // Reuse a terrain already built for this config (Monte Carlo, calibration ensembles).
  std::shared_ptr<const Terrain> terrain;
};

RunResult RunMission(const RunConfig& config, const RunOptions& options = {});

// The rover agents of a run: the real rover's (the config's sensors and faults) and the
// observer's (the same navigation, guidance and control on ideal sensors, without faults).
RoverAgentConfig RealAgentConfig(const RunConfig& config);
RoverAgentConfig ObserverAgentConfig(const RunConfig& config);

// The integration RunMission and MonitorTelemetry share: `system` from x0 with
// config.integrator and the per-component absolute tolerances `atol`, driven by `driver` with
// config.restart (options.progress reports each sample against driver.t_final_s).
HybridReport IntegrateRun(HybridSystem& system, const RunConfig& config, std::vector<double> atol,
                          Eigen::VectorXd x0, HybridDriverOptions driver, const RunOptions& options);

// Fills result.fault_onset_s (config's first fault), and for a monitored series
// (result.monitored) the detection, isolation and health statistics: the scoring RunMission
// and MonitorTelemetry share.
void ScoreMonitoredRun(const RunConfig& config, RunResult& result);

// The RunResult::status of a run from the driver's report and the mission's outcome.
RunStatus RunStatusOf(const HybridReport& report, const MissionOutcome& outcome);

// The observer's rover parameters: the plant's, with the nominal soil friction when
// config.observer_knowledge says so, and config.mismatch applied.
RoverParameters ObserverParameters(const RunConfig& config);
// The observer's terrain: the onboard map of `truth` (terrain/onboard_map.h, a new height field
// of ~30 ms for the default terrain) or `truth` itself, as config.observer_knowledge says.
// Throws std::invalid_argument when an onboard map is asked of a terrain that is not a
// HeightField (an analytic test terrain).
std::shared_ptr<const Terrain> ObserverTerrain(const RunConfig& config, std::shared_ptr<const Terrain> truth);

}  // namespace roverhm
