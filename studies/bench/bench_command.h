// `roverhm bench`: how much does the integration layer cost?
//
// Measures, on the block-sparse stand-in of the coupled monitor system (BlockRoverProblem,
// 56 states) and, once available, on the rover models:
//   * cost per RHS evaluation and per CVODE step;
//   * cost of one restart (Reset alone) and the steps a restart adds per 20 ms sample;
//   * dense vs band vs KLU, CVODE's dense DQ vs column-grouped DQ, and Dormand–Prince,
//     on a 60 s sampled mission (re-initialised at every sample).
// Prints a table and writes results/bench/bench_*.csv. Wall times are best of --repeat runs.
//
// `bench --tolerance` runs only the tolerance study (studies/bench/tolerance_study.h): which
// rtol keeps every first alarm of a Monte Carlo ensemble where rtol 1e-8 puts it? It prints the
// table and the recommended rtol, writes tolerance.csv and replaces its section of README.md in
// --out (the rest of that README is hand-written and kept).
#pragma once

#include <CLI/CLI.hpp>

namespace roverhm {

void AddBenchCommand(CLI::App& app);

}  // namespace roverhm
