#include "core/monitor/adaptive_threshold.h"

#include "core/config/validation.h"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

const char* ToString(ThresholdInput s) {
  return s == ThresholdInput::kResidual ? "residual" : "command";
}

ThresholdInput ParseThresholdInput(const std::string& s, const std::string& option) {
  if (s == "residual") return ThresholdInput::kResidual;
  if (s == "command") return ThresholdInput::kCommand;
  throw std::invalid_argument(option + ": unknown value '" + s + "' (allowed: residual|command)");
}

const char* ToString(FilterInit s) { return s == FilterInit::kSteadyState ? "steady-state" : "zero"; }

FilterInit ParseFilterInit(const std::string& s, const std::string& option) {
  if (s == "steady-state") return FilterInit::kSteadyState;
  if (s == "zero") return FilterInit::kZero;
  throw std::invalid_argument(option + ": unknown value '" + s + "' (allowed: steady-state|zero)");
}

void ThresholdParams::Validate(const std::string& name) const {
  CheckFields(ThresholdFields(), *this, name);
  if (hpf.kind != FilterKind::kHighPass)
    throw std::invalid_argument(name + ".hpf: must be a high-pass filter, got " + ToString(hpf.kind));
  if (lpf.kind != FilterKind::kLowPass)
    throw std::invalid_argument(name + ".lpf: must be a low-pass filter, got " + ToString(lpf.kind));
}

const FieldTable<ThresholdParams>& ThresholdFields() {
  static const FieldTable<ThresholdParams> table = [] {
    using P = ThresholdParams;
    FieldTable<P> t;
    t.push_back(Number<P>("c", [](auto& p) -> auto& { return p.c; }, "residual unit", kThresholdLevelRange,
                          "constant part th_c of the tolerance"));
    t.push_back(Number<P>("kappa", [](auto& p) -> auto& { return p.kappa; }, "1", kThresholdGainRange,
                          "gain of th_l = kappa H |R| (the paper's 1)"));
    t.push_back(Number<P>("demand_gain", [](auto& p) -> auto& { return p.demand_gain; }, "1", kThresholdGainRange,
                          "gain g of th_d = g |HPF(U)| (the paper's 1)"));
    t.push_back(Choice<P>("input", [](auto& p) -> auto& { return p.input; }, {"residual", "command"},
                          ParseThresholdInput,
                          "high-pass input U: the residual (the paper's Fig. 5) or the command of its quantity"));
    t.push_back(Flag<P>("unwrap_angle", [](auto& p) -> auto& { return p.unwrap_angle; },
                        "unwrap the high-pass input sample to sample (angles: a 2 pi wrap is not dynamics)"));
    NestFields(t, "hpf", [](auto& p) -> auto& { return p.hpf; }, FilterFields());
    NestFields(t, "lpf", [](auto& p) -> auto& { return p.lpf; }, FilterFields());
    for (Field<P>& f : t) {
      if (f.path.rfind("hpf.", 0) == 0) f.doc = "high-pass of U: " + f.doc;
      if (f.path.rfind("lpf.", 0) == 0) f.doc = "low-pass of the tolerance: " + f.doc;
    }
    t.push_back(Number<P>("terrain_slope_gain", [](auto& p) -> auto& { return p.terrain_slope_gain; }, "1",
                          kTerrainGainRange,
                          "beta_s of th_c = c (1 + beta_s S + beta_q Q), S the map's slope under the rover "
                          "(docs/model.md 7.8)"));
    t.push_back(Number<P>("terrain_roughness_gain_per_m",
                          [](auto& p) -> auto& { return p.terrain_roughness_gain_per_m; }, "1/m", kTerrainGainRange,
                          "beta_q of th_c = c (1 + beta_s S + beta_q Q), Q the map's roughness under the rover"));
    t.push_back(Number<P>("cusum.drift", [](auto& p) -> auto& { return p.cusum.drift; }, "1", kCusumDriftRange,
                          "CUSUM drift nu (monitor.detector: cusum): z = R / (th_c + th_d) must stay above it to "
                          "accumulate (docs/model.md 7.9)"));
    t.push_back(Number<P>("cusum.threshold", [](auto& p) -> auto& { return p.cusum.threshold; }, "1",
                          kCusumThresholdRange, "CUSUM decision threshold h: alarm when max(g+, g-) > h"));
    return t;
  }();
  return table;
}

bool ThresholdParams::operator==(const ThresholdParams& o) const {
  return c == o.c && kappa == o.kappa && demand_gain == o.demand_gain && hpf == o.hpf && lpf == o.lpf && input == o.input &&
         unwrap_angle == o.unwrap_angle && terrain_slope_gain == o.terrain_slope_gain &&
         terrain_roughness_gain_per_m == o.terrain_roughness_gain_per_m && cusum == o.cusum;
}

ThresholdParams ThresholdParams::PaperFigureHeading() {
  ThresholdParams p;
  p.c = DegToRad(2.0);
  p.unwrap_angle = true;
  return p;
}

