# roverhm calibrate studies/montecarlo/paper.yaml: 360 runs (60 fault-free, 300 faulty)
# Targets: 95% of nominal samples with each Gaussian vital <= 0.1; nominal |R| <= threshold / (1 + 0.1) on 100% of samples.
# old = built-in defaults
#   vitals.sigma_accel: 0.0721 -> 0.01604 m/s^2  95% [0.01595, 0.01613] (bootstrap, 200 replicates)  written
#   vitals.sigma_heading_rate: 0.1955 -> 0.07008 rad/s  95% [0.06993, 0.07023] (bootstrap, 200 replicates)  written
#   vitals.sigma_voltage_rate: 0.952 -> 0.04456 V/s  95% [0.04419, 0.04491] (bootstrap, 200 replicates)  written
#   vitals.k_distance_rate: 77 -> 6.427 s/m  95% [6.141, 6.713] (covariance)  written
#   vitals.x0_distance_rate_m_s: 0.06 -> -0.03537 m/s  95% [-0.03797, -0.03276] (covariance)  written
#   heading_threshold.c: 0.01745 -> 0.02043 rad  95% [0.01808, 0.02043] (bootstrap, 200 replicates)  written
#   velocity_threshold.c: 0.025 -> 0.02761 m/s  95% [0.0241, 0.02761] (bootstrap, 200 replicates)  written
# Use: roverhm run FILE | roverhm reproduce FILE | roverhm montecarlo STUDY --config FILE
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
    c: 0.020428178869978175
    kappa: 0.3
    demand_gain: 0.25
    input: command
    unwrap_angle: true
    hpf:
      order: 1
      cutoff_hz: 0.5
      damping: 0.7071067811865476
    lpf:
      order: 1
      cutoff_hz: 1
      damping: 0.7071067811865476
  velocity_threshold:
    c: 0.0276096959515654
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
