#include "calibration/detector_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "calibration/statistics.h"
#include "core/config/validation.h"
#include "core/monitor/monitor_replay.h"

namespace roverhm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Smallest CUSUM threshold written (h > 0 is its range): a nominal statistic that never leaves
// 0 leaves nothing to fit, and any excursion then alarms.
constexpr double kMinCusumThreshold = 1e-6;

// Y of one run: the family's required level at each sample, NaN where the sample is not nominal.
using Series = std::vector<double>;

// Cluster peaks of each run above a base level u₀ (header comment of detector_fit.h).
struct Peaks {
  double base = 0.0;  // u₀
  std::vector<std::vector<double>> per_run;
  double envelope = -kInf;  // max Y over every nominal sample
  long Count() const {
    long n = 0;
    for (const auto& p : per_run) n += static_cast<long>(p.size());
    return n;
  }
};

// Peaks of the clusters of Y above u: exceedances less than `gap` samples apart are one cluster.
void Decluster(const Series& y, double u, long gap, std::vector<double>& peaks) {
  peaks.clear();
  long last = -1;  // last exceedance of the open cluster (−1: none)
  for (long k = 0; k < static_cast<long>(y.size()); ++k) {
    const double v = y[k];
    if (!(v > u)) continue;  // NaN (not nominal) breaks nothing by itself: it is simply not above u
    if (last >= 0 && k - last <= gap)
      peaks.back() = std::max(peaks.back(), v);
    else
      peaks.push_back(v);
    last = k;
  }
}

// u₀: the highest level found with at least `target` clusters, searched by lowering the level
// through the pooled sample quantiles (4, 8, 16, … exceedances per wanted cluster).
Peaks FindPeaks(const std::vector<Series>& Y, const std::vector<long>& gap, long target) {
  Peaks p;
  std::vector<double> pool;
  for (const Series& y : Y)
    for (double v : y)
      if (!std::isnan(v)) {
        pool.push_back(v);
        p.envelope = std::max(p.envelope, v);
      }
  p.per_run.resize(Y.size());
  if (pool.empty()) return p;
  for (size_t want = static_cast<size_t>(4 * target);; want *= 2) {
    const size_t rank = std::min(want, pool.size() - 1);
    std::nth_element(pool.begin(), pool.begin() + static_cast<long>(rank), pool.end(), std::greater<double>());
    p.base = pool[rank];
    const bool all = rank == pool.size() - 1;
    if (all) p.base = std::nextafter(p.base, -kInf);  // every sample counts
    for (size_t i = 0; i < Y.size(); ++i) Decluster(Y[i], p.base, gap[i], p.per_run[i]);
    if (p.Count() >= target || all) return p;
  }
}

// The level of `budget` from pooled peaks (header comment), given the exposure and the envelope.
TailLevel LevelFromPeaks(std::vector<double> peaks, double base, double envelope, double exposure_h,
                         double budget, int n_u, bool clamp_at_zero) {
  TailLevel t;
  t.budget_per_hour = budget;
  t.exposure_h = exposure_h;
  t.clusters = static_cast<long>(peaks.size());
  std::sort(peaks.begin(), peaks.end(), std::greater<double>());
  if (peaks.size() < 2) {
    // No tail to fit: the envelope of the nominal samples (or 0 when nothing was nominal).
    t.level = std::isfinite(envelope) ? envelope : 0.0;
  } else {
    const long nu = std::min<long>(n_u, static_cast<long>(peaks.size()) - 1);
    t.tail_peaks = nu;
    t.threshold = peaks[nu];
    double sum = 0.0;
    for (long i = 0; i < nu; ++i) sum += peaks[i];
    t.scale = sum / static_cast<double>(nu) - t.threshold;
    const double rate_u = static_cast<double>(nu) / exposure_h;
    if (budget < rate_u) {
      t.extrapolated = true;
      t.level = t.threshold + t.scale * std::log(rate_u / budget);
    } else {
      const size_t m = static_cast<size_t>(std::floor(budget * exposure_h));
      t.level = m < peaks.size() ? peaks[m] : base;
    }
  }
  if (clamp_at_zero) t.level = std::max(t.level, 0.0);
  for (double p : peaks) t.empirical_exceedances += p > t.level;
  return t;
}

