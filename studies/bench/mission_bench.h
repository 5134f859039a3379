// Mission benchmarks of `roverhm bench`: what one rover mission costs to integrate.
//   plant    one rover, no observer, no monitor (the `simulate` system, 24 states)
//   coupled  rover + observer + monitor (the `run` system, 82 states)
// on the straight mission (60 s limit, default tolerances), for several solver and restart
// configurations (integrators/hybrid_driver.h: every-sample or on-jump). Reports wall time,
// real-time factor, steps, RHS and Jacobian evaluations, linear setups, Newton convergence
// failures, the samples integrated across without a restart, and where the time goes: RHS
// and Jacobian time estimated as counts × unit cost (unit costs measured by a separate timing
// loop on a mid-mission state), the rest being CVODE's own work (Newton iterations, LU
// factorisations and solves, restarts) and the per-sample host work.
//
// Further rows per system bound what the architecture can reach:
//   * "klu, ideal sensors"  default tolerances, no sensor noise: the held voltages move only as
//                           much as the dynamics make them (the observer's own cost);
//   * "klu, loose tol"      rtol 1e-3, atol scale 1e-3 (a thousand and a hundred times the
//                           defaults);
//   * "floor"               both, restarting at every sample;
//   * "floor, on-jump"      both, keeping the history across samples: the per-sample floor.
// Every row's accuracy is measured against an rtol 1e-8 run with the same sensors, restarting
// at every sample: position, and for the coupled system the residuals R_psi, R_V and the
// health H, sample by sample.
#pragma once

#include <string>
#include <vector>

namespace roverhm {

struct MissionBenchRow {
  std::string system, solver, restart;
  double wall_s = 0, simulated_s = 0;
  long steps = 0, rhs = 0, rhs_jac = 0, jac = 0, setups = 0, samples = 0;
  long nonlinear_conv_failures = 0, continuations = 0;
  double rhs_time_s = 0, jac_time_s = 0;  // estimated
  double max_position_error_m = 0;        // vs the tight-tolerance reference run
  double max_heading_residual_error_rad = 0, max_velocity_residual_error_m_s = 0,
         max_health_error = 0;            // coupled only (0 for the plant)
  std::string status;
  double MicrosecondsPerSample() const { return 1e6 * wall_s / static_cast<double>(samples > 0 ? samples : 1); }
};

// Runs the benchmark; `repeat` = best-of count; `duration_s` caps the simulated time.
std::vector<MissionBenchRow> RunMissionBench(double duration_s, int repeat);
std::string MissionBenchTable(const std::vector<MissionBenchRow>& rows);
std::string MissionBenchCsv(const std::vector<MissionBenchRow>& rows);

}  // namespace roverhm
