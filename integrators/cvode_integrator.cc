#include "integrators/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "integrators/difference_quotient.h"

namespace roverhm {

// How the Newton matrix's Jacobian is obtained. Not in the anonymous namespace: a member of
// CvodeIntegrator::Impl has this type (GCC's -Wsubobject-linkage when the file is compiled in a
// unity translation unit).
enum class CvodeJacobianMode {
  kCvodeDq,        // CVODE's own dense difference quotients (no pattern known)
  kGroupedDq,      // our column-grouped DQ over JacobianPattern() (any solver)
  kAnalyticDense,  // system's dense Jacobian (dense solver, or KLU via the pattern)
  kAnalyticSparse  // system's sparse Jacobian (KLU)
};

namespace {

std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "UNKNOWN";
  std::free(name);
  return s;
}

// Every CVODE call but CVode itself: a negative flag is a broken setup or a misuse (never an
// outcome of the integration), thrown with the call and the flag name.
void Check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE call ") + what + " failed: " +
                                         FlagName(flag));
}

template <typename T>
T* CheckPtr(T* p, const char* what) {
  if (p == nullptr) throw std::runtime_error(std::string("SUNDIALS allocation failed: ") + what);
  return p;
}

}  // namespace

struct CvodeIntegrator::Impl {
  const OdeSystem& system;
  IntegratorOptions options;
  int n;

  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  // IntegratorOptions::reuse_jacobian_across_resets: the last Jacobian computed, and whether
  // the next request is the first since a Reset().
  SUNMatrix saved_jac = nullptr;
  bool have_saved_jac = false, reuse_pending = false;
  long jacobians_reused = 0;  // since (Re)Init

  CvodeJacobianMode jacobian_mode = CvodeJacobianMode::kCvodeDq;
  std::optional<GroupedDifferenceQuotient> dq;
  Eigen::SparseMatrix<double> J_sparse;  // pattern-shaped scratch (grouped DQ, KLU)
  Eigen::MatrixXd J_dense;               // scratch for KLU from a dense Jacobian
  Eigen::VectorXd dq_scale;              // atol_j / rtol

  Eigen::VectorXd state;
  double t = 0.0;
  bool initialised = false;

  IntegratorStats cumulative;
  IntegratorStats since_init;  // CVODE counters at the last read since (Re)Init
  long dq_rhs_evals = 0;       // grouped-DQ evaluations since (Re)Init

  std::string callback_error;      // fatal exception text from a callback
  std::string recoverable_reason;  // last recoverable failure text
  std::string cvode_message;       // last message of CVODE's error handler

  Impl(const OdeSystem& s, const IntegratorOptions& o)
      : system(s), options(o), n(s.StateSize()), state(Eigen::VectorXd::Zero(s.StateSize())) {}

