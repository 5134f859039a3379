// `roverhm calibrate STUDY.yaml --out calibration.yaml`: runs the study's ensemble and fits,
// with Ceres (calibration/), the monitor parameters the paper sets by hand:
//   σ_a, σ_ψ̇, σ_V̇   Gaussian vitals (normalised form) so that the q-quantile of each vital on
//                    nominal samples is v_nom (robust QQ fit; bootstrap over runs)
//   k, x0            logistic distance-rate vital, nominal (label 0) versus after-onset samples
//                    of the study's wheel-fault runs (motor failure, degradation, friction;
//                    label 1) (Bernoulli ML; Fisher covariance)
//   detector         every residual family's c, κ, HPF/LPF cut-offs, terrain gains β_s, β_q,
//                    CUSUM drift ν and threshold h and static level, to a false-alarm budget per
//                    hour of nominal driving (calibration/detector_fit.h; with the vitals' health
//                    of the file). --fit vitals|detector|all chooses what is fitted.
// Nominal samples: every active sample of a fault-free run and the pre-onset samples of faulty
// runs. Writes the calibration file (a run-config YAML with a `monitor:` section, accepted by
// `run`, `reproduce` and, with --config, `montecarlo` and `tune`), and a report (summary.md,
// summary.json: old → new per parameter with estimate, uncertainty, flags and solver summary),
// and prints old → new for every parameter (old: the value in force — built-in default, study
// file or --config).
// Trust (calibration/fit_summary.h): an estimate on a bound of its fit, or without the
// covariance / bootstrap interval its fit promises, is flagged in the report and on stderr, and
// the calibration file keeps the old value instead, unless --accept-bounded. k and x0 come from
// one fit and are written together or not at all; later fits use the values the file holds.
#pragma once

#include <CLI/CLI.hpp>

namespace roverhm {

void AddCalibrateCommand(CLI::App& app);

}  // namespace roverhm
