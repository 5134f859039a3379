#include "core/monitor/health_monitor.h"

#include <cmath>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

const char* ToString(Detector d) {
  switch (d) {
    case Detector::kAdaptive: return "adaptive";
    case Detector::kStatic: return "static";
    case Detector::kCusum: return "cusum";
  }
  return "?";
}

Detector ParseDetector(const std::string& s, const std::string& option) {
  if (s == "adaptive") return Detector::kAdaptive;
  if (s == "static") return Detector::kStatic;
  if (s == "cusum") return Detector::kCusum;
  throw std::invalid_argument(option + ": unknown value '" + s + "' (allowed: adaptive|static|cusum)");
}

void HealthMonitorParams::Validate() const {
  // The key ranges (the table), then what a table cannot say: each threshold's filter kinds.
  CheckFields(HealthMonitorFields(), *this, "monitor");
  for (ResidualFamily f : kResidualFamilies) Threshold(f).Validate("monitor." + ThresholdKey(f));
}

bool HealthMonitorParams::operator==(const HealthMonitorParams& o) const {
  for (ResidualFamily f : kResidualFamilies)
    if (!(Threshold(f) == o.Threshold(f)) || !(Static(f) == o.Static(f))) return false;
  return detector == o.detector && terrain == o.terrain && vitals == o.vitals && health == o.health &&
         actuator_residuals == o.actuator_residuals && initial_state == o.initial_state;
}

std::string ThresholdKey(ResidualFamily f) { return std::string(ToString(f)) + "_threshold"; }

std::string StaticLevelKey(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kHeading: return "heading_rad";
    case ResidualFamily::kVelocity: return "velocity_m_s";
    case ResidualFamily::kWheelSpeed: return "wheel_speed_rad_s";
    case ResidualFamily::kMotorCurrent: return "motor_current_A";
    case ResidualFamily::kEffort: return "effort_V";
  }
  throw std::logic_error("StaticLevelKey: unknown residual family");
}

const FieldTable<HealthMonitorParams>& HealthMonitorFields() {
  static const FieldTable<HealthMonitorParams> table = [] {
    using M = HealthMonitorParams;
    FieldTable<M> t;
    t.push_back(Choice<M>("detector", [](auto& m) -> auto& { return m.detector; }, {"adaptive", "static", "cusum"},
                          ParseDetector,
                          "the test whose alarm every verdict and the isolation read: the paper's adaptive "
                          "threshold, the static level, or a two-sided CUSUM on R / (th_c + th_d) (docs/model.md 7.9)"));
    t.push_back(Flag<M>("actuator_residuals", [](auto& m) -> auto& { return m.actuator_residuals; },
                        "run the actuator-level residuals (wheel speed, motor current, effort; docs/model.md 7a); "
                        "false: the paper's heading and velocity residuals only"));
    NestFields(t, "terrain", [](auto& m) -> auto& { return m.terrain; }, MapFeatureFields());
    NestFields(t, "vitals", [](auto& m) -> auto& { return m.vitals; }, VitalFields());
    NestFields(t, "health", [](auto& m) -> auto& { return m.health; }, HealthFields());
    for (ResidualFamily f : kResidualFamilies) {
      const size_t first = t.size();
      NestFields(t, ThresholdKey(f), [f](auto& m) -> auto& { return m.Threshold(f); }, ThresholdFields());
      for (size_t i = first; i < t.size(); ++i) {
        t[i].doc = std::string(ToString(f)) + " residual: " + t[i].doc;
        if (t[i].unit == "residual unit") t[i].unit = UnitOf(f);
      }
    }
    for (ResidualFamily f : kResidualFamilies)
      t.push_back(Number<M>("static_thresholds." + StaticLevelKey(f),
                            [f](auto& m) -> auto& { return m.Static(f).level; }, UnitOf(f), kThresholdLevelRange,
                            std::string("static level of the ") + ToString(f) + " residual: alarm when |R| > level"));
    t.push_back(Choice<M>("initial_state", [](auto& m) -> auto& { return m.initial_state; }, {"steady-state", "zero"},
                          ParseFilterInit,
                          "every monitor filter at rest for the first sample's inputs, or at 0 (an alarm-prone "
                          "start-up transient)"));
    return t;
  }();
  return table;
}

ThresholdParams& HealthMonitorParams::Threshold(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kHeading: return heading_threshold;
    case ResidualFamily::kVelocity: return velocity_threshold;
    case ResidualFamily::kWheelSpeed: return wheel_speed_threshold;
    case ResidualFamily::kMotorCurrent: return motor_current_threshold;
    case ResidualFamily::kEffort: return effort_threshold;
  }
  throw std::logic_error("HealthMonitorParams::Threshold: unknown residual family");
}
const ThresholdParams& HealthMonitorParams::Threshold(ResidualFamily f) const {
  return const_cast<HealthMonitorParams*>(this)->Threshold(f);
}

