// The Monte Carlo plots (studies/montecarlo/study_report.cc): roc marks the default operating
// point (threshold scale 1), delay names the fault types on its axis and, without any detected
// faulty run, says why in its title. Checked on the written gnuplot scripts (written with or
// without gnuplot on PATH).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "studies/montecarlo/study_report.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;

fs::path PlotTempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("roverhm_plot_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ReportRow Row(const std::string& fault, const std::string& kind, double median, double p90) {
  ReportRow r;
  r.fault_type = fault;
  r.mission = "all";
  r.residual = "any";
  r.kind = kind;
  r.runs = 4;
  r.delay_median_s = median;
  r.delay_p90_s = p90;
  return r;
}

StudyReport Report(double median) {
  StudyReport rep;
  rep.total_runs = rep.ok_runs = 8;
  for (const char* kind : {"adaptive", "static"}) {
    rep.rows.push_back(Row("none", kind, NAN, NAN));
    rep.rows.push_back(Row("gyro-offset", kind, median, median * 2));
    RocCurve c;
    c.fault_type = "gyro-offset";
    c.kind = kind;
    c.scale = {0.5, 1.0, 2.0};
    c.false_alarm_rate = {0.5, 0.25, 0.0};
    c.detection_rate = {1.0, 0.75, 0.25};
    rep.roc.push_back(c);
  }
  return rep;
}

TEST(StudyReportPlots, RocMarksScaleOneAndDelayNamesTheFaultTypes) {
  const fs::path dir = PlotTempDir("data");
  WriteStudyReport(Report(0.4), Provenance{}, dir.string(), "t");
  const std::string roc = Read(dir / "roc.gp");
  EXPECT_NE(roc.find("title 'adaptive at scale 1 (default)'"), std::string::npos) << roc;
  EXPECT_NE(roc.find("title 'static at scale 1 (default)'"), std::string::npos) << roc;
  // The marked point is the curve's point at scale 1: (0.25, 0.75).
  EXPECT_NE(Read(dir / "roc.dat").find("0.25 0.75\n"), std::string::npos);
  const std::string delay = Read(dir / "delay.gp");
  EXPECT_NE(delay.find("set xtics ('gyro-offset' 0)"), std::string::npos) << delay;
  EXPECT_EQ(delay.find("no data"), std::string::npos) << delay;
  fs::remove_all(dir);
}

TEST(StudyReportRoc, BestWithinBudgetTakesTheHighestDetectionAtOrBelowTheBudget) {
  RocCurve c;
  c.scale = {0.5, 0.8, 1.0, 2.0};
  c.false_alarm_rate = {0.5, 0.05, 0.01, NAN};  // NaN: no reference runs at that scale
  c.detection_rate = {1.0, 0.9, 0.6, 0.2};
  const RocPoint at5 = BestWithinBudget(c, 0.05);  // the budget itself is within it
  EXPECT_EQ(at5.scale, 0.8);
  EXPECT_EQ(at5.detection_rate, 0.9);
  EXPECT_EQ(BestWithinBudget(c, 0.02).scale, 1.0);
  EXPECT_EQ(BestWithinBudget(c, 0.001).scale, 0.0);  // none within the budget
  // The report prints the table: detection (scale) per kind and budget.
  const std::string md = Report(0.4).ToMarkdown();
  EXPECT_NE(md.find("ROC at a false-alarm budget"), std::string::npos) << md;
  // Report()'s curves: only scale 2 (FA 0, detection 0.25) is within either budget.
  EXPECT_NE(md.find("| gyro-offset | 0.250 (2) | 0.250 (2) | 0.250 (2) | 0.250 (2) |"), std::string::npos) << md;
}

TEST(StudyReportPlots, DelayWithoutDetectionsSaysWhyInItsTitle) {
  const fs::path dir = PlotTempDir("nodetect");
  WriteStudyReport(Report(NAN), Provenance{}, dir.string(), "t");
  const std::string delay = Read(dir / "delay.gp");
  EXPECT_NE(delay.find("no data: no faulty run was detected"), std::string::npos) << delay;
  fs::remove_all(dir);

  const fs::path nominal = PlotTempDir("nominal");
  StudyReport only_nominal;
  only_nominal.total_runs = only_nominal.ok_runs = 4;
  only_nominal.rows.push_back(Row("none", "adaptive", NAN, NAN));
  WriteStudyReport(only_nominal, Provenance{}, nominal.string(), "t");
  EXPECT_NE(Read(nominal / "delay.gp").find("no data: the study has no faulty runs"), std::string::npos);
  fs::remove_all(nominal);
}

}  // namespace
}  // namespace roverhm
