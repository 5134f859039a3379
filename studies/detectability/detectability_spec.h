// A detectability study: which faults, over which cells, how the minimum detectable magnitude
// is searched (`roverhm detectability STUDY.yaml`; example studies/detectability/default.yaml).
//
// Study file (YAML; unknown keys rejected; errors name file:line:col and the key):
//
//   seed: 2024              # study seed, 0 … 2^64−1 (run randomness as in a Monte Carlo study)
//   base: run.yaml          # optional RunConfig file every run starts from (relative path)
//   config: {...}           # optional RunConfig overrides (not `faults`, not `mission.kind`:
//                           # the study sets those per cell)
//   vary: {KEY: DIST}       # per-run nuisance distributions, the Monte Carlo keys
//                           # (studies/montecarlo/study_spec.h) except those the study sets:
//                           # mission.kind, mission.duration_s, terrain.synthetic.fbm_rms_m, faults[i].*
//   runs: 20                # Monte Carlo runs per bisection step and cell, 1 … 999 (--runs)
//   quick_runs: 2           # runs with --quick (CI size)
//   probability: 0.95       # target detection probability p*, (0, 1]
//   windows_s: [1, 5]       # detection windows w > 0 [s]: first alarm at or after onset, delay ≤ w
//   bisection_steps: 4      # K, 1 … 9: evaluations per bisection = 1 + K (bisection.h)
//   quick_bisection_steps: 1  # K with --quick
//   onsets_s: [8, 20]       # cell axis: fault onset times > 0 [s]
//   missions: [straight, serpentine]   # cell axis
//   roughness_m: [0.2, 0.6] # cell axis: terrain.synthetic.fbm_rms_m [m], ≥ 0
//   faults:                 # ≥ 1, each type at most once
//     - {type: gyro-offset, bracket: [0.05, 20]}   # bracket [lo, hi], 0 < lo < hi, in the
//     - {type: gyro-drift, bracket: [0.005, 2]}    # report unit: deg (gyro-offset), deg/s
//     - {type: motor-degradation, bracket: [0.02, 0.98], wheel: front-left}  # (gyro-drift),
//     - {type: friction, bracket: [0.05, 20]}      # fraction (motor-degradation < 1, friction)
//     - {type: motor-failure}                      # no magnitude: no bracket; its detection
//                                                  # probability is reported instead
//   `wheel` (wheel faults only; default front-left).
//
// Cells: onset × mission × roughness (a "setting") × fault type. Every run of a setting is
// simulated to onset + max(windows_s) + 5 samples (mission.duration_s is set by the study):
// detection within the windows, and false alarms before the onset, are decided by then.
// Run j of a setting draws its nuisance values and sensor noise from (seed, setting·10⁶ + j)
// whatever its fault and magnitude (common random numbers: P(m) compares like with like).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/faults/fault.h"
#include "studies/montecarlo/study_spec.h"

namespace roverhm {

// The grid a study file spans, bounded before anything is allocated: settings = onsets ×
// missions × roughness values (a nuisance group each), cells = settings × faults × windows (a
// bisection each). The default study has 8 settings and 80 cells.
constexpr long kMaxDetectabilitySettings = 10000;
constexpr long kMaxDetectabilityCells = 100000;

struct FaultSweep {
  FaultType type = FaultType::kNone;
  bool has_magnitude = true;  // false for motor-failure
  double lo = 0, hi = 0;      // bracket in the report unit (deg, deg/s or fraction)
  Wheel wheel = Wheel::kFrontLeft;
  std::string Name() const;   // "gyro-offset"
  std::string Unit() const;   // "deg", "deg/s", "" (fraction)
  // The FaultSpec of magnitude m (report unit) at `onset_s` (SI magnitude inside).
  FaultSpec MakeFault(double magnitude, double onset_s) const;
};

// One point of the onset × mission × roughness grid.
struct Setting {
  double onset_s = 0;
  MissionKind mission = MissionKind::kStraight;
  double roughness_m = 0;
  std::string Name() const;  // "straight, onset 8 s, roughness 0.2 m"
};

struct DetectabilitySpec {
  std::string source;
  uint64_t seed = 1;
  long runs = 20, quick_runs = 2;
  double probability = 0.95;
  std::vector<double> windows_s;
  int bisection_steps = 4, quick_bisection_steps = 1;
  std::vector<double> onsets_s;
  std::vector<MissionKind> missions;
  std::vector<double> roughness_m;
  std::vector<FaultSweep> faults;
  // The settings in order (onset slowest … roughness fastest: index = (o·M + m)·R + r), and
  // the Monte Carlo study whose group s is setting s, fault-free, with the nuisance `vary`:
  // MakeStudyRun(nuisance, s·10⁶ + j) is run j of setting s before its fault is set.
  std::vector<Setting> settings;
  StudySpec nuisance;

  double MaxWindow() const;
  // Hash of everything that decides a stored run's record (not the search parameters).
  std::string Fingerprint() const;
};

// Parses a study file; throws ConfigError (file:line:col, key) on bad input.
DetectabilitySpec LoadDetectabilitySpec(const std::string& path);
DetectabilitySpec ParseDetectabilitySpec(const std::string& yaml_text, const std::string& source_name,
                                         const std::string& base_dir);

// --runs N (> 0) and --quick (min(runs, quick_runs), min(bisection_steps, quick_bisection_steps)).
void ResizeDetectabilityStudy(DetectabilitySpec& spec, long runs, bool quick);

}  // namespace roverhm
