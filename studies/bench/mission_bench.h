// Mission benchmarks of `roverhm bench`: the real-rover cost questions of the plant and
// monitor issues.
//   plant    one rover, no observer, no monitor (the `simulate` system, 24 states)
//   coupled  rover + observer + monitor (the `run` system, 54 states)
// on the straight mission (60 s limit, default tolerances), for several solver
// configurations. Reports wall time, real-time factor, steps, RHS and Jacobian evaluations,
// linear setups, and where the time goes: RHS and Jacobian time estimated as counts × unit
// cost (unit costs measured by a separate timing loop on a mid-mission state), the rest being
// CVODE's own work (Newton iterations, LU factorisations and solves, restarts).
//
// Three further rows per system bound what any tuning of this architecture can reach (CVODE
// stopped and re-initialised at every 20 ms sample, as the held voltages jump there):
//   * "klu, ideal sensors"  default tolerances, no sensor noise: the held voltages move only as
//                           much as the dynamics make them (the observer's own cost);
//   * "klu, loose tol"      rtol 1e-3, atol scale 1e-3 (ten and a hundred times the defaults);
//   * "floor"               both: the smallest transient a restart can meet.
// Every row's accuracy is measured against an rtol 1e-8 run with the same sensors: position,
// and for the coupled system the residuals R_psi, R_V and the health H, sample by sample.
#pragma once

#include <string>
#include <vector>

namespace roverhm {

struct MissionBenchRow {
  std::string system, solver;
  double wall_s = 0, simulated_s = 0;
  long steps = 0, rhs = 0, rhs_jac = 0, jac = 0, setups = 0, samples = 0;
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