// The tail level with its bootstrap over runs.
TailLevel FitTail(const Peaks& peaks, const std::vector<double>& run_exposure_h, double budget,
                  const DetectorFitOptions& o, bool clamp_at_zero, std::uint64_t stream) {
  std::vector<double> pooled;
  double exposure = 0.0;
  for (size_t i = 0; i < peaks.per_run.size(); ++i) {
    pooled.insert(pooled.end(), peaks.per_run[i].begin(), peaks.per_run[i].end());
    exposure += run_exposure_h[i];
  }
  TailLevel t = LevelFromPeaks(pooled, peaks.base, peaks.envelope, exposure, budget, o.tail_exceedances,
                               clamp_at_zero);
  const int runs = static_cast<int>(peaks.per_run.size());
  if (o.bootstrap_replicates > 0 && runs >= 2) {
    std::vector<double> replicates;
    for (int b = 0; b < o.bootstrap_replicates; ++b) {
      pooled.clear();
      double e = 0.0;
      for (int g : ResampleGroups(runs, o.seed + stream, static_cast<std::uint64_t>(b))) {
        pooled.insert(pooled.end(), peaks.per_run[g].begin(), peaks.per_run[g].end());
        e += run_exposure_h[g];
      }
      replicates.push_back(
          LevelFromPeaks(pooled, peaks.base, peaks.envelope, e, budget, o.tail_exceedances, clamp_at_zero).level);
    }
    t.uncertainty = BootstrapUncertainty(replicates, o.confidence);
  }
  return t;
}

// The nominal runs of one family, replayed for candidate parameters.
class FamilyEvaluator {
 public:
  FamilyEvaluator(const std::vector<RunTrace>& runs, const std::vector<std::vector<double>>& health,
                  const std::vector<long>& used, ResidualFamily f, FilterInit init)
      : runs_(runs), health_(health), used_(used), family_(f), init_(init) {}

  struct Result {
    std::vector<Series> Y;   // per used run
    double weight_sum = 0.0; // Σ of the objective's weight over samples × channels (adaptive: T̃/(1−κH))
    double offset_sum = 0.0; // Σ of its offset (adaptive: ΔR_tol(0)/(1−κH)); CUSUM: Σ s_k
    long count = 0;          // samples × channels
    bool never_alarms = false;  // κH ≥ 1 somewhere: a persistent offset never alarms there
  };

  // y_k = (|R| − ΔR_tol(0)) / T̃ and the objective's sums.
  Result Adaptive(ThresholdParams tp) const {
    Result r;
    tp.c = 0.0;
    ThresholdParams unit = tp;
    unit.c = 1.0;
    std::vector<double> tol0, tol1;
    for (long i : used_) {
      const RunTrace& run = runs_[i];
      const ThresholdReplay zero(tp, run.sample_period_s, init_), one(unit, run.sample_period_s, init_);
      Series y(run.t_s.size(), NAN);
      for (int c = FirstChannel(family_); c < FirstChannel(family_) + ChannelCount(family_); ++c) {
        const ChannelSeries in = run.Channel(c, health_[i]);
        zero.CalcSeries(in, tol0);
        one.CalcSeries(in, tol1);
        for (long k = 0; k < run.size(); ++k) {
          if (!run.Nominal(k)) continue;
          const double T = tol1[k] - tol0[k];
          const double need = std::abs(run.residual[c][k]) - tol0[k];
          const double yk = T > 0 ? need / T : (need > 0 ? kInf : -kInf);
          if (std::isnan(y[k]) || yk > y[k]) y[k] = yk;
          const double gain = 1.0 - tp.kappa * health_[i][k];
          if (!(gain > 0)) {
            r.never_alarms = true;
          } else {
            r.weight_sum += T / gain;
            r.offset_sum += tol0[k] / gain;
          }
          ++r.count;
        }
      }
      r.Y.push_back(std::move(y));
    }
    return r;
  }

