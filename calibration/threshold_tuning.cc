#include "calibration/threshold_tuning.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlopt.hpp>

#include "core/config/validation.h"

namespace roverhm {

namespace {

constexpr double kMaxCriticalScale = 1e6;

constexpr TunedParameter kAllParameters[kTunedParameterCount] = {
    TunedParameter::kHeadingC,      TunedParameter::kVelocityC, TunedParameter::kHpfCutoff,
    TunedParameter::kLpfCutoff,     TunedParameter::kKappa,     TunedParameter::kHeadingStatic,
    TunedParameter::kVelocityStatic};

bool IsLogScale(TunedParameter p) {
  return p == TunedParameter::kHpfCutoff || p == TunedParameter::kLpfCutoff;
}

bool IsStatic(TunedParameter p) {
  return p == TunedParameter::kHeadingStatic || p == TunedParameter::kVelocityStatic;
}

// Static levels: the static tests. c and the HPF: the adaptive tolerance and the CUSUM's scale
// c·T + th_d. κ and the LPF: the adaptive tolerance only (the CUSUM's scale has neither).
bool UsedBy(TunedParameter p, DetectorKind d) {
  const bool adaptive = d == DetectorKind::kAdaptive || d == DetectorKind::kAdaptiveOrStatic;
  const bool fixed = d == DetectorKind::kStatic || d == DetectorKind::kAdaptiveOrStatic;
  if (IsStatic(p)) return fixed;
  if (p == TunedParameter::kKappa || p == TunedParameter::kLpfCutoff) return adaptive;
  return adaptive || d == DetectorKind::kCusum;
}

double Get(const HealthMonitorParams& m, TunedParameter p) {
  switch (p) {
    case TunedParameter::kHeadingC:
      return m.heading_threshold.c;
    case TunedParameter::kVelocityC:
      return m.velocity_threshold.c;
    case TunedParameter::kHpfCutoff:
      return m.heading_threshold.hpf.cutoff_hz;
    case TunedParameter::kLpfCutoff:
      return m.heading_threshold.lpf.cutoff_hz;
    case TunedParameter::kKappa:
      return m.heading_threshold.kappa;
    case TunedParameter::kHeadingStatic:
      return m.heading_static.level;
    case TunedParameter::kVelocityStatic:
      return m.velocity_static.level;
  }
  return 0.0;
}

void Set(HealthMonitorParams& m, TunedParameter p, double v) {
  switch (p) {
    case TunedParameter::kHeadingC:
      m.heading_threshold.c = v;
      break;
    case TunedParameter::kVelocityC:
      m.velocity_threshold.c = v;
      break;
    case TunedParameter::kHpfCutoff:
      m.heading_threshold.hpf.cutoff_hz = m.velocity_threshold.hpf.cutoff_hz = v;
      break;
    case TunedParameter::kLpfCutoff:
      m.heading_threshold.lpf.cutoff_hz = m.velocity_threshold.lpf.cutoff_hz = v;
      break;
    case TunedParameter::kKappa:
      m.heading_threshold.kappa = m.velocity_threshold.kappa = v;
      break;
    case TunedParameter::kHeadingStatic:
      m.heading_static.level = v;
      break;
    case TunedParameter::kVelocityStatic:
      m.velocity_static.level = v;
      break;
  }
}

double FromUnit(const ParameterRange& r, bool log_scale, double u) {
  u = std::clamp(u, 0.0, 1.0);
  return log_scale ? r.lower * std::pow(r.upper / r.lower, u) : r.lower + u * (r.upper - r.lower);
}

double ToUnit(const ParameterRange& r, bool log_scale, double v) {
  v = std::clamp(v, r.lower, r.upper);
  return log_scale ? std::log(v / r.lower) / std::log(r.upper / r.lower)
                   : (v - r.lower) / (r.upper - r.lower);
}

const TuningAlgorithm& FindAlgorithm(const std::string& name) {
  for (const TuningAlgorithm& a : TuningAlgorithms())
    if (name == a.name) return a;
  std::string allowed;
  for (const TuningAlgorithm& a : TuningAlgorithms())
    allowed += (allowed.empty() ? "" : "|") + std::string(a.name);
  throw std::invalid_argument("tuning.algorithm: unknown value '" + name +
                              "' (allowed: " + allowed + ")");
}

nlopt::algorithm NloptAlgorithm(const TuningAlgorithm& a) {
  return static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(a.nlopt_name));
}

// The sampled mean delay decides; the interpolated one breaks its ties (finer resolution).
bool Better(const CandidateScore& a, const CandidateScore& b) {
  if (a.mean_delay_s != b.mean_delay_s) return a.mean_delay_s < b.mean_delay_s;
  return a.mean_interpolated_delay_s < b.mean_interpolated_delay_s;
}

// Scores candidates for NLopt and remembers the best feasible and the least infeasible one.
class Evaluator {
 public:
  Evaluator(const TraceScorer& scorer, const HealthMonitorParams& start, const TuningSpace& space,
            const TuningOptions& options, long k_max, bool penalty)
      : scorer_(scorer),
        start_(start),
        space_(space),
        options_(options),
        k_max_(k_max),
        penalty_(penalty) {
    for (TunedParameter p : kAllParameters)
      if (space.at(p).tuned) tuned_.push_back(p);
  }

