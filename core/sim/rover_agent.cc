#include "core/sim/rover_agent.h"

#include <cmath>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

void RoverAgentConfig::Validate() const {
  if (!(sample_period_s > 0) || !std::isfinite(sample_period_s))
    throw std::invalid_argument("sample_period_s = " + std::to_string(sample_period_s) +
                                " is invalid (allowed: finite > 0)");
  sensors.Validate();
  navigation.Validate();
  guidance.Validate();
  control.Validate();
  for (const FaultSpec& f : faults) f.Validate();
}

double SpeedLoopAuthority_m_s2_per_V(const RoverParameters& p) {
  const MotorParameters& m = p.motor;
  const double r = p.geometry.wheel_radius_m;
  const double m_eff = p.body.mass_kg + kWheelCount * m.wheel_inertia_kgm2 / (r * r);
  return kWheelCount * m.OutputTorqueConstant() / (m.resistance_ohm * r * m_eff);
}

double HeadingLoopAuthority_rad_s2_per_V(const RoverParameters& p) {
  const MotorParameters& m = p.motor;
  const double r = p.geometry.wheel_radius_m;
  const double half_track = 0.5 * p.geometry.TrackWidth();
  const double iz_eff =
      p.body.inertia_zz_kgm2 + kWheelCount * m.wheel_inertia_kgm2 * half_track * half_track / (r * r);
  return kWheelCount * m.OutputTorqueConstant() * half_track / (m.resistance_ohm * r * iz_eff);
}

RoverControllerParams DefaultControllerParams(const RoverParameters& p, const RoverParameters& tuned_for) {
  // Tuning (default rover, 0.25 m/s, T_s = 20 ms), by simulation on flat ground:
  //  * speed: feedforward V_ff = Ke / r turns the reference speed into its back-EMF voltage
  //    (8.5 V per m/s for Ke = 0.55 V s/rad, r = 0.065 m); a PI on the speed error supplies
  //    the I·R drop and slope load: kp = 8 V/(m/s), ki = 16 V/m (closed-loop bandwidth
  //    ~1 Hz, well below the 25 Hz Nyquist limit and far above the mission's dynamics).
  //  * heading: skid steering must overcome lateral friction of the six wheels; kp = 6 V/rad
  //    gives ~3 V of differential for 0.5 rad error, ki = 0.6 V/(rad s) removes the bias of a
  //    dragging wheel, kd = 0.8 V s/rad with a 0.1 s derivative filter damps the yaw mode.
  //  * heading reference prefilter ω_n = 2.9 rad/s, critically damped (Glasgow model).
  // The rover presets keep these gains at their own rover (glasgow-motor: tuned_for is that
  // rover, so its gains are these numbers, as before the scaling existed). Lateral skid
  // friction, which the heading gains also work against, scales with m g mu_lat and is not in
  // b_psi: the scaling keeps the inertial poles, not the friction margin.
  const double speed_scale = SpeedLoopAuthority_m_s2_per_V(tuned_for) / SpeedLoopAuthority_m_s2_per_V(p);
  const double heading_scale = HeadingLoopAuthority_rad_s2_per_V(tuned_for) / HeadingLoopAuthority_rad_s2_per_V(p);
  RoverControllerParams c;
  const double vs = p.motor.supply_voltage_V;
  c.speed.kp = 8.0 * speed_scale;
  c.speed.ki = 16.0 * speed_scale;
  c.speed.kd = 0.0 * speed_scale;
  c.speed.output_min = -vs;
  c.speed.output_max = vs;
  c.speed_feedforward_V_per_m_s =
      p.motor.back_emf_constant_Vs_per_rad / p.geometry.wheel_radius_m;
  c.heading.kp = 6.0 * heading_scale;
  c.heading.ki = 0.6 * heading_scale;
  c.heading.kd = 0.8 * heading_scale;
  c.heading.derivative_filter_s = 0.1;
  c.heading.output_min = -vs;
  c.heading.output_max = vs;
  c.heading_prefilter_wn_rad_s = 2.9;
  c.supply_voltage_V = vs;
  return c;
}

LosGuidanceParams DefaultGuidanceParams(const RoverParameters& p) {
  LosGuidanceParams g;
  g.acceptance_radius_m = 0.5 * p.geometry.length_m;
  return g;
}

RoverAgent::RoverAgent(std::shared_ptr<const RoverModel> model, const MissionSpec& mission,
                       const RoverAgentConfig& config, int offset)
    : model_(std::move(model)),
      config_(config),
      offset_(offset),
      sensors_(config.sensors, config.seed, config.run_index),
      navigation_(config.navigation, model_ ? model_->parameters().geometry.wheel_radius_m : 1.0),
      guidance_(config.guidance, mission.waypoints, mission.start),
      controller_(config.control),
      soil_(model_ ? model_->NominalSoil() : SoilContact{}),
      start_(mission.start),
      start_heading_rad_(mission.start_heading_rad) {
  if (!model_) throw std::invalid_argument("RoverAgent: model is null");
  config_.Validate();
  mission.Validate();
  controller_.Reset(start_heading_rad_);
  navigation_.Reset(start_heading_rad_, 0.0);  // the rover starts at rest
}

void RoverAgent::InitialiseState(Eigen::Ref<Eigen::VectorXd> x_full, RoverWorkspace& ws) const {
  x_full.segment<RoverState::kSize>(offset_) =
      model_->CalcRestingState(start_.x_m, start_.y_m, start_heading_rad_, ws);
}

