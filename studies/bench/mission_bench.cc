#include "studies/bench/mission_bench.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "core/plant/rover_plant_system.h"
#include "mission/mission_runner.h"

namespace roverhm {

namespace {

using Clock = std::chrono::steady_clock;

// Unit costs of one rover RHS and one rover Jacobian at a moving state on the default terrain.
void RoverUnitCosts(const std::shared_ptr<const Terrain>& terrain, double* rhs_s, double* jac_s) {
  auto model = std::make_shared<RoverModel>(DefaultRoverParameters(), terrain);
  RoverPlantSystem sys(model);
  RoverWorkspace ws;
  Eigen::VectorXd x = model->CalcRestingState(1.0, 1.0, 0.5, ws);
  x[RoverState::kU] = 0.25;
  for (int w = 0; w < kWheelCount; ++w) {
    x[RoverState::WheelSpeed(w)] = 3.9;
    x[RoverState::MotorCurrent(w)] = 0.2;
  }
  sys.SetInputs(RoverInputs::Uniform(2.4));
  Eigen::VectorXd f(RoverState::kSize);
  Eigen::MatrixXd J(RoverState::kSize, RoverState::kSize);
  const int n_rhs = 20000, n_jac = 2000;
  auto t0 = Clock::now();
  for (int i = 0; i < n_rhs; ++i) {
    x[0] += 1e-9;
    sys.CalcDerivatives(0.0, x, f);
  }
  *rhs_s = std::chrono::duration<double>(Clock::now() - t0).count() / n_rhs;
  t0 = Clock::now();
  for (int i = 0; i < n_jac; ++i) {
    x[0] += 1e-9;
    sys.CalcDenseJacobian(0.0, x, J);
  }
  *jac_s = std::chrono::duration<double>(Clock::now() - t0).count() / n_jac;
}

struct Variant {
  const char* name;
  LinearSolverKind ls;
  JacobianKind jk;
  double rtol = 0, atol_scale = 0;  // 0: the RunConfig defaults
  bool ideal_sensors = false;
  bool reuse_jacobian = false;       // IntegratorOptions::reuse_jacobian_across_resets
  bool raw_navigation = false;  // navigation.mode: raw (the controllers read the noisy samples)
  RestartPolicy restart = RestartPolicy::kEverySample;  // with the default jump bound
};

double MaxAbsDifference(const TimeSeries& a, const TimeSeries& b, Signal column) {
  const auto u = a.Column(column), v = b.Column(column);
  double e = 0;
  for (size_t i = 0; i < std::min(u.size(), v.size()); ++i) e = std::max(e, std::abs(u[i] - v[i]));
  return e;
}

}  // namespace

std::vector<MissionBenchRow> RunMissionBench(double duration_s, int repeat) {
  RunConfig base;
  base.mission = MakeMission(MissionKind::kStraight);
  base.mission.duration_s = std::min(duration_s, base.mission.duration_s);
  RunOptions ro;
  ro.terrain = BuildTerrain(base.terrain);
  double rhs_unit = 0, jac_unit = 0;
  RoverUnitCosts(ro.terrain, &rhs_unit, &jac_unit);

  const Variant variants[] = {
      {"dense, analytic J", LinearSolverKind::kDense, JacobianKind::kAnalytic},
      {"dense, grouped DQ", LinearSolverKind::kDense, JacobianKind::kDifferenceQuotient},
      {"klu, analytic J", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic},
      {"klu, grouped DQ", LinearSolverKind::kSparseKlu, JacobianKind::kDifferenceQuotient},
      {"klu, ideal sensors", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic, 0, 0, true},
      {"klu, loose tol", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic, 1e-3, 1e-3},
      {"floor", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic, 1e-3, 1e-3, true},
      {"klu, on-jump", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic, 0, 0, false, false,
       false, RestartPolicy::kOnJump},
      {"floor, on-jump", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic, 1e-3, 1e-3, true,
       false, false, RestartPolicy::kOnJump},
      {"klu, J reused across restarts", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic, 0, 0,
       false, true},
      {"klu, raw navigation", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic, 0, 0, false,
       false, true},
  };
  std::vector<MissionBenchRow> rows;
  for (const char* system : {"plant", "coupled"}) {
    RunConfig sys_cfg = base;
    sys_cfg.observer = std::string(system) == "plant" ? ObserverMode::kNone : ObserverMode::kClosedLoop;
    const int rovers = sys_cfg.observer == ObserverMode::kNone ? 1 : 2;
    // Tight references for the accuracy columns, one per sensor and navigation setting (the
    // navigation mode changes the closed loop itself).
    std::optional<RunResult> reference[4];
    for (const Variant& v : variants) {
      RunConfig c = sys_cfg;
      if (v.ideal_sensors) c.sensors = SensorParams::Ideal();
      if (v.raw_navigation) c.navigation.mode = NavigationMode::kRaw;
      std::optional<RunResult>& ref =
          reference[(v.ideal_sensors ? 1 : 0) + (v.raw_navigation ? 2 : 0)];
      if (!ref) {
        RunConfig ref_cfg = c;
        ref_cfg.integrator.rtol = 1e-8;
        ref_cfg.atol_scale = 1e-9;
        ref = RunMission(ref_cfg, ro);
      }
      c.integrator.linear_solver = v.ls;
      c.integrator.jacobian = v.jk;
      c.integrator.reuse_jacobian_across_resets = v.reuse_jacobian;
      c.restart.policy = v.restart;
      if (v.rtol > 0) c.integrator.rtol = v.rtol;
      if (v.atol_scale > 0) c.atol_scale = v.atol_scale;
      const auto rx = ref->series.Column(Signal::kX), ry = ref->series.Column(Signal::kY);
      MissionBenchRow best;
      best.wall_s = 1e300;
      for (int k = 0; k < repeat; ++k) {
        const RunResult r = RunMission(c, ro);
        if (r.report.wall_s >= best.wall_s) continue;
        const IntegratorStats& s = r.report.stats;
        best.system = system;
        best.solver = v.name;
        best.restart = ToString(v.restart);
        best.nonlinear_conv_failures = s.nonlinear_conv_failures;
        best.continuations = s.continuations;
        best.wall_s = r.report.wall_s;
        best.simulated_s = r.report.t_end_s;
        best.steps = s.steps;
        best.rhs = s.rhs_evals;
        best.rhs_jac = s.rhs_evals_jacobian;
        best.jac = s.jac_evals;
        best.setups = s.linear_setups;
        best.samples = r.report.samples;
        best.rhs_time_s = (s.rhs_evals + s.rhs_evals_jacobian) * rovers * rhs_unit;
        best.jac_time_s = v.jk == JacobianKind::kAnalytic ? s.jac_evals * rovers * jac_unit : 0.0;
        best.status = r.BriefReport();
        const auto x = r.series.Column(Signal::kX), y = r.series.Column(Signal::kY);
        best.max_position_error_m = 0;
        for (size_t i = 0; i < std::min(x.size(), rx.size()); ++i)
          best.max_position_error_m =
              std::max(best.max_position_error_m, std::hypot(x[i] - rx[i], y[i] - ry[i]));
        if (r.monitored) {
          best.max_heading_residual_error_rad = MaxAbsDifference(r.series, ref->series, Signal::kHeadingResidual);
          best.max_velocity_residual_error_m_s = MaxAbsDifference(r.series, ref->series, Signal::kVelocityResidual);
          best.max_health_error = MaxAbsDifference(r.series, ref->series, Signal::kHealth);
        }
      }
      rows.push_back(best);
    }
  }
  std::printf("unit costs on the default terrain: rover RHS %.2f us, rover Jacobian (autodiff) %.2f us\n",
              rhs_unit * 1e6, jac_unit * 1e6);
  return rows;
}

std::string MissionBenchTable(const std::vector<MissionBenchRow>& rows) {
  std::string s;
  char line[400];
  std::snprintf(line, sizeof line, "%-8s %-30s %8s %7s %7s %6s %8s %8s %6s %7s %5s %6s %7s %6s %6s %6s %9s %9s %9s %9s\n",
                "system", "solver", "wall ms", "RTF", "steps", "st/smp", "rhs", "rhs(J)", "jac",
                "setups", "ncf", "cont", "us/smp", "%rhs", "%jac", "%rest", "pos err m", "R_psi err",
                "R_V err", "H err");
  s += line;
  for (const auto& r : rows) {
    const double rest = std::max(0.0, r.wall_s - r.rhs_time_s - r.jac_time_s);
    std::snprintf(line, sizeof line,
                  "%-8s %-30s %8.1f %7.0f %7ld %6.1f %8ld %8ld %6ld %7ld %5ld %6ld %7.1f %6.0f %6.0f %6.0f %9.2e %9.2e %9.2e %9.2e\n",
                  r.system.c_str(), r.solver.c_str(), r.wall_s * 1e3, r.simulated_s / r.wall_s,
                  r.steps, static_cast<double>(r.steps) / std::max(1L, r.samples), r.rhs, r.rhs_jac,
                  r.jac, r.setups, r.nonlinear_conv_failures, r.continuations,
                  r.MicrosecondsPerSample(), 100 * r.rhs_time_s / r.wall_s,
                  100 * r.jac_time_s / r.wall_s, 100 * rest / r.wall_s, r.max_position_error_m,
                  r.max_heading_residual_error_rad, r.max_velocity_residual_error_m_s, r.max_health_error);
    s += line;
  }
  return s;
}

std::string MissionBenchCsv(const std::vector<MissionBenchRow>& rows) {
  std::string s =
      "system,solver,restart,wall_s,simulated_s,real_time_factor,steps,samples,rhs_evals,"
      "rhs_evals_jacobian,jac_evals,linear_setups,nonlinear_conv_failures,continuations,"
      "us_per_sample,rhs_time_s_est,jac_time_s_est,max_position_error_m,"
      "max_heading_residual_error_rad,max_velocity_residual_error_m_s,max_health_error,status\n";
  char line[512];
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line,
                  "%s,\"%s\",%s,%.6g,%.6g,%.6g,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%.4g,%.6g,%.6g,%.3e,%.3e,%.3e,%.3e,\"%s\"\n",
                  r.system.c_str(), r.solver.c_str(), r.restart.c_str(), r.wall_s, r.simulated_s,
                  r.simulated_s / r.wall_s, r.steps, r.samples, r.rhs, r.rhs_jac, r.jac, r.setups,
                  r.nonlinear_conv_failures, r.continuations, r.MicrosecondsPerSample(),
                  r.rhs_time_s, r.jac_time_s, r.max_position_error_m, r.max_heading_residual_error_rad,
                  r.max_velocity_residual_error_m_s, r.max_health_error, r.status.c_str());
    s += line;
  }
  return s;
}

}  // namespace roverhm