  ~Impl() {
    if (saved_jac) SUNMatDestroy(saved_jac);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (mem) CVodeFree(&mem);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  Eigen::Map<Eigen::VectorXd> Vec(N_Vector v) const {
    return Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v), n);
  }

  static int Rhs(realtype tt, N_Vector yy, N_Vector yd, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      auto x = self->Vec(yy);
      auto xd = self->Vec(yd);
      self->system.CalcDerivatives(tt, x, xd);
      if (!xd.allFinite()) {
        int k = 0;
        while (k < self->n && std::isfinite(xd[k])) ++k;
        std::ostringstream os;
        os << "non-finite derivative in component " << k << " at t = " << tt;
        self->recoverable_reason = os.str();
        return 1;
      }
      return 0;
    } catch (const RecoverableEvaluationError& e) {
      self->recoverable_reason = e.what();
      return 1;
    } catch (const std::exception& e) {
      self->callback_error = e.what();
      return -1;
    } catch (...) {
      self->callback_error = "unknown exception in the right-hand side";
      return -1;
    }
  }

  static int Roots(realtype tt, N_Vector yy, realtype* g, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      Eigen::Map<Eigen::VectorXd> gv(g, self->system.RootCount());
      self->system.CalcRoots(tt, self->Vec(yy), gv);
      return 0;
    } catch (const std::exception& e) {
      self->callback_error = std::string("root function: ") + e.what();
      return -1;
    } catch (...) {
      self->callback_error = "unknown exception in a root function";
      return -1;
    }
  }

  static int Jac(realtype tt, N_Vector yy, N_Vector fy, SUNMatrix Jm, void* user, N_Vector,
                 N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    try {
      const bool reuse = self->reuse_pending && self->have_saved_jac;
      self->reuse_pending = false;
      if (reuse) {
        Check(SUNMatCopy(self->saved_jac, Jm), "SUNMatCopy");
        ++self->jacobians_reused;
        return 0;
      }
      self->FillJacobian(tt, self->Vec(yy), self->Vec(fy), Jm);
      if (self->saved_jac) {
        Check(SUNMatCopy(Jm, self->saved_jac), "SUNMatCopy");
        self->have_saved_jac = true;
      }
      return 0;
    } catch (const RecoverableEvaluationError& e) {
      self->recoverable_reason = e.what();
      return 1;
    } catch (const std::exception& e) {
      self->callback_error = std::string("Jacobian: ") + e.what();
      return -1;
    } catch (...) {
      self->callback_error = "unknown exception in the Jacobian";
      return -1;
    }
  }

  static void ErrHandler(int, const char* module, const char* function, char* msg, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->cvode_message = std::string(function) + ": " + msg;
  }

  // Writes the Jacobian at (tt, x) into the SUNDIALS matrix Jm.
  void FillJacobian(double tt, const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& f0, SUNMatrix Jm) {
    const LinearSolverKind solver = options.linear_solver;
    // Stage 1: obtain the values, in J_sparse (pattern-shaped) or J_dense.
    bool in_sparse = false;
    switch (jacobian_mode) {
      case CvodeJacobianMode::kGroupedDq:
        dq_rhs_evals += dq->Compute(system, tt, x, f0, dq_scale, J_sparse);
        in_sparse = true;
        break;
      case CvodeJacobianMode::kAnalyticSparse:
        for (double& v : J_sparse.coeffs()) v = 0.0;
        system.CalcSparseJacobian(tt, x, J_sparse);
        in_sparse = true;
        break;
      case CvodeJacobianMode::kAnalyticDense:
        if (solver == LinearSolverKind::kDense) {
          SUNMatZero(Jm);
          Eigen::Map<Eigen::MatrixXd> J(SUNDenseMatrix_Data(Jm), n, n);
          system.CalcDenseJacobian(tt, x, J);
          return;
        }
        J_dense.setZero();
        system.CalcDenseJacobian(tt, x, J_dense);
        break;
      case CvodeJacobianMode::kCvodeDq:
        throw std::logic_error("FillJacobian called in CVODE-DQ mode");
    }
    // Stage 2: copy into the solver's storage.
    switch (solver) {
      case LinearSolverKind::kDense: {
        SUNMatZero(Jm);
        Eigen::Map<Eigen::MatrixXd> J(SUNDenseMatrix_Data(Jm), n, n);
        for (int j = 0; j < n; ++j)
          for (Eigen::SparseMatrix<double>::InnerIterator it(J_sparse, j); it; ++it)
            J(it.row(), j) = it.value();
        break;
      }
      case LinearSolverKind::kSparseKlu: {
        if (!in_sparse) {
          for (int j = 0; j < n; ++j)
            for (Eigen::SparseMatrix<double>::InnerIterator it(J_sparse, j); it; ++it)
              it.valueRef() = J_dense(it.row(), j);
        }
        sunindextype* colptr = SUNSparseMatrix_IndexPointers(Jm);
        sunindextype* rowval = SUNSparseMatrix_IndexValues(Jm);
        realtype* data = SUNSparseMatrix_Data(Jm);
        const int* outer = J_sparse.outerIndexPtr();
        const int* inner = J_sparse.innerIndexPtr();
        const double* val = J_sparse.valuePtr();
        for (int j = 0; j <= n; ++j) colptr[j] = outer[j];
        const int nnz = static_cast<int>(J_sparse.nonZeros());
        for (int k = 0; k < nnz; ++k) {
          rowval[k] = inner[k];
          data[k] = val[k];
        }
        break;
      }
    }
  }

  void Setup() {
    Check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = CheckPtr(N_VNew_Serial(n, ctx), "N_VNew_Serial");
    mem = CheckPtr(CVodeCreate(CV_BDF, ctx), "CVodeCreate");
    Check(CVodeSetErrHandlerFn(mem, &Impl::ErrHandler, this), "CVodeSetErrHandlerFn");
    N_VConst(0.0, y);
    Check(CVodeInit(mem, &Impl::Rhs, 0.0, y), "CVodeInit");
    Check(CVodeSetUserData(mem, this), "CVodeSetUserData");

    dq_scale.resize(n);
    if (options.atol_vector.empty()) {
      Check(CVodeSStolerances(mem, options.rtol, options.atol), "CVodeSStolerances");
      dq_scale.setConstant(options.atol / options.rtol);
    } else {
      abstol = CheckPtr(N_VNew_Serial(n, ctx), "N_VNew_Serial(atol)");
      for (int i = 0; i < n; ++i) {
        NV_Ith_S(abstol, i) = options.atol_vector[i];
        dq_scale[i] = options.atol_vector[i] / options.rtol;
      }
      Check(CVodeSVtolerances(mem, options.rtol, abstol), "CVodeSVtolerances");
    }
    if (options.max_step_s > 0) Check(CVodeSetMaxStep(mem, options.max_step_s), "CVodeSetMaxStep");
    Check(CVodeSetMaxNumSteps(mem, options.max_steps), "CVodeSetMaxNumSteps");
    if (options.initial_step_s > 0)
      Check(CVodeSetInitStep(mem, options.initial_step_s), "CVodeSetInitStep");
    Check(CVodeSetMaxOrd(mem, options.max_order), "CVodeSetMaxOrd");
    Check(CVodeSetMaxErrTestFails(mem, options.max_error_test_failures), "CVodeSetMaxErrTestFails");

    SetupLinearSolver();

    if (system.RootCount() > 0) {
      Check(CVodeRootInit(mem, system.RootCount(), &Impl::Roots), "CVodeRootInit");
      std::vector<int> dirs;
      for (RootDirection d : system.RootDirections()) dirs.push_back(static_cast<int>(d));
      if (static_cast<int>(dirs.size()) != system.RootCount())
        throw std::logic_error("RootDirections() size differs from RootCount()");
      Check(CVodeSetRootDirection(mem, dirs.data()), "CVodeSetRootDirection");
    }
  }

  void SetupLinearSolver() {
    const LinearSolverKind solver = options.linear_solver;
    const auto pattern = system.JacobianPattern();
    const bool has_pattern = !pattern.empty();
    const bool analytic_sparse = system.HasSparseJacobian() && solver == LinearSolverKind::kSparseKlu;
    const bool analytic_dense = system.HasDenseJacobian();
    const bool analytic_available = analytic_sparse || analytic_dense;

    switch (options.jacobian) {
      case JacobianKind::kAnalytic:
        if (!analytic_available)
          throw std::invalid_argument(
              "integrator option jacobian = analytic, but the system provides no analytic "
              "Jacobian (allowed: auto|dq for this system)");
        [[fallthrough]];
      case JacobianKind::kAuto:
        if (analytic_available) {
          jacobian_mode = analytic_sparse ? CvodeJacobianMode::kAnalyticSparse : CvodeJacobianMode::kAnalyticDense;
          break;
        }
        [[fallthrough]];
      case JacobianKind::kDifferenceQuotient:
        jacobian_mode = (has_pattern || solver == LinearSolverKind::kSparseKlu)
                            ? CvodeJacobianMode::kGroupedDq
                            : CvodeJacobianMode::kCvodeDq;
        break;
    }

    // Pattern-shaped scratch for everything except CVODE's own DQ and analytic dense+dense.
    std::vector<Eigen::Triplet<double>> full_pattern = pattern;
    if (!has_pattern) {
      full_pattern.reserve(static_cast<size_t>(n) * n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) full_pattern.emplace_back(i, j, 1.0);
    }
    if (jacobian_mode == CvodeJacobianMode::kGroupedDq) {
      dq.emplace(n, full_pattern);
      J_sparse = dq->structure();
    } else if (solver == LinearSolverKind::kSparseKlu ||
               jacobian_mode == CvodeJacobianMode::kAnalyticSparse) {
      GroupedDifferenceQuotient shape(n, full_pattern);
      J_sparse = shape.structure();
    }
    if (jacobian_mode == CvodeJacobianMode::kAnalyticDense && solver != LinearSolverKind::kDense)
      J_dense.resize(n, n);

    switch (solver) {
      case LinearSolverKind::kDense:
        A = CheckPtr(SUNDenseMatrix(n, n, ctx), "SUNDenseMatrix");
        LS = CheckPtr(SUNLinSol_Dense(y, A, ctx), "SUNLinSol_Dense");
        break;
      case LinearSolverKind::kSparseKlu:
        A = CheckPtr(SUNSparseMatrix(n, n, J_sparse.nonZeros(), CSC_MAT, ctx), "SUNSparseMatrix");
        LS = CheckPtr(SUNLinSol_KLU(y, A, ctx), "SUNLinSol_KLU");
        break;
    }
    Check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
    if (options.reuse_jacobian_across_resets && jacobian_mode != CvodeJacobianMode::kCvodeDq)
      saved_jac = CheckPtr(SUNMatClone(A), "SUNMatClone");
    if (jacobian_mode != CvodeJacobianMode::kCvodeDq)
      Check(CVodeSetJacFn(mem, &Impl::Jac), "CVodeSetJacFn");
  }

  // Counters since (Re)Init, read from CVODE.
  IntegratorStats ReadCounters() const {
    IntegratorStats s;
    Check(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps");
    Check(CVodeGetNumRhsEvals(mem, &s.rhs_evals), "CVodeGetNumRhsEvals");
    Check(CVodeGetNumLinRhsEvals(mem, &s.rhs_evals_jacobian), "CVodeGetNumLinRhsEvals");
    s.rhs_evals_jacobian += dq_rhs_evals;
    Check(CVodeGetNumJacEvals(mem, &s.jac_evals), "CVodeGetNumJacEvals");
    s.jacobians_reused = jacobians_reused;
    Check(CVodeGetNumLinSolvSetups(mem, &s.linear_setups), "CVodeGetNumLinSolvSetups");
    Check(CVodeGetNumErrTestFails(mem, &s.error_test_failures), "CVodeGetNumErrTestFails");
    Check(CVodeGetNonlinSolvStats(mem, &s.nonlinear_iterations, &s.nonlinear_conv_failures),
          "CVodeGetNonlinSolvStats");
    if (system.RootCount() > 0) Check(CVodeGetNumGEvals(mem, &s.root_evals), "CVodeGetNumGEvals");
    return s;
  }
};

