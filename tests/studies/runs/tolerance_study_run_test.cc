// The tolerance study end to end on a small real ensemble (label simulation): six 12 s
// straight missions, one per fault type, at a loose candidate (rtol 1e-3) and at the
// reference tolerance itself (rtol 1e-8), each against the rtol 1e-8 reference.
//   * the candidate equal to the reference reproduces it exactly (every first alarm identical,
//     zero errors, same steps): the comparison and the per-run bookkeeping are right, and the
//     runs are deterministic across worker threads;
//   * the loose candidate differs from the reference by a finite, non-zero amount;
//   * the alarm columns found include the four of the paper's residuals;
//   * the recommendation is the rule applied to the table, and the CSV has a row per candidate.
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
  o.threads = 2;
  const ToleranceStudyReport rep = RunToleranceStudy(o);

  ASSERT_EQ(rep.runs, 6);
  ASSERT_EQ(rep.rows.size(), 2u);
  for (const char* c : {"alarm_psi", "static_alarm_psi", "alarm_V", "static_alarm_V"})
    EXPECT_NE(std::find(rep.alarm_columns.begin(), rep.alarm_columns.end(), c), rep.alarm_columns.end()) << c;

  const ToleranceRow& same = rep.rows[1];
  EXPECT_EQ(same.rtol, 1e-8);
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

  EXPECT_EQ(rep.recommended_rtol, RecommendRtol(rep.rows, rep.rule));
  ASSERT_TRUE(rep.recommended_rtol.has_value());  // rtol 1e-8 itself always qualifies

  const std::string csv = ToleranceCsv(rep);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header + 2 rows
  EXPECT_NE(csv.find("identical_alarm_psi"), std::string::npos);
  const std::string section = ToleranceReadmeSection(rep);
  EXPECT_EQ(section.rfind(kToleranceSectionBegin, 0), 0u);
  EXPECT_NE(section.find(kToleranceSectionEnd), std::string::npos);
}

}  // namespace
}  // namespace roverhm