  const std::vector<TunedParameter>& tuned() const { return tuned_; }

  HealthMonitorParams Params(const double* u) const {
    HealthMonitorParams m = start_;
    for (size_t j = 0; j < tuned_.size(); ++j)
      Set(m, tuned_[j], FromUnit(space_.at(tuned_[j]), IsLogScale(tuned_[j]), u[j]));
    return m;
  }

  std::vector<double> StartPoint() const {
    std::vector<double> u;
    for (TunedParameter p : tuned_)
      u.push_back(ToUnit(space_.at(p), IsLogScale(p), Get(start_, p)));
    return u;
  }

  struct Evaluation {
    std::vector<double> u;
    CandidateScore score;
    double constraint = 0.0;
    bool feasible = false;
  };

  // Scores u unless it is the last point scored (COBYLA asks for f and g at the same point).
  const Evaluation& Evaluate(const double* u) {
    if (count_ > 0 && std::equal(last_.u.begin(), last_.u.end(), u)) return last_;
    last_.u.assign(u, u + tuned_.size());
    last_.score = scorer_.Score(Params(u), options_.detector, ws_);
    // g = ln s*_(k_max+1), s* clamped to [1e-6, 1e6] (k_max < N: W⁺(N, N) = 1 > α).
    scales_ = ws_.critical_scale;
    auto nth = scales_.begin() + k_max_;
    std::nth_element(scales_.begin(), nth, scales_.end(), std::greater<double>());
    last_.constraint = std::log(std::clamp(*nth, 1.0 / kMaxCriticalScale, kMaxCriticalScale));
    last_.feasible = last_.constraint <= 0.0;
    ++count_;
    if (last_.feasible) {
      ++feasible_count_;
      if (!best_feasible_ || Better(last_.score, best_feasible_->score)) best_feasible_ = last_;
    } else if (!least_infeasible_ || last_.constraint < least_infeasible_->constraint) {
      least_infeasible_ = last_;
    }
    return last_;
  }

  double Objective(const double* u) {
    const Evaluation& e = Evaluate(u);
    const double window = scorer_.detection().window_s;
    const double g = e.constraint + options_.constraint_margin;
    const double d = e.score.mean_interpolated_delay_s;
    return penalty_ && g > 0 ? d + options_.penalty_factor * window * g * g : d;
  }
  double Constraint(const double* u) { return Evaluate(u).constraint + options_.constraint_margin; }

  // Whether scoring u would exceed the budget: the start point and max_evaluations candidates.
  // NLopt's CRS2 checks maxeval only after a trial it rejects, so it can ask for more.
  bool BudgetSpent(const double* u) const {
    const bool repeat = count_ > 0 && std::equal(last_.u.begin(), last_.u.end(), u);
    return !repeat && count_ - 1 >= options_.max_evaluations;
  }
  bool budget_stopped = false;  // an NLopt run was stopped by BudgetSpent

  int count() const { return count_; }
  int feasible_count() const { return feasible_count_; }
  bool has_feasible() const { return best_feasible_.has_value(); }
  const Evaluation& Result() const { return best_feasible_ ? *best_feasible_ : *least_infeasible_; }

  // An exception thrown inside a callback, rethrown after nlopt returns.
  std::exception_ptr error;