StaticThreshold& HealthMonitorParams::Static(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kHeading: return heading_static;
    case ResidualFamily::kVelocity: return velocity_static;
    case ResidualFamily::kWheelSpeed: return wheel_speed_static;
    case ResidualFamily::kMotorCurrent: return motor_current_static;
    case ResidualFamily::kEffort: return effort_static;
  }
  throw std::logic_error("HealthMonitorParams::Static: unknown residual family");
}
const StaticThreshold& HealthMonitorParams::Static(ResidualFamily f) const {
  return const_cast<HealthMonitorParams*>(this)->Static(f);
}

HealthMonitorParams MonitorPreset(const std::string& name) {
  HealthMonitorParams p;
  if (name == "default") return p;
  if (name != "paper")
    throw std::invalid_argument("preset: unknown preset '" + name + "' (allowed: default|paper)");
  p.heading_threshold = ThresholdParams::PaperFigureHeading();
  p.velocity_threshold = ThresholdParams::PaperFigureVelocity();
  // The paper draws its static threshold "for comparison" without a value; the preset keeps the
  // interpretation of docs/model.md §7.7 (5°, half the gyro-offset test case; 0.05 m/s, 20 % of
  // the cruise speed), not the built-in calibrated levels.
  p.heading_static.level = DegToRad(5.0);
  p.velocity_static.level = 0.05;
  p.actuator_residuals = false;
  p.vitals = VitalParams::Paper();  // the raw vitals with the paper's σ, k, x0
  return p;
}

double MonitorInputs::DistanceToTarget() const { return std::hypot(x_m - target_x_m, y_m - target_y_m); }

double MonitorInputs::Residual(int c) const {
  if (c == 0) return heading_residual_rad;
  if (c == 1) return velocity_residual_m_s;
  return actuator_residual.at(static_cast<size_t>(c - kPaperChannelCount));
}

double MonitorInputs::Command(int c) const {
  if (c == 0) return heading_command_rad;
  if (c == 1) return velocity_command_m_s;
  return actuator_expected.at(static_cast<size_t>(c - kPaperChannelCount));
}

const ResidualSample& MonitorSample::channel(int c) const {
  return const_cast<MonitorSample*>(this)->channel(c);
}

ResidualSample& MonitorSample::channel(int c) {
  if (c == 0) return heading;
  if (c == 1) return velocity;
  return actuator.at(static_cast<size_t>(c - kPaperChannelCount));
}

namespace {
std::array<ThresholdBlock, kResidualFamilyCount> MakeBlocks(const HealthMonitorParams& p) {
  std::array<ThresholdBlock, kResidualFamilyCount> b;
  for (ResidualFamily f : kResidualFamilies) b[static_cast<int>(f)] = ThresholdBlock(p.Threshold(f));
  return b;
}
}  // namespace

HealthMonitor::HealthMonitor(const HealthMonitorParams& p)
    : p_(p),
      health_filter_((p.Validate(), p.health.FilterSpecification())),
      blocks_(MakeBlocks(p)),
      differentiator_(p.vitals) {
  layout_.health_offset = 0;
  layout_.health_size = health_filter_.StateSize();
  int offset = layout_.health_offset + layout_.health_size;
  for (int c = 0; c < kResidualChannelCount; ++c) {
    layout_.channel_offset[c] = offset;
    layout_.channel_size[c] = c < p_.ChannelsUsed() ? Block(c).StateSize() : 0;
    offset += layout_.channel_size[c];
  }
  layout_.size = offset;
}

std::vector<std::string> HealthMonitor::StateNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < layout_.health_size; ++i)
    names.push_back("health_filter.x" + std::to_string(i + 1));
  for (int c = 0; c < p_.ChannelsUsed(); ++c) {
    const ResidualChannel ch = ChannelAt(c);
    std::string name = std::string(ToString(ch.family)) + "_threshold";
    const std::string channel = ChannelName(c);
    if (channel.find('.') != std::string::npos) name += channel.substr(channel.find('.'));
    const ThresholdBlock& b = Block(c);
    for (int i = 0; i < b.hpf().StateSize(); ++i) names.push_back(name + ".hpf.x" + std::to_string(i + 1));
    for (int i = 0; i < b.lpf().StateSize(); ++i) names.push_back(name + ".lpf.x" + std::to_string(i + 1));
  }
  return names;
}

VitalRawSample HealthMonitor::RawOf(const MonitorInputs& in) {
  VitalRawSample s;
  s.forward_accel_m_s2 = in.forward_accel_m_s2;
  s.x_m = in.x_m;
  s.y_m = in.y_m;
  s.target_x_m = in.target_x_m;
  s.target_y_m = in.target_y_m;
  s.target_index = in.target_index;
  s.heading_rad = in.heading_rad;
  s.yaw_rate_rad_s = in.yaw_rate_rad_s;
  s.v_left_V = in.v_left_V;
  s.v_right_V = in.v_right_V;
  return s;
}