void RoverAgent::CalcDerivatives(const Eigen::Ref<const Eigen::VectorXd>& x_full,
                                 Eigen::Ref<Eigen::VectorXd> xdot_full, RoverWorkspace& ws) const {
  model_->CalcDerivatives(inputs_, plant_faults_, soil_, x_full.segment<RoverState::kSize>(offset_),
                          xdot_full.segment<RoverState::kSize>(offset_), ws);
}

void RoverAgent::CalcJacobian(const Eigen::Ref<const Eigen::VectorXd>& x_full,
                              Eigen::Ref<Eigen::MatrixXd> J_full, RoverWorkspace& ws) const {
  model_->CalcJacobian(inputs_, plant_faults_, soil_, x_full.segment<RoverState::kSize>(offset_),
                       J_full.block<RoverState::kSize, RoverState::kSize>(offset_, offset_), ws);
}

TrueSignals RoverAgent::CalcTruth(const Eigen::Ref<const Eigen::VectorXd>& x_full, RoverWorkspace& ws,
                                  RoverOutputs* out) const {
  const auto x = x_full.segment<RoverState::kSize>(offset_);
  model_->CalcOutputs(inputs_, plant_faults_, soil_, x, ws, out);
  TrueSignals s;
  const double phi = x[RoverState::kRoll], th = x[RoverState::kPitch];
  s.heading_rad = WrapAngle(x[RoverState::kYaw]);
  // ψ̇ = (q sin φ + r cos φ) / cos θ  (ZYX Euler rate).
  s.yaw_rate_rad_s = (x[RoverState::kQ] * std::sin(phi) + x[RoverState::kR] * std::cos(phi)) /
                     std::cos(th);
  s.forward_accel_m_s2 = out->acceleration_B_m_s2.x();
  s.x_m = x[RoverState::kX];
  s.y_m = x[RoverState::kY];
  s.speed_m_s = x[RoverState::kU];
  for (int w = 0; w < kWheelCount; ++w)
    s.wheel_speed_rad_s[w] = plant_faults_.wheel_locked[w] ? 0.0 : x[RoverState::WheelSpeed(w)];
  for (int w = 0; w < kWheelCount; ++w) s.motor_current_A[w] = x[RoverState::MotorCurrent(w)];
  return s;
}

const AgentSample& RoverAgent::OnSample(long k, double t,
                                        const Eigen::Ref<const Eigen::VectorXd>& x_full,
                                        RoverWorkspace& ws, const RoverInputs* forced,
                                        int follow_target_index) {
  previous_inputs_ = inputs_;
  soil_jump_.setZero();
  sample_.truth = CalcTruth(x_full, ws, &outputs_);
  sample_.contacts_valid = outputs_.all_contacts_valid;
  sample_.measurement = sensors_.Sample(k, t, sample_.truth);
  ApplySensorFaults(config_.faults, t, sample_.measurement);
  const Measurement& m = sample_.measurement;
  sample_.navigation = navigation_.Update(m, config_.sample_period_s);
  sample_.guidance = guidance_.Update(m.x_m, m.y_m, follow_target_index);
  if (forced) {
    inputs_ = *forced;
    sample_.control = ControlOutput{};
    sample_.control.v_left_V = forced->LeftVoltage_V();
    sample_.control.v_right_V = forced->RightVoltage_V();
  } else {
    // Raw navigation keeps the paper-literal loop: derivative on the differenced heading error.
    const NavigationEstimate& nav = sample_.navigation;
    const bool raw = config_.navigation.mode == NavigationMode::kRaw;
    sample_.control = controller_.Update(sample_.guidance, nav.heading_rad, nav.speed_m_s,
                                         config_.sample_period_s,
                                         raw ? nullptr : &nav.yaw_rate_rad_s);
    inputs_ = RoverInputs::Sides(sample_.control.v_left_V, sample_.control.v_right_V);
  }
  return sample_;
}

void RoverAgent::CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump_full) const {
  model_->CalcInputJump(previous_inputs_, inputs_, jump_full.segment<RoverState::kSize>(offset_));
  jump_full.segment<RoverState::kSize>(offset_) += soil_jump_;
}

void RoverAgent::SetSoil(const SoilContact& soil, const Eigen::Ref<const Eigen::VectorXd>& x_full,
                         RoverWorkspace& ws) {
  if (soil == soil_) return;
  // The jump is exact: f is evaluated at the same x and inputs on both soils.
  Eigen::Matrix<double, RoverState::kSize, 1> before, after;
  const auto x = x_full.segment<RoverState::kSize>(offset_);
  model_->CalcDerivatives(inputs_, plant_faults_, soil_, x, before, ws);
  model_->CalcDerivatives(inputs_, plant_faults_, soil, x, after, ws);
  soil_jump_ += after - before;
  soil_ = soil;
}

void RoverAgent::OnFaultOnset(int index, Eigen::Ref<Eigen::VectorXd> x_full) {
  const FaultSpec& f = config_.faults.at(index);
  switch (f.type) {
    case FaultType::kMotorFailure:
      plant_faults_.motor_torque_scale[Index(f.wheel)] = 0.0;
      plant_faults_.wheel_locked[Index(f.wheel)] = true;
      break;
    case FaultType::kMotorDegradation:
      plant_faults_.motor_torque_scale[Index(f.wheel)] *= (1.0 - f.magnitude);
      break;
    case FaultType::kFriction:
      plant_faults_.friction_scale[Index(f.wheel)] *= (1.0 + f.magnitude);
      break;
    default:
      return;  // sensor faults act in OnSample
  }
  model_->ApplyFaultOnset(plant_faults_, x_full.segment<RoverState::kSize>(offset_));
}

}  // namespace roverhm
