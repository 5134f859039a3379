// The bisection core of `roverhm detectability` (studies/detectability/bisection.h) on synthetic
// detection-probability curves with closed-form answers, no simulation.
#include "studies/detectability/bisection.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
constexpr double kZ95OneSided = 1.6448536269514722;  // Φ⁻¹(0.95)
constexpr double kRatioTolerance = 1e-12;            // exp/log round-off on the grid ratio

// P(m) = Φ((m − m0)/s): the 95 % magnitude is m0 + 1.645 s, inside the final interval (L, U],
// whose ratio U/L is (hi/lo)^(1/2^K).
TEST(Bisection, FindsTheClosedFormThresholdOfANormalCdf) {
  const double m0 = 2.0, s = 0.5, answer = m0 + kZ95OneSided * s;  // 2.822…
  BisectionOptions o;
  o.lo = 0.1;
  o.hi = 100;
  o.probability = 0.95;
  for (int steps : {1, 3, 6, 9}) {
    o.steps = steps;
    int calls = 0;
    const BisectionResult r = BisectMinimumMagnitude(o, [&](double m) {
      ++calls;
      return Phi((m - m0) / s);
    });
    ASSERT_EQ(r.status, BisectionResult::Status::kFound) << steps;
    EXPECT_EQ(calls, 1 + steps);
    EXPECT_EQ(r.evaluations.size(), static_cast<size_t>(1 + steps));
    EXPECT_LT(r.lower, answer) << steps;
    EXPECT_GE(r.magnitude, answer) << steps;
    EXPECT_NEAR(std::log(r.magnitude / r.lower), std::log(o.hi / o.lo) / std::pow(2.0, steps), kRatioTolerance)
        << steps;
    // One step only halves [0.1, 100] once: √10 meets p*, nothing below was evaluated.
    EXPECT_EQ(r.at_floor, steps == 1) << steps;
  }
  // 9 steps on a ratio of 1000: within 1.4 % of the exact answer.
  o.steps = 9;
  const BisectionResult fine = BisectMinimumMagnitude(o, [&](double m) { return Phi((m - m0) / s); });
  EXPECT_NEAR(fine.magnitude, answer, 0.014 * answer);
}

TEST(Bisection, ReportsAboveTheBracketWhenItsTopIsNotDetected) {
  BisectionOptions o;
  o.lo = 1;
  o.hi = 10;
  o.steps = 4;
  int calls = 0;
  const BisectionResult r = BisectMinimumMagnitude(o, [&](double m) {
    ++calls;
    return Phi((m - 50) / 5);  // 95 % at 58 > hi
  });
  EXPECT_EQ(r.status, BisectionResult::Status::kAboveBracket);
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(std::isnan(r.magnitude));
  EXPECT_EQ(r.evaluations.front().magnitude, 10);
}

TEST(Bisection, FlagsAThresholdBelowTheBracketFloor) {
  BisectionOptions o;
  o.lo = 1;
  o.hi = 16;
  o.steps = 4;
  const BisectionResult r = BisectMinimumMagnitude(o, [](double) { return 1.0; });
  EXPECT_EQ(r.status, BisectionResult::Status::kFound);
  EXPECT_TRUE(r.at_floor);
  EXPECT_EQ(r.lower, 1);
  EXPECT_NEAR(r.magnitude, std::pow(16.0, 1.0 / 16.0), 1e-12);  // first point of the 2^4 grid
}

TEST(Bisection, NaNProbabilityCountsAsNotMet) {
  BisectionOptions o;
  o.lo = 1;
  o.hi = 4;
  o.steps = 2;
  const BisectionResult r = BisectMinimumMagnitude(o, [](double m) { return m > 3.5 ? 1.0 : NAN; });
  EXPECT_EQ(r.status, BisectionResult::Status::kFound);
  EXPECT_EQ(r.magnitude, 4);
  EXPECT_FALSE(r.evaluations[1].met);
}

// The tree nodes name log-grid points: node 1 = √(lo·hi), nodes 2, 3 the quarter points, …; the
// stepper visits exactly the nodes whose magnitudes the pure function was called with.
TEST(Bisection, NodesAreTheLogGridAndTheStepperMatchesThePureFunction) {
  EXPECT_DOUBLE_EQ(BisectionNodeMagnitude(1, 16, 0), 16);
  EXPECT_NEAR(BisectionNodeMagnitude(1, 16, 1), 4, 1e-12);
  EXPECT_NEAR(BisectionNodeMagnitude(1, 16, 2), 2, 1e-12);
  EXPECT_NEAR(BisectionNodeMagnitude(1, 16, 3), 8, 1e-12);
  EXPECT_NEAR(BisectionNodeMagnitude(1, 16, 7), std::pow(16.0, 7.0 / 8.0), 1e-12);
  BisectionOptions o;
  o.lo = 0.5;
  o.hi = 50;
  o.steps = 5;
  auto p = [](double m) { return Phi((m - 7) / 2); };
  const BisectionResult pure = BisectMinimumMagnitude(o, p);
  LogBisection b(o);
  size_t i = 0;
  while (!b.done()) {
    ASSERT_LT(i, pure.evaluations.size());
    EXPECT_EQ(b.NextNode(), pure.evaluations[i].node);
    EXPECT_DOUBLE_EQ(b.NextMagnitude(), pure.evaluations[i].magnitude);
    EXPECT_DOUBLE_EQ(BisectionNodeMagnitude(o.lo, o.hi, b.NextNode()), b.NextMagnitude());
    b.Report(p(b.NextMagnitude()));
    ++i;
  }
  EXPECT_EQ(i, pure.evaluations.size());
  EXPECT_EQ(b.result().magnitude, pure.magnitude);
  for (const BisectionEvaluation& e : pure.evaluations) EXPECT_LT(e.node, 1 << o.steps);
}

TEST(Bisection, OptionsAreValidatedWithTheFieldNamed) {
  auto message = [](BisectionOptions o) {
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BisectionOptions o;
  o.lo = 0;
  EXPECT_NE(message(o).find("lower end"), std::string::npos);
  o.lo = 2;
  o.hi = 1;
  EXPECT_NE(message(o).find("upper end"), std::string::npos);
  o.hi = 3;
  o.steps = 0;
  EXPECT_NE(message(o).find("steps"), std::string::npos);
  o.steps = 2;
  o.probability = 1.5;
  EXPECT_NE(message(o).find("probability"), std::string::npos);
  o.probability = 0.9;
  EXPECT_EQ(message(o), "");
}

}  // namespace
}  // namespace roverhm
