#include "calibration/vital_fit.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>

#include "calibration/statistics.h"
#include "core/config/validation.h"

namespace roverhm {

namespace {

// ---- σ: robust QQ fit of the half-normal scale ----

// y_j − s·z_j: the j-th inlier quantile of |x| against the half-normal quantile of the same level.
struct QqResidual {
  QqResidual(double y, double z) : y_(y), z_(z) {}
  template <typename T>
  bool operator()(const T* s, T* r) const {
    r[0] = T(y_) - s[0] * T(z_);
    return true;
  }
  double y_, z_;
};

ceres::LossFunction* MakeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kNone:
      return nullptr;
    case RobustLoss::kHuber:
      return new ceres::HuberLoss(scale);
    case RobustLoss::kCauchy:
      return new ceres::CauchyLoss(scale);
  }
  return nullptr;
}

ceres::Solver::Options SolverOptions(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

struct ScaleFit {
  double s0 = 0.0;  // MAD start
  double s = 0.0;
  long inliers = 0;
  int rounds = 0;
  FitSummary summary;
};

// Steps 1–4 of the header on |x| sorted ascending (so the inliers are a prefix).
ScaleFit FitHalfNormalScale(const std::vector<double>& abs_sorted,
                            const GaussianVitalFitOptions& o) {
  const size_t n = abs_sorted.size();
  const double s0 = SortedQuantile(abs_sorted, 0.5) / NormalQuantile(0.75);
  if (!(s0 > 0)) {
    std::ostringstream os;
    os << "FitGaussianVitalSigma: the median |x| of the " << n
       << " samples is 0, so the scale is not identifiable (more than half the samples are 0)";
    throw std::invalid_argument(os.str());
  }
  std::vector<double> z(o.qq_points);
  for (int j = 0; j < o.qq_points; ++j) z[j] = NormalQuantile((1.0 + (j + 0.5) / o.qq_points) / 2);

  ScaleFit fit;
  fit.s0 = fit.s = s0;
  auto inliers_for = [&](double s) {
    return static_cast<long>(
        std::upper_bound(abs_sorted.begin(), abs_sorted.end(), o.outlier_cutoff * s) -
        abs_sorted.begin());
  };
  long inliers = inliers_for(s0);
  for (int round = 1; round <= o.max_rejection_rounds; ++round) {
    if (inliers < kMinGaussianFitSamples) {
      std::ostringstream os;
      os << "FitGaussianVitalSigma: only " << inliers << " of " << n << " samples lie within "
         << o.outlier_cutoff << "·s of 0 (need " << kMinGaussianFitSamples << ")";
      throw std::invalid_argument(os.str());
    }
    double s = fit.s;
    ceres::Problem problem;
    for (int j = 0; j < o.qq_points; ++j) {
      const double y = SortedQuantile(abs_sorted.data(), inliers, (j + 0.5) / o.qq_points);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<QqResidual, 1, 1>(new QqResidual(y, z[j])),
          MakeLoss(o.loss, o.loss_scale * s0), &s);
    }
    problem.SetParameterLowerBound(&s, 0, s0 / o.scale_bound_factor);
    problem.SetParameterUpperBound(&s, 0, s0 * o.scale_bound_factor);
    ceres::Solver::Summary summary;
    ceres::Solve(SolverOptions(100), &problem, &summary);
    AddSolverRun(summary, fit.summary);
    fit.s = s;
    fit.rounds = round;
    const long next = inliers_for(s);
    const bool settled = next == inliers;
    inliers = next;
    if (settled) break;
  }
  fit.inliers = inliers;
  // On a bound: the QQ line cannot be fitted within a factor scale_bound_factor of the MAD start.
  const double lo = s0 / o.scale_bound_factor, hi = s0 * o.scale_bound_factor;
  if (fit.s <= lo * (1 + 1e-9) || fit.s >= hi * (1 - 1e-9)) fit.summary.at_bound = {"sigma"};
  return fit;
}

double SigmaFromScale(double s, const GaussianVitalFitOptions& o) {
  return s * NormalQuantile((1 + o.quantile) / 2) / std::sqrt(-2 * std::log(1 - o.nominal_vital));
}

