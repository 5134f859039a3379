#include "integrators/explicit_integrator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace roverhm {

namespace {
// Dormand–Prince 5(4) tableau (Hairer, Nørsett & Wanner, Table II.5.2).
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                 b6 = 11.0 / 84;
// e = b − b̂ (5th minus 4th order weights).
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                 e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
}  // namespace

ExplicitIntegrator::ExplicitIntegrator(const OdeSystem& system, const IntegratorOptions& options)
    : system_(system), options_(options), n_(system.StateSize()) {
  options_.Validate(n_);
  if (options_.method == IntegrationMethod::kCvodeBdf)
    throw std::invalid_argument("ExplicitIntegrator requires method = dormand-prince or rk4");
  x_ = f_ = x_new_ = f_new_ = tmp_ = x_mid_ = Eigen::VectorXd::Zero(n_);
  for (auto& k : k_) k = Eigen::VectorXd::Zero(n_);
  atol_ = options_.atol_vector.empty()
              ? Eigen::VectorXd::Constant(n_, options_.atol)
              : Eigen::Map<const Eigen::VectorXd>(options_.atol_vector.data(), n_).eval();
  const int nr = system_.RootCount();
  g_old_ = g_new_ = g_mid_ = Eigen::VectorXd::Zero(nr);
}

void ExplicitIntegrator::Eval(double t, const Eigen::VectorXd& x, Eigen::VectorXd& f) {
  system_.CalcDerivatives(t, x, f);
  ++call_.rhs_evals;
}

void ExplicitIntegrator::Reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) {
  if (x0.size() != n_) throw std::invalid_argument("Reset: state size mismatch");
  if (initialised_) ++cumulative_.restarts;
  t_ = t0;
  x_ = x0;
  call_ = IntegratorStats{};
  Eval(t_, x_, f_);
  cumulative_.rhs_evals += call_.rhs_evals;
  call_ = IntegratorStats{};
  h_ = options_.initial_step_s;
  if (system_.RootCount() > 0) system_.CalcRoots(t_, x_, g_old_);
  initialised_ = true;
}

void ExplicitIntegrator::ContinueAfterInputChange() {
  if (!initialised_) throw std::logic_error("ContinueAfterInputChange before Reset");
  // FSAL: the stored f_ is the old right-hand side's; the step size h_ is kept.
  Eval(t_, x_, f_);
  cumulative_.rhs_evals += call_.rhs_evals;
  call_ = IntegratorStats{};
  ++cumulative_.continuations;
}

double ExplicitIntegrator::NextStepSize() const {
  return options_.method == IntegrationMethod::kRk4 ? options_.fixed_step_s : h_;
}

double ExplicitIntegrator::InitialStep() {
  // Hairer, Nørsett & Wanner, II.4 "starting step size", order p = 5.
  Eigen::VectorXd sc = atol_.array() + options_.rtol * x_.array().abs();
  const double d0 = std::sqrt((x_.array() / sc.array()).square().mean());
  const double d1 = std::sqrt((f_.array() / sc.array()).square().mean());
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  tmp_ = x_ + h0 * f_;
  Eval(t_ + h0, tmp_, k_[1]);
  const double d2 = std::sqrt(((k_[1] - f_).array() / sc.array()).square().mean()) / h0;
  const double h1 = (std::max(d1, d2) <= 1e-15) ? std::max(1e-6, h0 * 1e-3)
                                                : std::pow(0.01 / std::max(d1, d2), 1.0 / 5);
  return std::min(100 * h0, h1);
}

double ExplicitIntegrator::TryStep(double h) {
  if (options_.method == IntegrationMethod::kRk4) {
    tmp_ = x_ + 0.5 * h * f_;
    Eval(t_ + 0.5 * h, tmp_, k_[1]);
    tmp_ = x_ + 0.5 * h * k_[1];
    Eval(t_ + 0.5 * h, tmp_, k_[2]);
    tmp_ = x_ + h * k_[2];
    Eval(t_ + h, tmp_, k_[3]);
    x_new_ = x_ + (h / 6.0) * (f_ + 2.0 * k_[1] + 2.0 * k_[2] + k_[3]);
    Eval(t_ + h, x_new_, f_new_);
    return 0.0;
  }
  const Eigen::VectorXd& k1 = f_;
  tmp_ = x_ + h * a21 * k1;
  Eval(t_ + c2 * h, tmp_, k_[2]);
  tmp_ = x_ + h * (a31 * k1 + a32 * k_[2]);
  Eval(t_ + c3 * h, tmp_, k_[3]);
  tmp_ = x_ + h * (a41 * k1 + a42 * k_[2] + a43 * k_[3]);
  Eval(t_ + c4 * h, tmp_, k_[4]);
  tmp_ = x_ + h * (a51 * k1 + a52 * k_[2] + a53 * k_[3] + a54 * k_[4]);
  Eval(t_ + c5 * h, tmp_, k_[5]);
  tmp_ = x_ + h * (a61 * k1 + a62 * k_[2] + a63 * k_[3] + a64 * k_[4] + a65 * k_[5]);
  Eval(t_ + h, tmp_, k_[6]);
  x_new_ = x_ + h * (b1 * k1 + b3 * k_[3] + b4 * k_[4] + b5 * k_[5] + b6 * k_[6]);
  Eval(t_ + h, x_new_, f_new_);
  tmp_ = h * (e1 * k1 + e3 * k_[3] + e4 * k_[4] + e5 * k_[5] + e6 * k_[6] + e7 * f_new_);
  const Eigen::ArrayXd sc = atol_.array() + options_.rtol * x_.array().abs().max(x_new_.array().abs());
  return std::sqrt((tmp_.array() / sc).square().mean());
}

