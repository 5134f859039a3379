// `roverhm tune STUDY.yaml --out tuned.yaml`: NLopt tuning of the threshold parameters
// (calibration/threshold_tuning.h) on a training ensemble — minimise the mean detection delay
// subject to the Wilson 95 % upper bound of the false-alarm rate ≤ α — scored by replay of the
// stored residual and health traces (thresholds do not feed back into the plant before an alarm).
//
//   1. training ensemble: the study's runs (seed s), simulated once, kept as traces
//   2. Pareto front: the problem solved for each α of --pareto (ε-constraint), plotted
//   3. the point at --alpha is written to tuned.yaml (a run-config overlay with `monitor:`)
//   4. held-out confirmation: the study re-simulated with another seed (--holdout-seed, default
//      s + 1: new noise, terrain, poses, faults) and the tuned parameters, scored from the
//      simulated runs; the built-in defaults (the paper's values), the start parameters
//      (--config, e.g. a calibration.yaml, or the study file's) and the tuned ones are also
//      scored by replay of the same held-out traces, and replay and simulation of the tuned
//      point are compared.
// An --alpha the planned run count cannot meet (W⁺(0, n) > α: fewer than
// MinRunsForFalseAlarmBound(α) runs) is refused before anything is simulated; such --pareto
// values are left out. Runs are scored by the one rule of core/monitor/detection_metrics.h (a
// run with an alarm before its onset is a false alarm, never a detection); mean delays count a
// run not detected as the detection window and are reported beside the detection rate and the
// mean delay of the detected runs.
// Report (results/tuning/ by default): summary.md, summary.json, pareto.{png,svg}; tuned.yaml's
// header and the screen list old → new for every tuned parameter.
#pragma once

#include <CLI/CLI.hpp>

namespace roverhm {

void AddTuneCommand(CLI::App& app);

}  // namespace roverhm