std::vector<double> SortedAbs(const std::vector<const std::vector<double>*>& groups,
                              const std::vector<std::pair<size_t, size_t>>& ranges,
                              const std::vector<int>& pick) {
  std::vector<double> out;
  for (int g : pick) {
    const std::vector<double>& v = *groups[g];
    for (size_t i = ranges[g].first; i < ranges[g].second; ++i) out.push_back(std::abs(v[i]));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// ---- k, x0: Bernoulli maximum likelihood ----

// Deviance residual: ½r² = −log-likelihood = softplus(m), m = −z (degraded) or z (nominal).
struct DevianceResidual {
  DevianceResidual(double x, bool degraded) : x_(x), degraded_(degraded) {}
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    using std::abs, std::exp, std::log1p, std::sqrt;
    const T z = theta[0] * (T(x_) - theta[1]);
    const T m = degraded_ ? T(-z) : z;
    T sp = (m > T(0) ? m : T(0)) + log1p(exp(-abs(m)));  // softplus without overflow
    if (sp < T(1e-300)) sp = T(1e-300);  // a perfectly fitted sample: keep √ differentiable
    r[0] = sqrt(T(2) * sp);
    return true;
  }
  double x_;
  bool degraded_;
};

// Fisher residual √(p̂(1−p̂))·z(θ): its JᵀJ is the Bernoulli Fisher information at θ̂.
struct FisherResidual {
  FisherResidual(double x, double weight) : x_(x), w_(weight) {}
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    r[0] = T(w_) * theta[0] * (T(x_) - theta[1]);
    return true;
  }
  double x_, w_;
};

Uncertainty NormalInterval(double value, double variance, double confidence) {
  Uncertainty u;
  u.method = "covariance";
  u.confidence = confidence;
  u.std_error = std::sqrt(variance);
  const double half = NormalQuantile((1 + confidence) / 2) * u.std_error;
  u.lower = value - half;
  u.upper = value + half;
  return u;
}

}  // namespace

const char* ToString(RobustLoss l) {
  switch (l) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "?";
}

void GaussianVitalFitOptions::Validate(const std::string& name) const {
  if (!(quantile > 0) || !(quantile < 1))
    ThrowInvalidField(name, "quantile", quantile, "in (0, 1)");
  if (!(nominal_vital > 0) || !(nominal_vital < 1))
    ThrowInvalidField(name, "nominal_vital", nominal_vital, "in (0, 1)");
  if (qq_points < 8) ThrowInvalidField(name, "qq_points", qq_points, ">= 8");
  if (!std::isfinite(outlier_cutoff) || !(outlier_cutoff > 0))
    ThrowInvalidField(name, "outlier_cutoff", outlier_cutoff, "finite > 0");
  if (max_rejection_rounds < 1)
    ThrowInvalidField(name, "max_rejection_rounds", max_rejection_rounds, ">= 1");
  if (!std::isfinite(loss_scale) || !(loss_scale > 0))
    ThrowInvalidField(name, "loss_scale", loss_scale, "finite > 0");
  if (!std::isfinite(scale_bound_factor) || !(scale_bound_factor > 1))
    ThrowInvalidField(name, "scale_bound_factor", scale_bound_factor, "finite > 1");
  if (bootstrap_replicates < 0)
    ThrowInvalidField(name, "bootstrap_replicates", bootstrap_replicates, ">= 0");
  if (bootstrap_block_samples < 0)
    ThrowInvalidField(name, "bootstrap_block_samples", bootstrap_block_samples, ">= 0");
  if (!(confidence > 0) || !(confidence < 1))
    ThrowInvalidField(name, "confidence", confidence, "in (0, 1)");
}