ThresholdParams ThresholdParams::PaperFigureVelocity() {
  ThresholdParams p;
  p.c = 0.02;
  return p;
}

bool StaticThreshold::Alarm(double residual) const { return std::abs(residual) > level; }

void StaticThreshold::Validate(const std::string& name) const {
  if (!kThresholdLevelRange.Contains(level)) ThrowInvalidField("", name, level, RangeText(kThresholdLevelRange));
}

ThresholdBlock::ThresholdBlock(const ThresholdParams& p) : p_(p), hpf_(p.hpf), lpf_(p.lpf) {
  p_.Validate("threshold");
}

void ThresholdBlock::CalcDerivatives(const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const ThresholdHeld& held,
                                     Eigen::Ref<Eigen::VectorXd> xdot) const {
  const int nh = hpf_.StateSize(), nl = lpf_.StateSize();
  hpf_.CalcDerivatives(x.segment(0, nh), held.hpf_input, xdot.segment(0, nh));
  lpf_.CalcDerivatives(x.segment(nh, nl), held.lpf_input, xdot.segment(nh, nl));
}

void ThresholdBlock::CalcJacobian(Eigen::Ref<Eigen::MatrixXd> J) const {
  const int nh = hpf_.StateSize(), nl = lpf_.StateSize();
  J.setZero();
  hpf_.CalcJacobian(J.block(0, 0, nh, nh));
  lpf_.CalcJacobian(J.block(nh, nh, nl, nl));
}

void ThresholdBlock::AppendJacobianTriplets(int offset,
                                            std::vector<Eigen::Triplet<double>>& out) const {
  const int nh = hpf_.StateSize(), nl = lpf_.StateSize();
  for (int i = 0; i < nh; ++i)
    for (int j = 0; j < nh; ++j)
      if (hpf_.a(i, j) != 0.0) out.emplace_back(offset + i, offset + j, hpf_.a(i, j));
  for (int i = 0; i < nl; ++i)
    for (int j = 0; j < nl; ++j)
      if (lpf_.a(i, j) != 0.0) out.emplace_back(offset + nh + i, offset + nh + j, lpf_.a(i, j));
}

double ThresholdBlock::HpfInput(double residual, double command, const ThresholdHeld& held) const {
  const double u = p_.input == ThresholdInput::kResidual ? residual : command;
  if (!p_.unwrap_angle || !held.primed) return u;
  return held.hpf_input + WrapAngle(u - held.hpf_input);
}

namespace {
// z = R / scale, ±∞ for a zero scale under a nonzero residual, 0 when both are 0.
double NormalisedResidual(double residual, double scale) {
  if (scale > 0) return residual / scale;
  if (residual == 0) return 0.0;
  return residual > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
}
}  // namespace

ThresholdSample ThresholdBlock::OnSample(const Eigen::Ref<const Eigen::VectorXd>& x,
                                         double residual, double command, double health,
                                         const MapFeatures& terrain, ThresholdHeld& held) const {
  const int nh = hpf_.StateSize(), nl = lpf_.StateSize();
  ThresholdSample s;
  s.residual = residual;
  const double u = HpfInput(residual, command, held);
  s.th_c = p_.c * p_.TerrainFactor(terrain);
  s.th_d = p_.demand_gain * std::abs(hpf_.Output(x.segment(0, nh), u));
  s.th_l = p_.kappa * health * std::abs(residual);
  const double w = s.th_c + s.th_d + s.th_l;
  s.tolerance = lpf_.Output(x.segment(nh, nl), w);
  s.alarm = Alarm(residual, s.tolerance);
  // CUSUM (header comment): two one-sided tests on z, restarted after an alarm.
  s.normalised = NormalisedResidual(residual, s.th_c + s.th_d);
  s.cusum = CusumUpdate(s.normalised, p_.cusum.drift, held.cusum_up, held.cusum_down);
  s.cusum_alarm = s.cusum > p_.cusum.threshold;
  if (s.cusum_alarm) held.cusum_up = held.cusum_down = 0.0;
  held.hpf_input = u;
  held.lpf_input = w;
  held.primed = true;
  return s;
}

void ThresholdBlock::CalcInitialState(double residual, double command, double health,
                                      const MapFeatures& terrain, FilterInit init,
                                      Eigen::Ref<Eigen::VectorXd> x) const {
  const int nh = hpf_.StateSize(), nl = lpf_.StateSize();
  if (init == FilterInit::kZero) {
    x.setZero();
    return;
  }
  const double u = p_.input == ThresholdInput::kResidual ? residual : command;
  hpf_.CalcSteadyState(u, x.segment(0, nh));
  // At rest the HPF output is (DC gain 0)·u = 0, so w_0 = c T_0 + κ H_0 |R_0|.
  const double th_d = p_.demand_gain * std::abs(hpf_.Output(x.segment(0, nh), u));
  const double w = p_.c * p_.TerrainFactor(terrain) + th_d + p_.kappa * health * std::abs(residual);
  lpf_.CalcSteadyState(w, x.segment(nh, nl));
}

}  // namespace roverhm
