// Tolerance study of `roverhm bench --tolerance`: which CVODE relative tolerance, and which
// restart policy of the hybrid driver (integrators/hybrid_driver.h), does detection need?
//
// An ensemble of Monte Carlo missions (every fault type × both missions, onsets, magnitudes,
// wheels, start poses and sensor noise sampled per run through the study machinery of
// studies/montecarlo) is run once at the reference tolerance rtol_ref = 1e-8, restarting at
// every sample, and once per candidate: each restart policy at each candidate rtol, everything
// else equal (same seed, so the same noise realisation). For each candidate:
//
//   identical share = #{runs j : k_c(j, a) = k_ref(j, a) for every alarm column a} / #runs
//
// where k(j, a) is the first-alarm sample of column a in run j: the first row with
// monitor_active = 1 and a = 1 (−1 when it never alarms there). A run whose status differs
// from the reference's is not identical. The alarm columns are not listed here: they are every
// column of the series whose schema row (core/sim/signals.h) is in the monitor block and whose
// name begins with "alarm_" or "static_alarm_", per-wheel rows included, so a residual added to
// the schema is scored without touching this file.
//
//   e_R_psi = max_j max_k |wrap(R_psi,c(j,k) − R_psi,ref(j,k))|   [rad]
//   e_R_V   = max_j max_k |R_V,c(j,k) − R_V,ref(j,k)|             [m/s]
//   e_H     = max_j max_k |H_c(j,k) − H_ref(j,k)|                 [–]
// over every sample k both runs recorded (a NaN against a number counts as an infinite error).
//
// The rule (RecommendRtol), per restart policy: the loosest candidate rtol with identical share
// ≥ 99.5 % and e_H ≤ 1e-3. The study reports it; it never changes the defaults
// (RunConfig::DefaultMissionIntegratorOptions, RunConfig::restart).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/faults/fault.h"
#include "core/sim/mission.h"
#include "core/sim/time_series.h"
#include "integrators/hybrid_driver.h"

