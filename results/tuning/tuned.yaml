# roverhm tune studies/montecarlo/paper.yaml: CRS2, detector adaptive, alpha 0.05 (Wilson 95% upper bound of the false-alarm rate)
# training: 360 runs, false-alarm rate 0 (upper 0.01056), detection rate 0.8367, mean delay 3.047 s (a miss counts as the 10 s window; detected runs only: 1.69 s)
# old = --config calibration.yaml
#   heading_threshold.c: 0.02043 -> 0.01657 rad
#   velocity_threshold.c: 0.02761 -> 0.2 m/s
#   hpf.cutoff_hz: 0.5 -> 0.5339 Hz
#   lpf.cutoff_hz: 1 -> 0.139 Hz
#   kappa: 0.3 -> 0 
monitor:
  preset: default
  actuator_residuals: true
  vitals:
    reference: observer
    sigma_accel: 0.016041019718679498
    sigma_heading_rate: 0.07008104095103442
    sigma_voltage_rate: 0.044558639320359174
    k_distance_rate: 6.427095845698621
    x0_distance_rate_m_s: -0.03536729576705701
    gaussian_form: normalised
    voltage_signal: common-mode
    heading_rate_source: differenced-heading
    accel_smoothing_s: 0.2
    distance_rate_smoothing_s: 0.5
    heading_rate_smoothing_s: 0.2
    voltage_rate_smoothing_s: 0.5
  health:
    eta: 0.25
    mode: paper
    filter_natural_frequency_hz: 0.5
    filter_damping: 1
  heading_threshold:
    c: 0.01656706163530741
    kappa: 0
    demand_gain: 0.25
    input: command
    unwrap_angle: true
    hpf:
      order: 1
      cutoff_hz: 0.5338636536844473
      damping: 0.7071067811865476
    lpf:
      order: 1
      cutoff_hz: 0.13897640256633928
      damping: 0.7071067811865476
  velocity_threshold:
    c: 0.2
    kappa: 0
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf:
      order: 1
      cutoff_hz: 0.5338636536844473
      damping: 0.7071067811865476
    lpf:
      order: 1
      cutoff_hz: 0.13897640256633928
      damping: 0.7071067811865476
  wheel_speed_threshold:
    c: 0.3
    kappa: 0.3
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf:
      order: 1
      cutoff_hz: 0.5
      damping: 0.7071067811865476
    lpf:
      order: 1
      cutoff_hz: 1
      damping: 0.7071067811865476
  motor_current_threshold:
    c: 0.1
    kappa: 0.3
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf:
      order: 1
      cutoff_hz: 0.5
      damping: 0.7071067811865476
    lpf:
      order: 1
      cutoff_hz: 1
      damping: 0.7071067811865476
  effort_threshold:
    c: 0.4
    kappa: 0.3
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf:
      order: 1
      cutoff_hz: 0.5
      damping: 0.7071067811865476
    lpf:
      order: 1
      cutoff_hz: 1
      damping: 0.7071067811865476
  static_thresholds:
    heading_rad: 0.08726646259971647
    velocity_m_s: 0.05
    wheel_speed_rad_s: 0.5
    motor_current_A: 0.15
    effort_V: 0.8
  initial_state: steady-state
  detection:
    window_s: 10
    recovery_epsilon: 0.05
    prefault_window_s: 2
    recovery_hold_s: 1
  isolation:
    window_s: 1
    locked_fraction: 0.5
    step_fraction: 0.5
