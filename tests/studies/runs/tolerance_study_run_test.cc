// The tolerance study end to end on a small real ensemble (label simulation): six 12 s
// straight missions, one per fault type, with both restart policies at a loose candidate
// (rtol 1e-3) and at the reference tolerance itself (rtol 1e-8), each against the rtol 1e-8
// reference (which restarts at every sample).
//   * the candidate equal to the reference (every-sample, 1e-8) reproduces it exactly (every
//     first alarm identical, zero errors, same steps): the comparison and the per-run
//     bookkeeping are right, and the runs are deterministic across worker threads;
//   * the loose candidates differ from the reference by a finite, non-zero amount;
//   * on-jump at 1e-8 keeps every first alarm, counts its continuations, and its errors stay
//     small against the rule's health bound;
//   * the alarm columns found include the four of the paper's residuals;
//   * the recommendations are the rule applied to each policy's rows, and the CSV has a row
//     per candidate.
#include "studies/bench/tolerance_study.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

TEST(BenchToleranceStudy, SmallEnsembleEndToEnd) {
  ToleranceStudyOptions o;
  o.missions = {MissionKind::kStraight};
  o.runs_per_group = 1;  // 6 groups (every fault type) x 1 run
  o.duration_s = 12.0;  // onsets in [3, 8] s: short missions keep the test near 10 s
  o.onset_min_s = 3.0;
  o.onset_max_s = 8.0;
  o.rtols = {1e-3, 1e-8};
  o.restarts = {ParseRestartCandidate("every-sample"), ParseRestartCandidate("on-jump")};
  o.threads = 2;
  const ToleranceStudyReport rep = RunToleranceStudy(o);

  ASSERT_EQ(rep.runs, 6);
  ASSERT_EQ(rep.rows.size(), 4u);  // (every-sample, on-jump) x (1e-3, 1e-8)
  for (const char* c : {"alarm_psi", "static_alarm_psi", "alarm_V", "static_alarm_V"})
    EXPECT_NE(std::find(rep.alarm_columns.begin(), rep.alarm_columns.end(), c), rep.alarm_columns.end()) << c;

  const ToleranceRow& same = rep.rows[1];
  EXPECT_EQ(same.rtol, 1e-8);
  EXPECT_EQ(same.restart.policy, RestartPolicy::kEverySample);
  EXPECT_EQ(same.continuations, 0);
  EXPECT_EQ(same.runs, 6);
  EXPECT_EQ(same.identical, 6);
  EXPECT_EQ(same.status_differs, 0);
  EXPECT_EQ(same.max_error_R_psi_rad, 0.0);
  EXPECT_EQ(same.max_error_R_V_m_s, 0.0);
  EXPECT_EQ(same.max_error_H, 0.0);
  EXPECT_EQ(static_cast<double>(same.steps), rep.reference_steps);
  for (long n : same.identical_per_column) EXPECT_EQ(n, 6);

  const ToleranceRow& loose = rep.rows[0];
  EXPECT_EQ(loose.runs, 6);
  EXPECT_LT(loose.steps, same.steps);  // a looser tolerance takes fewer steps
  for (double e : {loose.max_error_R_psi_rad, loose.max_error_R_V_m_s, loose.max_error_H}) {
    EXPECT_TRUE(std::isfinite(e));
    EXPECT_GT(e, 0.0);
  }
  EXPECT_LE(loose.identical, loose.runs);

  const ToleranceRow& on_jump = rep.rows[3];
  EXPECT_EQ(on_jump.restart.policy, RestartPolicy::kOnJump);
  EXPECT_EQ(on_jump.rtol, 1e-8);
  EXPECT_EQ(on_jump.identical, 6);
  EXPECT_EQ(on_jump.status_differs, 0);
  EXPECT_GE(on_jump.continuations, 0);
  // A tenth of the rule's bound: at the reference rtol the policy alone moves H by far less.
  EXPECT_LT(on_jump.max_error_H, 0.1 * rep.rule.max_health_error);

  ASSERT_EQ(rep.recommended_rtol.size(), 2u);
  EXPECT_EQ(rep.recommended_rtol[0], RecommendRtol(rep.RowsOf(0), rep.rule));
  EXPECT_EQ(rep.recommended_rtol[1], RecommendRtol(rep.RowsOf(1), rep.rule));
  ASSERT_TRUE(rep.recommended_rtol[0].has_value());  // rtol 1e-8 itself always qualifies
  EXPECT_TRUE(rep.Recommended(rep.rows[1]) || rep.Recommended(rep.rows[0]));

  const std::string csv = ToleranceCsv(rep);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);  // header + 4 rows
  EXPECT_NE(csv.find("on-jump:1,"), std::string::npos);
  EXPECT_NE(csv.find("identical_alarm_psi"), std::string::npos);
  const std::string section = ToleranceReadmeSection(rep);
  EXPECT_EQ(section.rfind(kToleranceSectionBegin, 0), 0u);
  EXPECT_NE(section.find(kToleranceSectionEnd), std::string::npos);
}

}  // namespace
}  // namespace roverhm