GaussianVitalFit FitGaussianVitalSigma(const std::vector<std::vector<double>>& runs,
                                       const GaussianVitalFitOptions& o) {
  o.Validate();
  // Bootstrap groups: whole runs, or blocks of bootstrap_block_samples within each run.
  std::vector<const std::vector<double>*> groups;
  std::vector<std::pair<size_t, size_t>> ranges;
  long n = 0;
  for (size_t r = 0; r < runs.size(); ++r) {
    const std::vector<double>& v = runs[r];
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) {
        std::ostringstream os;
        os << "FitGaussianVitalSigma: sample " << i << " of run " << r << " is " << v[i]
           << " (allowed: finite)";
        throw std::invalid_argument(os.str());
      }
    n += static_cast<long>(v.size());
    const size_t block = o.bootstrap_block_samples > 0 ? o.bootstrap_block_samples : v.size();
    for (size_t b = 0; b < v.size(); b += block) {
      groups.push_back(&v);
      ranges.emplace_back(b, std::min(v.size(), b + block));
    }
  }
  if (n < kMinGaussianFitSamples) {
    std::ostringstream os;
    os << "FitGaussianVitalSigma: " << n << " samples given, need at least "
       << kMinGaussianFitSamples;
    throw std::invalid_argument(os.str());
  }
  std::vector<int> all(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) all[g] = static_cast<int>(g);
  const ScaleFit fit = FitHalfNormalScale(SortedAbs(groups, ranges, all), o);

  GaussianVitalFit out;
  out.robust_scale = fit.s;
  out.abs_quantile = fit.s * NormalQuantile((1 + o.quantile) / 2);
  out.sigma = SigmaFromScale(fit.s, o);
  out.samples = n;
  out.inliers = fit.inliers;
  out.rejection_rounds = fit.rounds;
  out.summary = fit.summary;
  std::ostringstream msg;
  msg << fit.rounds << " rejection round(s), " << n - fit.inliers << " of " << n
      << " samples beyond " << o.outlier_cutoff << "·s excluded";
  if (out.summary.AtBound())
    msg << "; s at a bound (s0/" << o.scale_bound_factor << " or s0*" << o.scale_bound_factor
        << ", s0 = " << fit.s0 << ")";
  if (o.bootstrap_replicates == 0) {
    msg << "; no bootstrap requested";
  } else if (groups.size() < 2) {
    out.summary.no_covariance = true;
    msg << "; bootstrap needs at least 2 runs or blocks, got " << groups.size();
  } else {
    std::vector<double> sigmas;
    int failed = 0;
    for (int b = 0; b < o.bootstrap_replicates; ++b) {
      try {
        const std::vector<int> pick =
            ResampleGroups(static_cast<int>(groups.size()), o.seed, static_cast<uint64_t>(b));
        sigmas.push_back(
            SigmaFromScale(FitHalfNormalScale(SortedAbs(groups, ranges, pick), o).s, o));
      } catch (const std::invalid_argument&) {
        ++failed;  // a resample with too few informative samples
      }
    }
    if (!sigmas.empty()) out.sigma_uncertainty = BootstrapUncertainty(sigmas, o.confidence);
    else out.summary.no_covariance = true;
    msg << "; bootstrap over " << groups.size()
        << (o.bootstrap_block_samples > 0 ? " blocks" : " runs");
    if (failed > 0) msg << " (" << failed << " replicates not identifiable, left out)";
  }
  out.summary.message = msg.str();
  return out;
}

GaussianVitalsCalibration CalibrateGaussianVitals(const std::vector<RunTrace>& runs,
                                                  const VitalParams& start,
                                                  const GaussianVitalFitOptions& o) {
  auto fit = [&](VitalChannel c) {
    return FitGaussianVitalSigma(CollectSignal(runs, c, SampleSelection::kNominal), o);
  };
  GaussianVitalsCalibration out;
  out.accel = fit(VitalChannel::kAccel);
  out.heading_rate = fit(VitalChannel::kHeadingRate);
  out.voltage_rate = fit(VitalChannel::kVoltageRate);
  out.vitals = start;
  out.vitals.sigma_accel = out.accel.sigma;
  out.vitals.sigma_heading_rate = out.heading_rate.sigma;
  out.vitals.sigma_voltage_rate = out.voltage_rate.sigma;
  out.vitals.gaussian_form = GaussianForm::kNormalised;
  return out;
}

void LogisticVitalFitOptions::Validate(const std::string& name) const {
  if (!std::isfinite(k_lower) || !(k_lower > 0))
    ThrowInvalidField(name, "k_lower", k_lower, "finite > 0");
  if (!std::isfinite(k_upper) || !(k_upper > k_lower))
    ThrowInvalidField(name, "k_upper", k_upper, "finite > k_lower");
  if (!std::isnan(x0_lower) && !std::isfinite(x0_lower))
    ThrowInvalidField(name, "x0_lower", x0_lower, "finite or NaN (from the data)");
  if (!std::isnan(x0_upper) && !std::isfinite(x0_upper))
    ThrowInvalidField(name, "x0_upper", x0_upper, "finite or NaN (from the data)");
  if (std::isfinite(x0_lower) && std::isfinite(x0_upper) && !(x0_upper > x0_lower))
    ThrowInvalidField(name, "x0_upper", x0_upper, "> x0_lower");
  if (max_iterations < 1) ThrowInvalidField(name, "max_iterations", max_iterations, ">= 1");
  if (!(confidence > 0) || !(confidence < 1))
    ThrowInvalidField(name, "confidence", confidence, "in (0, 1)");
}