  // y_k = G_k (no restart) and Σ s_k.
  Result Cusum(const ThresholdParams& tp) const {
    Result r;
    std::vector<double> tol, G, scale;
    for (long i : used_) {
      const RunTrace& run = runs_[i];
      const ThresholdReplay replay(tp, run.sample_period_s, init_);
      Series y(run.t_s.size(), NAN);
      for (int c = FirstChannel(family_); c < FirstChannel(family_) + ChannelCount(family_); ++c) {
        replay.CalcSeries(run.Channel(c, health_[i]), tol, &G, &scale);
        for (long k = 0; k < run.size(); ++k) {
          if (!run.Nominal(k)) continue;
          if (std::isnan(y[k]) || G[k] > y[k]) y[k] = G[k];
          r.offset_sum += scale[k];
          ++r.count;
        }
      }
      r.Y.push_back(std::move(y));
    }
    return r;
  }

  // y_k = |R_k|.
  Result Static() const {
    Result r;
    for (long i : used_) {
      const RunTrace& run = runs_[i];
      Series y(run.t_s.size(), NAN);
      for (int c = FirstChannel(family_); c < FirstChannel(family_) + ChannelCount(family_); ++c)
        for (long k = 0; k < run.size(); ++k)
          if (run.Nominal(k)) y[k] = std::max(std::isnan(y[k]) ? 0.0 : y[k], std::abs(run.residual[c][k]));
      r.Y.push_back(std::move(y));
    }
    return r;
  }

 private:
  const std::vector<RunTrace>& runs_;
  const std::vector<std::vector<double>>& health_;
  const std::vector<long>& used_;
  ResidualFamily family_;
  FilterInit init_;
};

void CheckGrid(const std::string& name, const char* field, const std::vector<double>& grid, const ValueRange& r) {
  if (grid.empty()) ThrowInvalidField(name, field, NAN, "a non-empty list");
  for (double v : grid)
    if (!r.Contains(v)) ThrowInvalidField(name, field, v, RangeText(r));
}

// The parameters of the coordinate search, in order.
enum class Shape { kKappa, kHpf, kLpf, kSlope, kRoughness };
constexpr Shape kShapes[] = {Shape::kKappa, Shape::kHpf, Shape::kLpf, Shape::kSlope, Shape::kRoughness};
const char* NameOf(Shape s) {
  switch (s) {
    case Shape::kKappa: return "kappa";
    case Shape::kHpf: return "hpf.cutoff_hz";
    case Shape::kLpf: return "lpf.cutoff_hz";
    case Shape::kSlope: return "terrain_slope_gain";
    case Shape::kRoughness: return "terrain_roughness_gain_per_m";
  }
  return "?";
}
double& ShapeField(ThresholdParams& p, Shape s) {
  switch (s) {
    case Shape::kKappa: return p.kappa;
    case Shape::kHpf: return p.hpf.cutoff_hz;
    case Shape::kLpf: return p.lpf.cutoff_hz;
    case Shape::kSlope: return p.terrain_slope_gain;
    case Shape::kRoughness: return p.terrain_roughness_gain_per_m;
  }
  return p.kappa;
}

}  // namespace

std::string TailLevel::Describe() const {
  std::ostringstream os;
  os.precision(4);
  if (tail_peaks == 0) {
    os << clusters << " clusters: no tail to fit, the nominal envelope";
  } else {
    os << "u = " << threshold << ", beta = " << scale << " (" << tail_peaks << " of " << clusters
       << " clusters), E = " << exposure_h << " h, budget " << budget_per_hour << "/h"
       << (extrapolated ? " (extrapolated)" : " (empirical)") << ", " << empirical_exceedances
       << " nominal clusters above";
  }
  return os.str();
}

