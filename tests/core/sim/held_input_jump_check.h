// Test helper: a HybridSystem's CalcHeldInputJump against its own right-hand side. At sample k
// the reported jump must be f(t_k, x; u_k) − f(t_k, x; u_{k−1}), the right-hand side after the
// sample minus before it, at the state the sample leaves (the driver compares it with the
// tolerance to decide whether to restart, integrators/hybrid_driver.h).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "core/system/hybrid_system.h"

namespace roverhm {

// Runs OnSample(k, t, x) between two CalcDerivatives and compares; returns ‖jump‖∞ so the
// caller can require that the inputs moved. The rovers' jump is ΔV/L, exact, and the monitor's
// the difference of two evaluations, so the only difference is the rounding of f's other
// terms: 1e-12 relative to |f| (a few ulps of the largest term of a row).
inline double ExpectHeldInputJumpIsTheRhsDifference(HybridSystem& sys, long k, double t,
                                                    Eigen::VectorXd& x) {
  const int n = sys.StateSize();
  Eigen::VectorXd before(n), after(n), jump = Eigen::VectorXd::Constant(n, 1e300);
  sys.CalcDerivatives(t, x, before);
  const Eigen::VectorXd x_before = x;
  sys.OnSample(k, t, x);
  EXPECT_EQ(x, x_before) << "sample " << k << " changed the state";
  sys.CalcDerivatives(t, x, after);
  EXPECT_TRUE(sys.CalcHeldInputJump(jump));
  for (int i = 0; i < n; ++i) {
    const double kTolerance = 1e-12 * (1.0 + std::abs(before[i]) + std::abs(after[i]));
    EXPECT_NEAR(jump[i], after[i] - before[i], kTolerance) << "sample " << k << ", state " << i;
  }
  return jump.lpNorm<Eigen::Infinity>();
}

}  // namespace roverhm
