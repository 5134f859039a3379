// P = η ΣV, binary entropy in bits, H = 1 − h(P) in paper and monotone modes (paper §IV).
#include "core/monitor/health.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

constexpr double kHealthHandTol = 1e-12;  // hand values quoted to 12 significant digits

TEST(BinaryEntropy, HandValuesAndLimits) {
  EXPECT_EQ(BinaryEntropyBits(0.0), 0.0);  // 0·log 0 = 0, no NaN
  EXPECT_EQ(BinaryEntropyBits(1.0), 0.0);
  EXPECT_EQ(BinaryEntropyBits(0.5), 1.0);
  // h(0.25) = 0.25·2 + 0.75·log₂(4/3) = 0.811278124459.
  EXPECT_NEAR(BinaryEntropyBits(0.25), 0.811278124459, kHealthHandTol);
  EXPECT_NEAR(BinaryEntropyBits(0.1), 0.468995593589, kHealthHandTol);
}

TEST(CalcHealth, ProbabilityAndHealthFromVitals) {
  HealthParams p;  // η = 1/4, paper mode
  const VitalValues v{0.1, 0.2, 0.3, 0.4};
  const HealthValue h = CalcHealth(p, v);
  EXPECT_NEAR(h.probability, 0.25, kHealthHandTol);
  EXPECT_NEAR(h.health_raw, 1.0 - 0.811278124459, kHealthHandTol);
  // All vitals at 0: P = 0, perfectly healthy.
  EXPECT_EQ(CalcHealth(p, VitalValues{}).health_raw, 1.0);
}

TEST(CalcHealth, PaperModeRisesAgainAboveOneHalfMonotoneDoesNot) {
  // Paper: 1 − h is symmetric about P = 0.5, so "all vitals degraded" (P = 0.9) looks as healthy
  // as "mostly nominal" (P = 0.1).
  const double paper_09 = HealthFromProbability(0.9, HealthMode::kPaper);
  const double paper_01 = HealthFromProbability(0.1, HealthMode::kPaper);
  EXPECT_NEAR(paper_09, paper_01, kHealthHandTol);
  EXPECT_NEAR(paper_09, 0.531004406411, kHealthHandTol);
  EXPECT_GT(paper_09, HealthFromProbability(0.5, HealthMode::kPaper));
  // Monotone: stays at the P = 0.5 value, 0.
  EXPECT_EQ(HealthFromProbability(0.5, HealthMode::kMonotone), 0.0);
  EXPECT_EQ(HealthFromProbability(0.9, HealthMode::kMonotone), 0.0);
  EXPECT_EQ(HealthFromProbability(1.0, HealthMode::kMonotone), 0.0);
  // Identical below 0.5.
  EXPECT_EQ(HealthFromProbability(0.3, HealthMode::kMonotone),
            HealthFromProbability(0.3, HealthMode::kPaper));
  // Non-increasing over [0, 1] in monotone mode; not so in paper mode.
  double prev_mono = 2.0;
  bool paper_increased = false;
  double prev_paper = 2.0;
  for (int i = 0; i <= 100; ++i) {
    const double P = i / 100.0;
    const double m = HealthFromProbability(P, HealthMode::kMonotone);
    const double q = HealthFromProbability(P, HealthMode::kPaper);
    EXPECT_LE(m, prev_mono) << "P = " << P;
    paper_increased = paper_increased || q > prev_paper;
    prev_mono = m;
    prev_paper = q;
  }
  EXPECT_TRUE(paper_increased);
}

TEST(CalcHealth, ProbabilitySaturatesAtOne) {
  HealthParams p;
  p.eta = 1.0;
  const HealthValue h = CalcHealth(p, VitalValues{1.0, 1.0, 1.0, 1.0});
  EXPECT_EQ(h.probability, 1.0);
  EXPECT_EQ(h.health_raw, 1.0);  // paper mode at P = 1: the symmetric artefact in full
  p.mode = HealthMode::kMonotone;
  EXPECT_EQ(CalcHealth(p, VitalValues{1.0, 1.0, 1.0, 1.0}).health_raw, 0.0);
}

TEST(HealthParams, ValidateNamesTheField) {
  HealthParams p;
  p.eta = 1.5;
  try {
    p.Validate("monitor.health");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("monitor.health.eta = 1.5"), std::string::npos) << e.what();
  }
  p = HealthParams{};
  p.filter_damping = 0.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  const FilterSpec f = HealthParams{}.FilterSpecification();
  EXPECT_EQ(f.order, 2);
  EXPECT_EQ(f.kind, FilterKind::kLowPass);
  EXPECT_EQ(f.damping, 1.0);
}

}  // namespace
}  // namespace roverhm