void DetectorFitOptions::Validate(const std::string& name) const {
  if (!std::isfinite(false_alarms_per_hour) || !(false_alarms_per_hour > 0))
    ThrowInvalidField(name, "false_alarms_per_hour", false_alarms_per_hour, "finite > 0");
  if (tail_exceedances < 5) ThrowInvalidField(name, "tail_exceedances", tail_exceedances, ">= 5");
  if (!std::isfinite(cluster_gap_s) || !(cluster_gap_s >= 0))
    ThrowInvalidField(name, "cluster_gap_s", cluster_gap_s, "finite >= 0");
  if (!std::isfinite(cusum_window_s) || !(cusum_window_s > 0))
    ThrowInvalidField(name, "cusum_window_s", cusum_window_s, "finite > 0");
  if (sweeps < 1) ThrowInvalidField(name, "sweeps", sweeps, ">= 1");
  CheckGrid(name, "kappa_grid", kappa_grid, Between(0, 0.99));
  CheckGrid(name, "hpf_cutoff_grid_hz", hpf_cutoff_grid_hz, kFilterFrequencyRange_hz);
  CheckGrid(name, "lpf_cutoff_grid_hz", lpf_cutoff_grid_hz, kFilterFrequencyRange_hz);
  CheckGrid(name, "terrain_share_grid", terrain_share_grid, Between(0, 100));
  CheckGrid(name, "cusum_drift_grid", cusum_drift_grid, kCusumDriftRange);
  if (!Between(0, 0.99).Contains(start_kappa)) ThrowInvalidField(name, "start_kappa", start_kappa, "[0, 0.99]");
  if (!kFilterFrequencyRange_hz.Contains(start_hpf_cutoff_hz))
    ThrowInvalidField(name, "start_hpf_cutoff_hz", start_hpf_cutoff_hz, RangeText(kFilterFrequencyRange_hz));
  if (!kFilterFrequencyRange_hz.Contains(start_lpf_cutoff_hz))
    ThrowInvalidField(name, "start_lpf_cutoff_hz", start_lpf_cutoff_hz, RangeText(kFilterFrequencyRange_hz));
  if (!kCusumDriftRange.Contains(start_cusum_drift))
    ThrowInvalidField(name, "start_cusum_drift", start_cusum_drift, RangeText(kCusumDriftRange));
  if (bootstrap_replicates < 0) ThrowInvalidField(name, "bootstrap_replicates", bootstrap_replicates, ">= 0");
  if (!(confidence > 0) || !(confidence < 1)) ThrowInvalidField(name, "confidence", confidence, "in (0, 1)");
}