CvodeIntegrator::CvodeIntegrator(const OdeSystem& system, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(system, options)) {
  options.Validate(system.StateSize());
  if (options.method != IntegrationMethod::kCvodeBdf)
    throw std::invalid_argument("CvodeIntegrator requires method = cvode-bdf");
  impl_->Setup();
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::Reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) {
  Impl& s = *impl_;
  if (x0.size() != s.n)
    throw std::invalid_argument("Reset: state has " + std::to_string(x0.size()) +
                                " entries, system has " + std::to_string(s.n));
  if (s.initialised) ++s.cumulative.restarts;
  s.Vec(s.y) = x0;
  Check(CVodeReInit(s.mem, t0, s.y), "CVodeReInit");
  s.since_init = IntegratorStats{};
  s.dq_rhs_evals = 0;
  s.jacobians_reused = 0;
  s.reuse_pending = true;
  s.state = x0;
  s.t = t0;
  s.initialised = true;
}

void CvodeIntegrator::ContinueAfterInputChange() {
  Impl& s = *impl_;
  if (!s.initialised) throw std::logic_error("ContinueAfterInputChange before Reset");
  // Nothing to undo: the Nordsieck history stays, and the next step's predictor, corrector
  // and error test see the new right-hand side.
  ++s.cumulative.continuations;
}