namespace roverhm {

struct ToleranceStudyOptions {
  std::vector<double> rtols = {1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 1e-6};  // candidates, each > 0
  // Restart policies, each run at every candidate rtol (the reference restarts at every sample).
  std::vector<RestartOptions> restarts = {RestartOptions{},
                                          RestartOptions{RestartPolicy::kOnJump, RestartOptions{}.jump_bound}};
  double reference_rtol = 1e-8;
  // Absolute-tolerance scale of the reference run (RunConfig::atol_scale); 0 = the
  // candidates' (the default configuration's), so that only rtol differs.
  double reference_atol_scale = 0.0;
  std::vector<MissionKind> missions = {MissionKind::kStraight, MissionKind::kSerpentine};
  std::vector<FaultType> faults = {FaultType::kNone,           FaultType::kGyroOffset,
                                   FaultType::kGyroDrift,      FaultType::kMotorFailure,
                                   FaultType::kMotorDegradation, FaultType::kFriction};
  long runs_per_group = 17;   // one group per (mission, fault): 2 × 6 × 17 = 204 runs
  // Mission length [s], > onset_max_s: 25 s holds the 10 s detection window after the latest
  // onset (scoring.detection) and keeps the default study near 10 min on 2 threads.
  double duration_s = 25.0;
  double onset_min_s = 5.0, onset_max_s = 15.0;  // fault onset ~ uniform [s]
  uint64_t seed = 2026;       // study seed: run i's randomness depends on (seed, i) only
  int threads = 2;
  bool progress = false;      // progress bar on stderr
  void Validate() const;      // throws std::invalid_argument naming the field
};

// "every-sample", "on-jump" (the default bound), "on-jump:B" (bound B): a candidate policy as
// `bench --tolerance --restarts` spells it, and back. Parse throws std::invalid_argument.
RestartOptions ParseRestartCandidate(const std::string& text);
std::string RestartCandidateText(const RestartOptions& r);

// One row of the table: a candidate (restart policy, rtol) against the reference.
struct ToleranceRow {
  RestartOptions restart;
  double rtol = 0.0;
  long runs = 0;                 // runs compared
  long identical = 0;            // runs whose every alarm column has the reference's first alarm
  long status_differs = 0;       // runs that ended differently from the reference (not identical)
  std::vector<long> identical_per_column;  // per ToleranceStudyReport::alarm_columns
  double max_error_R_psi_rad = 0.0, max_error_R_V_m_s = 0.0, max_error_H = 0.0;
  long steps = 0;                // CVODE steps, summed over the runs
  long nonlinear_conv_failures = 0;  // Newton convergence failures, summed over the runs
  long error_test_failures = 0;      // summed over the runs
  long continuations = 0;            // samples integrated across without a restart (on-jump)
  double wall_s = 0.0;           // integration wall time, summed over the runs
  double IdenticalShare() const { return runs > 0 ? static_cast<double>(identical) / runs : 0.0; }
};

struct ToleranceRule {
  double min_identical_share = 0.995;
  double max_health_error = 1e-3;
};

// The loosest (largest) rtol among `rows` (of one restart policy) with IdenticalShare() ≥
// rule.min_identical_share and max_error_H ≤ rule.max_health_error (a NaN error fails); nullopt
// when none qualifies.
std::optional<double> RecommendRtol(const std::vector<ToleranceRow>& rows,
                                    const ToleranceRule& rule = {});

// The alarm columns of `series` (see the header comment), in column order.
std::vector<std::string> AlarmColumns(const TimeSeries& series);
// First-alarm sample of each named column: the first row with monitor_active > 0.5 and the
// column > 0.5; −1 when none (or when the column is absent).
std::vector<long> FirstAlarmSamples(const TimeSeries& series,
                                    const std::vector<std::string>& columns);

// A run whose first alarm in one column differs from the reference's (or that ended differently:
// column "status").
struct ToleranceMismatch {
  RestartOptions restart;
  double rtol = 0.0;
  uint64_t run_index = 0;
  std::string group;
  std::string column;
  long reference_sample = -1, candidate_sample = -1;  // first-alarm samples (−1: none)
  double reference_time_s = NAN, candidate_time_s = NAN;  // their times t (NaN: none)
};

struct ToleranceStudyReport {
  ToleranceStudyOptions options;
  std::vector<std::string> alarm_columns;  // union over the reference runs, first-seen order
  std::vector<ToleranceRow> rows;          // per options.restarts, then options.rtols
  std::vector<ToleranceMismatch> mismatches;  // by rtol, then run
  long runs = 0;
  long reference_not_to_end = 0;   // reference runs that did not run to their end (still compared)
  double reference_steps = 0, reference_wall_s = 0;  // summed over the runs
  double wall_s = 0.0;             // the whole study (all tolerances, all threads)
  ToleranceRule rule;
  std::vector<std::optional<double>> recommended_rtol;  // per options.restarts
  // The rows of restart policy `i` (index into options.restarts), in options.rtols order.
  std::vector<ToleranceRow> RowsOf(size_t i) const;
  bool Recommended(const ToleranceRow& row) const;  // the row is its policy's recommendation
};

ToleranceStudyReport RunToleranceStudy(const ToleranceStudyOptions& options);

// The printed table (one line per candidate) and the recommendation per policy.
std::string ToleranceTable(const ToleranceStudyReport& report);
// One row per candidate: restart, rtol, runs, identical, share, status_differs, the three
// errors, steps, Newton and error-test failures, continuations, wall, then
// identical_<column> per alarm column, then recommended (0/1, within the row's policy).
std::string ToleranceCsv(const ToleranceStudyReport& report);
// The Markdown section of results/bench/README.md (between the markers below).
std::string ToleranceReadmeSection(const ToleranceStudyReport& report);
constexpr const char* kToleranceSectionBegin =
    "<!-- roverhm bench --tolerance: begin (generated, replaced on every run) -->";
constexpr const char* kToleranceSectionEnd = "<!-- roverhm bench --tolerance: end -->";
// `readme` with the text between the markers (markers included) replaced by `section`
// (which must carry them), or `section` appended after a blank line when the markers are absent.
std::string ReplaceToleranceSection(const std::string& readme, const std::string& section);

}  // namespace roverhm