DetectorFit FitDetectors(const std::vector<RunTrace>& runs, const HealthMonitorParams& monitor,
                         const DetectorFitOptions& o) {
  o.Validate();
  monitor.Validate();
  if (monitor.initial_state != FilterInit::kSteadyState)
    throw std::invalid_argument(
        "FitDetectors: monitor.initial_state must be steady-state (with zero initial filters the "
        "constant c reaches the threshold only as c(1 − e^{−t/τ}), and the tolerance is not linear in c)");
  DetectorFit out;
  out.params = monitor;
  // Health of every run with the monitor's vitals; the runs with nominal samples; exposure.
  std::vector<std::vector<double>> health(runs.size());
  std::vector<long> used, gap;
  std::vector<double> exposure_h;
  int channels_available = kResidualChannelCount;
  double slope_sum = 0.0, roughness_sum = 0.0;
  long nominal = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunTrace& run = runs[i];
    run.Validate("runs[" + std::to_string(i) + "]");
    long n = 0;
    for (long k = 0; k < run.size(); ++k)
      if (run.Nominal(k)) {
        ++n;
        slope_sum += run.map_slope[k];
        roughness_sum += run.map_roughness_m[k];
      }
    if (n == 0) continue;
    health[i] = ReplayTraceHealth(run, monitor);
    used.push_back(static_cast<long>(i));
    gap.push_back(static_cast<long>(std::ceil(o.cluster_gap_s / run.sample_period_s)));
    exposure_h.push_back(static_cast<double>(n) * run.sample_period_s / 3600.0);
    channels_available = std::min(channels_available, run.ChannelCount());
    nominal += n;
  }
  if (used.empty()) {
    std::ostringstream os;
    os << "FitDetectors: the " << runs.size() << " runs have no nominal samples (active, before onset)";
    throw std::invalid_argument(os.str());
  }
  for (double e : exposure_h) out.exposure_h += e;
  out.runs = static_cast<long>(used.size());
  const double mean_slope = slope_sum / static_cast<double>(nominal);
  const double mean_roughness = roughness_sum / static_cast<double>(nominal);
  const int channels = std::min(monitor.ChannelsUsed(), channels_available);
  const double per_channel = o.false_alarms_per_hour / static_cast<double>(channels);

  std::uint64_t stream = 0;
  for (ResidualFamily f : kResidualFamilies) {
    if (FirstChannel(f) + ChannelCount(f) > channels) continue;
    FamilyFit fit;
    fit.family = f;
    fit.channels = ChannelCount(f);
    fit.samples = nominal;
    fit.mean_slope = mean_slope;
    fit.mean_roughness_m = mean_roughness;
    const double budget = per_channel * ChannelCount(f);
    const FamilyEvaluator eval(runs, health, used, f, monitor.initial_state);

    // Adaptive: the coordinate search over the shape, c from the budget at every point.
    ThresholdParams tp = monitor.Threshold(f);
    tp.kappa = o.start_kappa;
    tp.hpf.cutoff_hz = o.start_hpf_cutoff_hz;
    tp.lpf.cutoff_hz = o.start_lpf_cutoff_hz;
    tp.terrain_slope_gain = tp.terrain_roughness_gain_per_m = 0.0;
    tp.cusum.drift = o.start_cusum_drift;
    std::map<std::tuple<double, double, double, double, double>, std::pair<double, double>> cache;  // → (J, c)
    auto evaluate = [&](const ThresholdParams& p) -> std::pair<double, double> {
      const auto key = std::make_tuple(p.kappa, p.hpf.cutoff_hz, p.lpf.cutoff_hz, p.terrain_slope_gain,
                                       p.terrain_roughness_gain_per_m);
      if (auto it = cache.find(key); it != cache.end()) return it->second;
      const FamilyEvaluator::Result r = eval.Adaptive(p);
      const Peaks peaks = FindPeaks(r.Y, gap, o.tail_exceedances);
      DetectorFitOptions no_bootstrap = o;
      no_bootstrap.bootstrap_replicates = 0;
      const double c = FitTail(peaks, exposure_h, budget, no_bootstrap, true, 0).level;
      const double J = r.never_alarms ? kInf : (c * r.weight_sum + r.offset_sum) / static_cast<double>(r.count);
      return cache[key] = {J, c};
    };
    auto grid_of = [&](Shape s) -> std::vector<double> {
      switch (s) {
        case Shape::kKappa: return o.kappa_grid;
        case Shape::kHpf: return o.hpf_cutoff_grid_hz;
        case Shape::kLpf: return o.lpf_cutoff_grid_hz;
        case Shape::kSlope:
        case Shape::kRoughness: {
          const double mean = s == Shape::kSlope ? mean_slope : mean_roughness;
          std::vector<double> g;
          if (!(mean > 0)) return {0.0};  // the map shows nothing: no terrain term to fit
          for (double m : o.terrain_share_grid) g.push_back(std::min(m / mean, kTerrainGainRange.max));
          return g;
        }
      }
      return {};
    };
    auto [J, c] = evaluate(tp);
    fit.summary.initial_cost = J;
    fit.path.push_back({"start", 0.0, c, J});
    for (int sweep = 0; sweep < o.sweeps; ++sweep)
      for (Shape s : kShapes)
        for (double v : grid_of(s)) {
          ThresholdParams trial = tp;
          ShapeField(trial, s) = v;
          const auto [Jt, ct] = evaluate(trial);
          fit.path.push_back({NameOf(s), v, ct, Jt});
          if (Jt < J * (1 - 1e-12)) {  // ties keep the current value
            tp = trial;
            J = Jt;
            c = ct;
          }
        }
    {
      const FamilyEvaluator::Result r = eval.Adaptive(tp);
      fit.adaptive = FitTail(FindPeaks(r.Y, gap, o.tail_exceedances), exposure_h, budget, o, true, ++stream);
      tp.c = fit.adaptive.level;
      fit.adaptive_objective = J;
    }

    // CUSUM: ν over its grid with h from the budget, on the adaptive result's scale c·T + th_d.
    const double samples_in_window = o.cusum_window_s / runs[used.front()].sample_period_s;
    double best = kInf;
    ThresholdParams best_cusum = tp;
    std::vector<double> drifts = o.cusum_drift_grid;
    drifts.insert(drifts.begin(), o.start_cusum_drift);
    for (double nu : drifts) {
      ThresholdParams trial = tp;
      trial.cusum.drift = nu;
      const FamilyEvaluator::Result r = eval.Cusum(trial);
      const Peaks peaks = FindPeaks(r.Y, gap, o.tail_exceedances);
      DetectorFitOptions no_bootstrap = o;
      no_bootstrap.bootstrap_replicates = 0;
      const double h = std::max(FitTail(peaks, exposure_h, budget, no_bootstrap, true, 0).level, kMinCusumThreshold);
      const double Jc = (nu + h / samples_in_window) * r.offset_sum / static_cast<double>(r.count);
      fit.path.push_back({"cusum.drift", nu, h, Jc});
      if (Jc < best * (1 - 1e-12)) {
        best = Jc;
        best_cusum = trial;
      }
    }
    {
      const FamilyEvaluator::Result r = eval.Cusum(best_cusum);
      fit.cusum = FitTail(FindPeaks(r.Y, gap, o.tail_exceedances), exposure_h, budget, o, true, ++stream);
      tp.cusum.drift = best_cusum.cusum.drift;
      tp.cusum.threshold = std::max(fit.cusum.level, kMinCusumThreshold);
      fit.cusum_objective = best;
    }

    // Static level.
    {
      const FamilyEvaluator::Result r = eval.Static();
      fit.fixed = FitTail(FindPeaks(r.Y, gap, o.tail_exceedances), exposure_h, budget, o, true, ++stream);
      fit.static_level = fit.fixed.level;
    }

    fit.threshold = tp;
    fit.summary.solver = "grid search + POT";
    fit.summary.termination = "GRID_SEARCH";
    fit.summary.final_cost = fit.adaptive_objective;
    fit.summary.no_covariance = o.bootstrap_replicates > 0 && used.size() < 2;
    std::ostringstream msg;
    msg.precision(4);
    msg << ToString(f) << ": " << fit.path.size() << " grid points; J = " << fit.adaptive_objective << " "
        << UnitOf(f) << " (start " << fit.summary.initial_cost << "); c: " << fit.adaptive.Describe()
        << "; CUSUM nu = " << tp.cusum.drift << ", h: " << fit.cusum.Describe();
    if (fit.summary.no_covariance) msg << "; bootstrap needs at least 2 runs with nominal samples";
    fit.summary.message = msg.str();
    out.params.Threshold(f) = tp;
    out.params.Static(f).level = fit.static_level;
    out.families.push_back(std::move(fit));
  }
  out.params.Validate();
  return out;
}

}  // namespace roverhm