AdvanceResult CvodeIntegrator::AdvanceTo(double t_stop) {
  Impl& s = *impl_;
  AdvanceResult r;
  if (!s.initialised) throw std::logic_error("AdvanceTo before Reset");
  if (!(t_stop >= s.t)) {
    std::ostringstream os;
    os << "AdvanceTo: t_stop = " << t_stop << " is before the current time " << s.t;
    throw std::invalid_argument(os.str());
  }
  r.t = s.t;
  if (t_stop == s.t) return r;

  s.callback_error.clear();
  s.recoverable_reason.clear();
  s.cvode_message.clear();
  Check(CVodeSetStopTime(s.mem, t_stop), "CVodeSetStopTime");
  realtype t_reached = s.t;
  const int flag = CVode(s.mem, t_stop, s.y, &t_reached, CV_NORMAL);
  r.flag = flag;
  r.flag_name = FlagName(flag);
  if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN) {
    r.status = AdvanceStatus::kReachedStop;
    t_reached = t_stop;
  } else if (flag == CV_ROOT_RETURN) {
    r.status = AdvanceStatus::kRootFound;
    r.roots.assign(s.system.RootCount(), 0);
    Check(CVodeGetRootInfo(s.mem, r.roots.data()), "CVodeGetRootInfo");
  } else {
    r.status = AdvanceStatus::kFailure;
    // On failure y holds the solution at the last successful time.
    Check(CVodeGetCurrentTime(s.mem, &t_reached), "CVodeGetCurrentTime");
    std::ostringstream os;
    os << "CVODE failed with " << r.flag_name << " at t = " << t_reached;
    if (!s.callback_error.empty()) os << ": " << s.callback_error;
    else if (!s.recoverable_reason.empty()) os << ": " << s.recoverable_reason;
    if (!s.cvode_message.empty()) os << " [" << s.cvode_message << "]";
    r.message = os.str();
  }
  r.t = t_reached;
  s.t = t_reached;
  s.state = s.Vec(s.y);

  const IntegratorStats now = s.ReadCounters();
  r.stats = now - s.since_init;
  s.since_init = now;
  s.cumulative += r.stats;
  return r;
}

double CvodeIntegrator::time() const { return impl_->t; }
const Eigen::VectorXd& CvodeIntegrator::state() const { return impl_->state; }
const IntegratorStats& CvodeIntegrator::cumulative_stats() const { return impl_->cumulative; }
const IntegratorOptions& CvodeIntegrator::options() const { return impl_->options; }

double CvodeIntegrator::NextStepSize() const {
  realtype h = 0.0;
  Check(CVodeGetCurrentStep(impl_->mem, &h), "CVodeGetCurrentStep");
  return h;
}

}  // namespace roverhm