 private:
  const TraceScorer& scorer_;
  const HealthMonitorParams& start_;
  const TuningSpace& space_;
  const TuningOptions& options_;
  const long k_max_;
  const bool penalty_;
  std::vector<TunedParameter> tuned_;
  ScoringWorkspace ws_;
  std::vector<double> scales_;
  Evaluation last_;
  std::optional<Evaluation> best_feasible_, least_infeasible_;
  int count_ = 0, feasible_count_ = 0;
};

// NLopt callbacks: no exception crosses into NLopt's C code except its own forced_stop.
double ObjectiveCallback(unsigned /*n*/, const double* u, double* /*grad*/, void* data) {
  auto* ev = static_cast<Evaluator*>(data);
  if (ev->BudgetSpent(u)) {
    ev->budget_stopped = true;
    throw nlopt::forced_stop();
  }
  try {
    return ev->Objective(u);
  } catch (...) {
    ev->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

double ConstraintCallback(unsigned /*n*/, const double* u, double* /*grad*/, void* data) {
  auto* ev = static_cast<Evaluator*>(data);
  if (ev->BudgetSpent(u)) {
    ev->budget_stopped = true;
    throw nlopt::forced_stop();
  }
  try {
    return ev->Constraint(u);
  } catch (...) {
    ev->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

}  // namespace

const char* ToString(TunedParameter p) {
  switch (p) {
    case TunedParameter::kHeadingC:
      return "heading_threshold.c";
    case TunedParameter::kVelocityC:
      return "velocity_threshold.c";
    case TunedParameter::kHpfCutoff:
      return "hpf.cutoff_hz";
    case TunedParameter::kLpfCutoff:
      return "lpf.cutoff_hz";
    case TunedParameter::kKappa:
      return "kappa";
    case TunedParameter::kHeadingStatic:
      return "static_thresholds.heading_rad";
    case TunedParameter::kVelocityStatic:
      return "static_thresholds.velocity_m_s";
  }
  return "?";
}

double TunedParameterValue(const HealthMonitorParams& m, TunedParameter p) { return Get(m, p); }

TuningSpace TuningSpace::ForDetector(DetectorKind detector) {
  TuningSpace s;
  for (TunedParameter p : kAllParameters) s.at(p).tuned = UsedBy(p, detector);
  return s;
}

const ParameterRange& TuningSpace::at(TunedParameter p) const {
  switch (p) {
    case TunedParameter::kHeadingC:
      return heading_c;
    case TunedParameter::kVelocityC:
      return velocity_c;
    case TunedParameter::kHpfCutoff:
      return hpf_cutoff_hz;
    case TunedParameter::kLpfCutoff:
      return lpf_cutoff_hz;
    case TunedParameter::kKappa:
      return kappa;
    case TunedParameter::kHeadingStatic:
      return heading_static_rad;
    case TunedParameter::kVelocityStatic:
      return velocity_static_m_s;
  }
  return heading_c;
}

ParameterRange& TuningSpace::at(TunedParameter p) {
  return const_cast<ParameterRange&>(static_cast<const TuningSpace&>(*this).at(p));
}

void TuningSpace::Validate(DetectorKind detector) const {
  int tuned = 0;
  for (TunedParameter p : kAllParameters) {
    const ParameterRange& r = at(p);
    if (!r.tuned) continue;
    ++tuned;
    const std::string name = std::string("tuning_space.") + ToString(p);
    if (!UsedBy(p, detector))
      throw std::invalid_argument(name + ": tuned, but the " + ToString(detector) +
                                  " detector does not use it");
    if (!std::isfinite(r.lower) || !(r.lower >= 0) || (IsLogScale(p) && !(r.lower > 0)))
      ThrowInvalidField(name, "lower", r.lower, IsLogScale(p) ? "finite > 0" : "finite >= 0");
    if (!std::isfinite(r.upper) || !(r.upper > r.lower))
      ThrowInvalidField(name, "upper", r.upper, "finite > lower");
  }
  if (tuned == 0) throw std::invalid_argument("tuning_space: no parameter is tuned");
}

void TuningOptions::Validate() const {
  FindAlgorithm(algorithm);
  if (!(max_false_alarm_rate > 0) || !(max_false_alarm_rate < 1))
    ThrowInvalidField("tuning", "max_false_alarm_rate", max_false_alarm_rate, "in (0, 1)");
  if (max_evaluations < 1) ThrowInvalidField("tuning", "max_evaluations", max_evaluations, ">= 1");
  if (!std::isfinite(xtol) || !(xtol >= 0))
    ThrowInvalidField("tuning", "xtol", xtol, "finite >= 0");
  if (!(initial_step > 0) || !(initial_step <= 1))
    ThrowInvalidField("tuning", "initial_step", initial_step, "in (0, 1]");
  if (population < 0) ThrowInvalidField("tuning", "population", population, ">= 0");
  if (local_restarts < 0) ThrowInvalidField("tuning", "local_restarts", local_restarts, ">= 0");
  if (!std::isfinite(penalty_factor) || !(penalty_factor > 0))
    ThrowInvalidField("tuning", "penalty_factor", penalty_factor, "finite > 0");
  if (!std::isfinite(constraint_margin) || !(constraint_margin >= 0))
    ThrowInvalidField("tuning", "constraint_margin", constraint_margin, "finite >= 0");
}

const std::vector<TuningAlgorithm>& TuningAlgorithms() {
  static const std::vector<TuningAlgorithm> algorithms = {{"COBYLA", "LN_COBYLA", true, false},
                                                          {"BOBYQA", "LN_BOBYQA", false, false},
                                                          {"CRS2", "GN_CRS2_LM", false, true},
                                                          {"ISRES", "GN_ISRES", true, true},
                                                          {"DIRECT", "GN_DIRECT_L", false, true}};
  return algorithms;
}

long MaxFalseAlarmRuns(double alpha, long runs) {
  long k = -1;
  while (k + 1 <= runs && WilsonScoreInterval(k + 1, runs).upper <= alpha) ++k;
  return k;
}

long MinRunsForFalseAlarmBound(double alpha) {
  if (!(alpha > 0) || !(alpha < 1)) ThrowInvalidField("tuning", "max_false_alarm_rate", alpha, "in (0, 1)");
  // The closed form, then the exact test of WilsonScoreInterval against its rounding.
  long n = std::max(1L, static_cast<long>(std::ceil(kZ95 * kZ95 * (1 - alpha) / alpha)) - 1);
  while (WilsonScoreInterval(0, n).upper > alpha) ++n;
  return n;
}

std::string TuningSummary::BriefReport() const {
  std::ostringstream os;
  os << algorithm << " (" << nlopt_algorithm << ", " << constraint_handling << "): " << nlopt_result
     << " after " << evaluations << " evaluations (" << feasible_evaluations << " feasible), seed "
     << seed << "; start " << (start_feasible ? "feasible" : "infeasible") << ", mean delay "
     << start_mean_delay_s << " s";
  if (!message.empty()) os << "; " << message;
  return os.str();
}

TuningResult TuneThresholds(const TraceScorer& scorer, const HealthMonitorParams& start,
                            const TuningSpace& space, const TuningOptions& options) {
  options.Validate();
  space.Validate(options.detector);
  start.Validate();
  const long n_runs = scorer.run_count();
  long faulty = 0;
  for (long i = 0; i < n_runs; ++i) faulty += !scorer.run(i).fault_free();
  if (faulty == 0) {
    std::ostringstream os;
    os << "TuneThresholds: none of the " << n_runs << " runs has a fault: no delay to minimise";
    throw std::invalid_argument(os.str());
  }
  const long k_max = MaxFalseAlarmRuns(options.max_false_alarm_rate, n_runs);
  if (k_max < 0) {
    std::ostringstream os;
    os << "tuning.max_false_alarm_rate = " << options.max_false_alarm_rate
       << " is below the Wilson 95 % upper bound for 0 false alarms in " << n_runs << " runs ("
       << WilsonScoreInterval(0, n_runs).upper << "): no threshold can satisfy it; it needs at least "
       << MinRunsForFalseAlarmBound(options.max_false_alarm_rate) << " runs, or a larger rate";
    throw std::invalid_argument(os.str());
  }
  const TuningAlgorithm& algo = FindAlgorithm(options.algorithm);
  const size_t n = [&] {
    size_t c = 0;
    for (TunedParameter p : kAllParameters) c += space.at(p).tuned;
    return c;
  }();
  if (std::string(algo.name) == "BOBYQA" && n < 2)
    throw std::invalid_argument(
        "tuning.algorithm: BOBYQA needs at least 2 tuned parameters, got 1");

  Evaluator ev(scorer, start, space, options, k_max, !algo.inequality);
  std::vector<double> u = ev.StartPoint();
  const Evaluator::Evaluation start_eval = ev.Evaluate(u.data());

  // One NLopt run from u with the evaluations left; returns its result code.
  auto run = [&](std::vector<double>& x) {
    nlopt::opt opt(NloptAlgorithm(algo), static_cast<unsigned>(n));
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_min_objective(ObjectiveCallback, &ev);
    if (algo.inequality) opt.add_inequality_constraint(ConstraintCallback, &ev, 0.0);
    opt.set_maxeval(options.max_evaluations - (ev.count() - 1));
    if (!algo.global) {
      opt.set_xtol_abs(options.xtol);
      opt.set_initial_step(options.initial_step);
    }
    if (options.population > 0) opt.set_population(static_cast<unsigned>(options.population));
    nlopt::srand(static_cast<unsigned long>(options.seed));
    double f = 0.0;
    try {
      return opt.optimize(x, f);
    } catch (const nlopt::forced_stop&) {
      if (ev.error) std::rethrow_exception(ev.error);
      if (ev.budget_stopped) return nlopt::MAXEVAL_REACHED;
      return nlopt::FORCED_STOP;
    } catch (const std::runtime_error&) {  // roundoff_limited, generic failure: an outcome
      return opt.last_optimize_result();
    }
  };
  nlopt::result code = run(u);
  // Local restarts from the best feasible point while they improve it.
  int restarts = 0;
  while (!algo.global && restarts < options.local_restarts &&
         ev.count() - 1 < options.max_evaluations && ev.has_feasible()) {
    const CandidateScore before = ev.Result().score;
    u = ev.Result().u;
    code = run(u);
    ++restarts;
    if (!Better(ev.Result().score, before)) break;
  }

  const Evaluator::Evaluation& best = ev.Result();
  TuningResult out;
  out.params = ev.Params(best.u.data());
  for (size_t j = 0; j < n; ++j) {
    const TunedParameter p = ev.tuned()[j];
    out.values.push_back({p, Get(out.params, p), space.at(p).lower, space.at(p).upper});
  }
  out.score = best.score;
  out.feasible = best.feasible;
  out.constraint = best.constraint;
  out.max_false_alarm_runs = k_max;
  TuningSummary& s = out.summary;
  s.algorithm = algo.name;
  s.nlopt_algorithm = algo.nlopt_name;
  s.constraint_handling = algo.inequality ? "inequality" : "penalty";
  s.nlopt_result = nlopt_result_to_string(static_cast<nlopt_result>(code));
  s.evaluations = ev.count();
  s.feasible_evaluations = ev.feasible_count();
  s.start_mean_delay_s = start_eval.score.mean_delay_s;
  s.start_feasible = start_eval.feasible;
  s.seed = options.seed;
  std::ostringstream msg;
  msg << "at most " << k_max << " of " << n_runs
      << " runs may false-alarm (alpha = " << options.max_false_alarm_rate << ")";
  if (!algo.global) msg << "; " << restarts << " restart(s)";
  if (!out.feasible) msg << "; no evaluated point is feasible: least infeasible returned";
  s.message = msg.str();
  return out;
}

std::vector<ParetoPoint> TuneParetoFront(const TraceScorer& scorer,
                                         const HealthMonitorParams& start, const TuningSpace& space,
                                         const TuningOptions& options, std::vector<double> alphas) {
  std::sort(alphas.begin(), alphas.end());
  std::vector<ParetoPoint> front;
  HealthMonitorParams from = start;
  for (double alpha : alphas) {
    TuningOptions o = options;
    o.max_false_alarm_rate = alpha;
    const TuningResult r = TuneThresholds(scorer, from, space, o);
    ParetoPoint p;
    p.alpha = alpha;
    p.feasible = r.feasible;
    p.false_alarm_rate = r.score.false_alarm_rate;
    p.false_alarm_upper = r.score.false_alarm_interval.upper;
    p.mean_delay_s = r.score.mean_delay_s;
    p.detection_rate = r.score.detection_rate;
    p.mean_detected_delay_s = r.score.mean_detected_delay_s;
    p.values = r.values;
    p.params = r.params;
    p.summary = r.summary;
    front.push_back(p);
    if (r.feasible) from = r.params;
  }
  return front;
}

}  // namespace roverhm