void HealthMonitor::CalcInitialState(const MonitorInputs& in, Eigen::Ref<Eigen::VectorXd> x) const {
  const MonitorStateLayout& L = layout_;
  if (p_.initial_state == FilterInit::kZero) {
    x.setZero();
    return;
  }
  // What OnSample would see at the first sample: a fresh history (rates 0).
  VitalSignalHistory first;
  const VitalInputs sig = differentiator_.Update(first, 0.0, RawOf(in), in.observer);
  const HealthValue hv = CalcHealth(p_.health, CalcVitals(p_.vitals, sig));
  health_filter_.CalcSteadyState(hv.health_raw, x.segment(L.health_offset, L.health_size));
  const double h_f = health_filter_.Output(x.segment(L.health_offset, L.health_size), hv.health_raw);
  for (int c = 0; c < p_.ChannelsUsed(); ++c)
    Block(c).CalcInitialState(in.Residual(c), in.Command(c), h_f, in.map, FilterInit::kSteadyState,
                              x.segment(L.channel_offset[c], L.channel_size[c]));
}

MonitorSample HealthMonitor::OnSample(HealthMonitorData& data, long k, double t,
                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const MonitorInputs& in) const {
  const MonitorStateLayout& L = layout_;
  MonitorSample s;
  s.k = k;
  s.t_s = t;
  s.distance_to_target_m = in.DistanceToTarget();
  s.signals = differentiator_.Update(data.signals, t, RawOf(in), in.observer);
  s.vitals = CalcVitals(p_.vitals, s.signals);
  const HealthValue hv = CalcHealth(p_.health, s.vitals);
  s.probability = hv.probability;
  s.health_raw = hv.health_raw;
  s.health_filtered = health_filter_.Output(x.segment(L.health_offset, L.health_size), hv.health_raw);
  for (int c = 0; c < p_.ChannelsUsed(); ++c) {
    ResidualSample& r = s.channel(c);
    const double residual = in.Residual(c);
    r.adaptive = Block(c).OnSample(x.segment(L.channel_offset[c], L.channel_size[c]), residual,
                                   in.Command(c), s.health_filtered, in.map, data.channel[c]);
    const StaticThreshold& level = p_.Static(ChannelAt(c).family);
    r.static_threshold = level.level;
    r.static_alarm = level.Alarm(residual);
    r.alarm = p_.detector == Detector::kAdaptive ? r.adaptive.alarm
              : p_.detector == Detector::kStatic ? r.static_alarm
                                                 : r.adaptive.cusum_alarm;
  }
  data.health_input = hv.health_raw;
  return s;
}

MonitorSample HealthMonitor::Step(HealthMonitorData& data, long k, double t,
                                  Eigen::Ref<Eigen::VectorXd> x, const MonitorInputs& in) const {
  if (k == 0) {
    Reset(data);
    CalcInitialState(in, x);
  }
  return OnSample(data, k, t, x, in);
}

void HealthMonitor::CalcDerivatives(const HealthMonitorData& data,
                                    const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::VectorXd> xdot) const {
  const MonitorStateLayout& L = layout_;
  health_filter_.CalcDerivatives(x.segment(L.health_offset, L.health_size), data.health_input,
                                 xdot.segment(L.health_offset, L.health_size));
  for (int c = 0; c < p_.ChannelsUsed(); ++c)
    Block(c).CalcDerivatives(x.segment(L.channel_offset[c], L.channel_size[c]), data.channel[c],
                             xdot.segment(L.channel_offset[c], L.channel_size[c]));
}

void HealthMonitor::CalcJacobian(Eigen::Ref<Eigen::MatrixXd> J) const {
  const MonitorStateLayout& L = layout_;
  J.setZero();
  health_filter_.CalcJacobian(J.block(L.health_offset, L.health_offset, L.health_size, L.health_size));
  for (int c = 0; c < p_.ChannelsUsed(); ++c)
    Block(c).CalcJacobian(J.block(L.channel_offset[c], L.channel_offset[c], L.channel_size[c],
                                  L.channel_size[c]));
}

void HealthMonitor::AppendJacobianTriplets(int offset,
                                           std::vector<Eigen::Triplet<double>>& out) const {
  const MonitorStateLayout& L = layout_;
  for (int i = 0; i < L.health_size; ++i)
    for (int j = 0; j < L.health_size; ++j)
      if (health_filter_.a(i, j) != 0.0)
        out.emplace_back(offset + L.health_offset + i, offset + L.health_offset + j,
                         health_filter_.a(i, j));
  for (int c = 0; c < p_.ChannelsUsed(); ++c)
    Block(c).AppendJacobianTriplets(offset + L.channel_offset[c], out);
}

}  // namespace roverhm