bool ExplicitIntegrator::LocateRoot(double h, AdvanceResult& r) {
  const int nr = system_.RootCount();
  if (nr == 0) return false;
  system_.CalcRoots(t_ + h, x_new_, g_new_);
  ++call_.root_evals;
  const auto dirs = system_.RootDirections();
  auto fires = [&](const Eigen::VectorXd& ga, const Eigen::VectorXd& gb, int i) {
    const bool rising = ga[i] < 0 && gb[i] >= 0, falling = ga[i] > 0 && gb[i] <= 0;
    return (rising && dirs[i] != RootDirection::kFalling) ||
           (falling && dirs[i] != RootDirection::kRising);
  };
  bool any = false;
  for (int i = 0; i < nr; ++i) any = any || fires(g_old_, g_new_, i);
  if (!any) return false;
  // Bisection on the cubic Hermite interpolant over [0, h].
  auto hermite = [&](double s) {
    const double th = s / h, h00 = (1 + 2 * th) * (1 - th) * (1 - th), h10 = th * (1 - th) * (1 - th),
                 h01 = th * th * (3 - 2 * th), h11 = th * th * (th - 1);
    x_mid_ = h00 * x_ + h10 * h * f_ + h01 * x_new_ + h11 * h * f_new_;
  };
  double lo = 0.0, hi = h;
  for (int it = 0; it < 60 && (hi - lo) > 1e-12 * std::max(1.0, std::abs(t_)); ++it) {
    const double mid = 0.5 * (lo + hi);
    hermite(mid);
    system_.CalcRoots(t_ + mid, x_mid_, g_mid_);
    ++call_.root_evals;
    bool hit = false;
    for (int i = 0; i < nr; ++i) hit = hit || fires(g_old_, g_mid_, i);
    if (hit) hi = mid; else lo = mid;
  }
  hermite(hi);
  system_.CalcRoots(t_ + hi, x_mid_, g_mid_);
  r.roots.assign(nr, 0);
  for (int i = 0; i < nr; ++i)
    if (fires(g_old_, g_mid_, i)) r.roots[i] = g_old_[i] < 0 ? 1 : -1;
  t_ += hi;
  x_ = x_mid_;
  Eval(t_, x_, f_);
  g_old_ = g_mid_;
  r.status = AdvanceStatus::kRootFound;
  return true;
}

AdvanceResult ExplicitIntegrator::AdvanceTo(double t_stop) {
  if (!initialised_) throw std::logic_error("AdvanceTo before Reset");
  if (!(t_stop >= t_)) throw std::invalid_argument("AdvanceTo: t_stop before current time");
  AdvanceResult r;
  call_ = IntegratorStats{};
  const bool rk4 = options_.method == IntegrationMethod::kRk4;
  const double h_max = options_.max_step_s > 0 ? options_.max_step_s : 1e300;
  try {
    if (!rk4 && h_ <= 0.0) h_ = std::min(InitialStep(), h_max);
    long steps_this_call = 0;
    while (t_ < t_stop) {
      if (++steps_this_call > options_.max_steps) {
        r.status = AdvanceStatus::kFailure;
        r.flag_name = "TOO_MUCH_WORK";
        std::ostringstream os;
        os << "explicit integrator took max_steps = " << options_.max_steps << " steps before t = "
           << t_stop << "; reached t = " << t_;
        r.message = os.str();
        break;
      }
      double h = rk4 ? options_.fixed_step_s : std::min(h_, h_max);
      bool last = false;
      if (t_ + h >= t_stop || t_ + 1.01 * h >= t_stop) { h = t_stop - t_; last = true; }
      const double err = TryStep(h);
      if (!x_new_.allFinite()) {
        if (rk4) {
          r.status = AdvanceStatus::kFailure;
          r.flag_name = "NON_FINITE";
          r.message = "RK4 produced a non-finite state at t = " + std::to_string(t_ + h);
          break;
        }
        h_ = 0.25 * h;
        ++call_.error_test_failures;
        continue;
      }
      if (!rk4) {
        if (err > 1.0) {
          ++call_.error_test_failures;
          h_ = h * std::max(0.2, 0.9 * std::pow(err, -0.2));
          if (h_ < 1e-14 * std::max(1.0, std::abs(t_))) {
            r.status = AdvanceStatus::kFailure;
            r.flag_name = "STEP_TOO_SMALL";
            r.message = "Dormand-Prince step size underflow at t = " + std::to_string(t_);
            break;
          }
          continue;
        }
        h_ = h * std::min(5.0, std::max(0.2, 0.9 * std::pow(std::max(err, 1e-10), -0.2)));
      }
      ++call_.steps;
      if (LocateRoot(h, r)) break;
      t_ = last ? t_stop : t_ + h;
      std::swap(x_, x_new_);
      std::swap(f_, f_new_);
      if (system_.RootCount() > 0) g_old_ = g_new_;
    }
  } catch (const std::exception& e) {
    r.status = AdvanceStatus::kFailure;
    r.flag_name = "RHSFUNC_FAIL";
    r.message = std::string("right-hand side failed at t = ") + std::to_string(t_) + ": " + e.what();
  }
  r.t = t_;
  r.stats = call_;
  cumulative_ += call_;
  return r;
}

}  // namespace roverhm
