// Hybrid-system driver: the simulation loop of every roverhm simulation.
//
// Given a HybridSystem with sample period T_s and scheduled event times e_j, it
//   1. calls OnSample(0, t_0, x) before integrating;
//   2. repeatedly integrates to the next stop  t* = min(t_{k+1}, next e_j, t_final), where
//      t_k = t_0 + k·T_s is computed from k (never accumulated, so no drift over 10^6 samples);
//      the integrator never steps past t* (CVODE stop time);
//   3. at t* applies the events due (OnEvent, in order), then the sample update (OnSample)
//      if t* is a sample instant, then either re-initialises the integrator (Reset) or lets
//      it continue with its history (ContinueAfterInputChange), by RestartOptions below;
//   4. stops at t_final, when the system asks to stop, when a root function fires and
//      OnRoot asks to stop (tip-over), or when the integrator fails.
// Two stops closer than time_tolerance·max(1, |t|) are merged into one.
//
// Restart policy. A sample changes the held inputs u, so the right-hand side jumps there by
// Δf = f(x; u_k) − f(x; u_{k−1}) (HybridSystem::CalcHeldInputJump) while x stays continuous:
// the solution has a kink, x(t_k + s) = p(t_k + s) + s·Δf + O(s²), where p continues the
// smooth solution the integrator's history describes.
//   * every-sample: Reset at every sample (CVodeReInit: BDF order 1, a fresh step estimate
//     and Jacobian). Always correct; what it costs is docs/numerics.md §2.
//   * on-jump: keep the history when the kink is small against the tolerance. The BDF formula
//     of order q, x_n = Σ_{j≥1} a_j x_{n−j} + h β_q f_n (Σ a_j = 1, exact for polynomials of
//     degree ≤ q), applied to the kink s·Δf on a history that lies before it, leaves the
//     residual (1 − β_q)·h·Δf in its first step (β_q = 1, 2/3, 6/11, 12/25, 60/137 for
//     q = 1..5, so 1 − β_q ≤ 0.56; steps whose history straddles the kink leave less, and
//     none from step q on). For a stiff component (h|λ| > 1) the whole response to the jump
//     is at most |Δf|/|λ| < h|Δf|. In CVODE's error norm, ‖v‖_W = sqrt(mean_i (v_i w_i)²)
//     with w_i = 1/(rtol |x_i| + atol_i), both are bounded by
//         J = h·‖Δf‖_W,        h = min(the integrator's next step, T_s),
//     so for J ≤ jump_bound (default 1) the kink's error is at most the size of the local
//     error the integrator accepts in any one step (about half of it for the non-stiff
//     components), whether or not its error estimate sees it. Above the bound the driver
//     restarts: accuracy there would rest on CVODE's error estimate, which is built for
//     smooth solutions (measured on the missions, the errors grow with the bound;
//     docs/numerics.md §2), and a large J makes the error test fail, and CVODE drop to order
//     1 after three failures, anyway.
//     Whatever J is, the driver restarts after an event (fault onsets jump the parameters), a
//     root, a sample that changed x in place, and when the system cannot report Δf.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

#include "core/system/hybrid_system.h"
#include "integrators/integrator.h"

namespace roverhm {

enum class HybridStatus {
  kCompleted,       // reached t_final
  kStoppedBySystem, // OnSample/OnEvent asked to stop (e.g. mission complete, left terrain)
  kStoppedByRoot,   // a root function fired and OnRoot asked to stop (e.g. tip-over)
  kSolverFailure    // the integrator failed (flag name and time in the report)
};
const char* ToString(HybridStatus s);

// When the integrator is re-initialised at a sample (header comment).
enum class RestartPolicy { kEverySample, kOnJump };
const char* ToString(RestartPolicy p);
// "every-sample|on-jump"; throws std::invalid_argument naming `option` otherwise.
RestartPolicy ParseRestartPolicy(const std::string& s, const std::string& option);

struct RestartOptions {
  RestartPolicy policy = RestartPolicy::kEverySample;
  // on-jump: restart when J = h·‖Δf‖_W exceeds this (dimensionless, tolerance units), ≥ 0.
  double jump_bound = 1.0;
  // Throws std::invalid_argument naming "integrator.restart_jump_bound".
  void Validate() const;
};

struct HybridDriverOptions {
  double t_start_s = 0.0;
  double t_final_s = 1.0;           // > t_start_s
  double time_tolerance = 1e-12;    // relative; stops closer than this are one stop
  RestartOptions restart;
  // Called after every sample update (progress bars, logging); may be empty.
  std::function<void(long k, double t, const Eigen::VectorXd& x)> on_sample;
  void Validate() const;
};

struct HybridReport {
  HybridStatus status = HybridStatus::kCompleted;
  double t_end_s = 0.0;         // time reached
  std::string message;          // stop reason or failure text ("CV_CONV_FAILURE at t = ...")
  std::string flag_name;        // integrator flag on failure
  long samples = 0;             // OnSample calls
  long events = 0;              // OnEvent calls
  // on-jump: samples restarted because J exceeded the bound (the other restarts: events,
  // roots, state resets); the samples continued are stats.continuations.
  long jump_restarts = 0;
  double max_continued_jump = 0.0;  // largest J continued across
  IntegratorStats stats;        // integrator counters over the run
  double wall_s = 0.0;
  bool ok() const { return status != HybridStatus::kSolverFailure; }
};

// Runs `system` from x (dim StateSize()) at options.t_start_s; x holds the final state on
// return. The integrator must have been made for `system`.
HybridReport RunHybrid(HybridSystem& system, Integrator& integrator, Eigen::VectorXd& x,
                       const HybridDriverOptions& options);

}  // namespace roverhm
