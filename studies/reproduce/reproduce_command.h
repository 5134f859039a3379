// `roverhm reproduce`: the paper's six runs (Swinton, McGookin & Thomson, ISPARO 2024, §VI).
//
// Question: on the embedded default terrain, does the health monitor reproduce the paper's
// Figs. 4 and 5 — health drops at the onset of a 10° gyro offset (B) and of a front-left
// motor failure (C), B recovers and its adaptive threshold tracks the residual, C does not
// recover, planned heading changes on the serpentine lower health?
//
// Runs missions {straight, serpentine} × cases {A none, B gyro-offset 10° at 5 s, C
// front-left motor failure at 5 s} (on two threads), on top of an optional base CONFIG.yaml.
// Writes under --out (default results/paper):
//   <mission>/<case>/timeseries.csv, summary.json     per run (see studies/run/run_outputs.h)
//   fig_<mission>.{png,svg}  (+ .gp/.dat)              path; B and C residuals with adaptive
//                                                      and static thresholds; health A/B/C
//   summary.md, summary.csv                            first alarms, delays, false alarms,
//                                                      minimum health, completion
#pragma once

#include <CLI/CLI.hpp>

namespace roverhm {

void AddReproduceCommand(CLI::App& app);

}  // namespace roverhm