LogisticVitalFit FitLogisticVital(const std::vector<double>& x,
                                  const std::vector<std::uint8_t>& degraded,
                                  const LogisticVitalFitOptions& o) {
  o.Validate();
  if (x.size() != degraded.size()) {
    std::ostringstream os;
    os << "FitLogisticVital: " << x.size() << " distance rates but " << degraded.size()
       << " labels";
    throw std::invalid_argument(os.str());
  }
  double sum[2] = {0, 0}, lo = INFINITY, hi = -INFINITY;
  double max_nominal = -INFINITY, min_degraded = INFINITY;
  long count[2] = {0, 0};
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || degraded[i] > 1) {
      std::ostringstream os;
      os << "FitLogisticVital: sample " << i << " has distance rate " << x[i] << " and label "
         << int(degraded[i]) << " (allowed: finite, label 0 or 1)";
      throw std::invalid_argument(os.str());
    }
    sum[degraded[i]] += x[i];
    if (degraded[i])
      min_degraded = std::min(min_degraded, x[i]);
    else
      max_nominal = std::max(max_nominal, x[i]);
    ++count[degraded[i]];
    lo = std::min(lo, x[i]);
    hi = std::max(hi, x[i]);
  }
  if (count[0] == 0 || count[1] == 0) {
    std::ostringstream os;
    os << "FitLogisticVital: need nominal and degraded samples, got " << count[0] << " nominal and "
       << count[1] << " degraded";
    throw std::invalid_argument(os.str());
  }
  if (!(hi > lo)) throw std::invalid_argument("FitLogisticVital: all distance rates are equal");
  const double span = hi - lo;
  const double x0_lo = std::isnan(o.x0_lower) ? lo - span : o.x0_lower;
  const double x0_hi = std::isnan(o.x0_upper) ? hi + span : o.x0_upper;
  const double mean0 = sum[0] / count[0], mean1 = sum[1] / count[1];
  double theta[2] = {
      std::clamp(4.0 / std::max(std::abs(mean1 - mean0), 1e-12), o.k_lower, o.k_upper),
      std::clamp(0.5 * (mean0 + mean1), x0_lo, x0_hi)};

  ceres::Problem problem;
  for (size_t i = 0; i < x.size(); ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DevianceResidual, 1, 2>(
                                 new DevianceResidual(x[i], degraded[i] != 0)),
                             nullptr, theta);
  problem.SetParameterLowerBound(theta, 0, o.k_lower);
  problem.SetParameterUpperBound(theta, 0, o.k_upper);
  problem.SetParameterLowerBound(theta, 1, x0_lo);
  problem.SetParameterUpperBound(theta, 1, x0_hi);
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(o.max_iterations), &problem, &summary);

  LogisticVitalFit out;
  out.k = theta[0];
  out.x0 = theta[1];
  out.samples = static_cast<long>(x.size());
  out.degraded_samples = count[1];
  out.classes_separable = max_nominal < min_degraded;
  AddSolverRun(summary, out.summary);
  std::ostringstream msg;
  const double bound_tol = 1e-9 * (o.k_upper - o.k_lower);
  out.k_at_bound = theta[0] <= o.k_lower + bound_tol || theta[0] >= o.k_upper - bound_tol;
  out.x0_at_bound = theta[1] <= x0_lo + 1e-9 * span || theta[1] >= x0_hi - 1e-9 * span;
  if (out.k_at_bound) out.summary.at_bound.push_back("k");
  if (out.x0_at_bound) out.summary.at_bound.push_back("x0");
  msg << "bounds k in [" << o.k_lower << ", " << o.k_upper << "] s/m, x0 in [" << x0_lo << ", "
      << x0_hi << "] m/s";
  if (out.classes_separable) {
    out.summary.no_covariance = true;
    msg << "; classes separable (every nominal ḋ < every degraded ḋ): the likelihood grows "
           "without bound in k, which stops at the solver tolerance or k_upper; no covariance";
  } else if (out.k_at_bound || out.x0_at_bound) {
    out.summary.no_covariance = true;
    msg << "; estimate at a bound (" << (out.k_at_bound && out.x0_at_bound ? "k, x0" : out.k_at_bound ? "k" : "x0")
        << "): labels inverted or uninformative, no covariance";
  } else {
    ceres::Problem fisher;
    for (size_t i = 0; i < x.size(); ++i) {
      const double p = 1.0 / (1.0 + std::exp(-theta[0] * (x[i] - theta[1])));
      fisher.AddResidualBlock(new ceres::AutoDiffCostFunction<FisherResidual, 1, 2>(
                                  new FisherResidual(x[i], std::sqrt(p * (1 - p)))),
                              nullptr, theta);
    }
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    ceres::Covariance covariance(co);
    const std::vector<std::pair<const double*, const double*>> blocks = {{theta, theta}};
    double cov[4];
    if (covariance.Compute(blocks, &fisher) && covariance.GetCovarianceBlock(theta, theta, cov)) {
      out.k_uncertainty = NormalInterval(theta[0], cov[0], o.confidence);
      out.x0_uncertainty = NormalInterval(theta[1], cov[3], o.confidence);
      out.k_x0_covariance = cov[1];
      msg << "; covariance from the Fisher information";
    } else {
      out.summary.no_covariance = true;
      msg << "; Fisher information singular, no covariance";
    }
  }
  out.summary.message = msg.str();
  return out;
}

}  // namespace roverhm
