// `roverhm bench`: what does integrating a rover mission cost, and what bounds it?
//
// Measures, on the straight mission (studies/bench/mission_bench.h):
//   * the plant alone and the coupled monitor system, per solver configuration (KLU or dense
//     LU, analytic or difference-quotient Jacobian, Jacobian reuse, raw navigation) and per
//     restart policy of the hybrid driver (integrators/hybrid_driver.h: every-sample,
//     on-jump), with their accuracy against an rtol 1e-8 run;
//   * the bounding rows: ideal sensors, loose tolerance, and both (the per-sample floor) with
//     either restart policy;
//   * Monte Carlo throughput on 1 and 2 threads, and the cost of scoring one threshold
//     candidate over stored runs (calibration/threshold_scoring.h).
// Prints the tables and writes results/bench/bench_*.csv. Wall times are best of --repeat
// runs; the counters (steps, RHS, Jacobians, setups, continuations) are deterministic.
//
// `bench --tolerance` runs only the tolerance study (studies/bench/tolerance_study.h): which
// rtol, with which restart policy, keeps every first alarm of a Monte Carlo ensemble where
// rtol 1e-8 puts it? It prints the table and the recommended rtol per policy, writes
// tolerance.csv and replaces its section of README.md in --out (the rest of that README is
// hand-written and kept).
#pragma once

#include <CLI/CLI.hpp>

namespace roverhm {

void AddBenchCommand(CLI::App& app);

}  // namespace roverhm
