#include "core/monitor/health_monitor.h"

#include <cmath>

namespace roverhm {

void HealthMonitorParams::Validate() const {
  vitals.Validate("monitor.vitals");
  health.Validate("monitor.health");
  heading_threshold.Validate("monitor.heading_threshold");
  velocity_threshold.Validate("monitor.velocity_threshold");
  heading_static.Validate("monitor.static_thresholds.heading");
  velocity_static.Validate("monitor.static_thresholds.velocity");
  detection.Validate("monitor.detection");
}

bool HealthMonitorParams::operator==(const HealthMonitorParams& o) const {
  return vitals == o.vitals && health == o.health && heading_threshold == o.heading_threshold &&
         velocity_threshold == o.velocity_threshold && heading_static == o.heading_static &&
         velocity_static == o.velocity_static && initial_state == o.initial_state &&
         detection == o.detection;
}

double MonitorInputs::DistanceToTarget() const { return std::hypot(x_m - target_x_m, y_m - target_y_m); }

HealthMonitor::HealthMonitor(const HealthMonitorParams& p)
    : p_(p),
      health_filter_((p.Validate(), p.health.FilterSpecification())),
      heading_block_(p.heading_threshold),
      velocity_block_(p.velocity_threshold),
      differentiator_(p.vitals) {
  layout_.health_offset = 0;
  layout_.health_size = health_filter_.StateSize();
  layout_.heading_offset = layout_.health_offset + layout_.health_size;
  layout_.heading_size = heading_block_.StateSize();
  layout_.velocity_offset = layout_.heading_offset + layout_.heading_size;
  layout_.velocity_size = velocity_block_.StateSize();
  layout_.size = layout_.velocity_offset + layout_.velocity_size;
}

std::vector<std::string> HealthMonitor::StateNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < layout_.health_size; ++i)
    names.push_back("health_filter.x" + std::to_string(i + 1));
  auto block = [&](const char* name, const ThresholdBlock& b) {
    for (int i = 0; i < b.hpf().StateSize(); ++i)
      names.push_back(std::string(name) + ".hpf.x" + std::to_string(i + 1));
    for (int i = 0; i < b.lpf().StateSize(); ++i)
      names.push_back(std::string(name) + ".lpf.x" + std::to_string(i + 1));
  };
  block("heading_threshold", heading_block_);
  block("velocity_threshold", velocity_block_);
  return names;
}

void HealthMonitor::Reset() {
  differentiator_.Reset();
  held_ = MonitorHeld{};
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
  // What OnSample would see at the first sample: a fresh differentiator (rates 0).
  VitalSignalDifferentiator first(p_.vitals);
  const VitalInputs sig = first.Update(0.0, RawOf(in), in.observer);
  const HealthValue hv = CalcHealth(p_.health, CalcVitals(p_.vitals, sig));
  health_filter_.CalcSteadyState(hv.health_raw, x.segment(L.health_offset, L.health_size));
  const double h_f = health_filter_.Output(x.segment(L.health_offset, L.health_size), hv.health_raw);
  heading_block_.CalcInitialState(in.heading_residual_rad, in.heading_command_rad, h_f,
                                  FilterInit::kSteadyState,
                                  x.segment(L.heading_offset, L.heading_size));
  velocity_block_.CalcInitialState(in.velocity_residual_m_s, in.velocity_command_m_s, h_f,
                                   FilterInit::kSteadyState,
                                   x.segment(L.velocity_offset, L.velocity_size));
}

MonitorSample HealthMonitor::OnSample(long k, double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const MonitorInputs& in) {
  const MonitorStateLayout& L = layout_;
  MonitorSample s;
  s.k = k;
  s.t_s = t;
  s.distance_to_target_m = in.DistanceToTarget();
  s.signals = differentiator_.Update(t, RawOf(in), in.observer);
  s.vitals = CalcVitals(p_.vitals, s.signals);
  const HealthValue hv = CalcHealth(p_.health, s.vitals);
  s.probability = hv.probability;
  s.health_raw = hv.health_raw;
  s.health_filtered = health_filter_.Output(x.segment(L.health_offset, L.health_size), hv.health_raw);

  s.heading.adaptive = heading_block_.OnSample(x.segment(L.heading_offset, L.heading_size),
                                               in.heading_residual_rad, in.heading_command_rad,
                                               s.health_filtered, held_.heading);
  s.heading.static_threshold = p_.heading_static.level;
  s.heading.static_alarm = p_.heading_static.Alarm(in.heading_residual_rad);

  s.velocity.adaptive = velocity_block_.OnSample(x.segment(L.velocity_offset, L.velocity_size),
                                                 in.velocity_residual_m_s, in.velocity_command_m_s,
                                                 s.health_filtered, held_.velocity);
  s.velocity.static_threshold = p_.velocity_static.level;
  s.velocity.static_alarm = p_.velocity_static.Alarm(in.velocity_residual_m_s);

  held_.health_input = hv.health_raw;
  return s;
}

void HealthMonitor::CalcDerivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::VectorXd> xdot) const {
  const MonitorStateLayout& L = layout_;
  health_filter_.CalcDerivatives(x.segment(L.health_offset, L.health_size), held_.health_input,
                                 xdot.segment(L.health_offset, L.health_size));
  heading_block_.CalcDerivatives(x.segment(L.heading_offset, L.heading_size), held_.heading,
                                 xdot.segment(L.heading_offset, L.heading_size));
  velocity_block_.CalcDerivatives(x.segment(L.velocity_offset, L.velocity_size), held_.velocity,
                                  xdot.segment(L.velocity_offset, L.velocity_size));
}

void HealthMonitor::CalcJacobian(Eigen::Ref<Eigen::MatrixXd> J) const {
  const MonitorStateLayout& L = layout_;
  J.setZero();
  health_filter_.CalcJacobian(J.block(L.health_offset, L.health_offset, L.health_size, L.health_size));
  heading_block_.CalcJacobian(
      J.block(L.heading_offset, L.heading_offset, L.heading_size, L.heading_size));
  velocity_block_.CalcJacobian(
      J.block(L.velocity_offset, L.velocity_offset, L.velocity_size, L.velocity_size));
}

void HealthMonitor::AppendJacobianTriplets(int offset,
                                           std::vector<Eigen::Triplet<double>>& out) const {
  const MonitorStateLayout& L = layout_;
  for (int i = 0; i < L.health_size; ++i)
    for (int j = 0; j < L.health_size; ++j)
      if (health_filter_.a(i, j) != 0.0)
        out.emplace_back(offset + L.health_offset + i, offset + L.health_offset + j,
                         health_filter_.a(i, j));
  heading_block_.AppendJacobianTriplets(offset + L.heading_offset, out);
  velocity_block_.AppendJacobianTriplets(offset + L.velocity_offset, out);
}

}  // namespace roverhm
