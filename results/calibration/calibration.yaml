# roverhm calibrate studies/montecarlo/paper.yaml: 240 runs (60 fault-free, 180 faulty)
# Targets: 95% of nominal samples with each Gaussian vital <= 0.1; nominal |R| <= threshold / (1 + 0.1) on 100% of samples.
# old = built-in defaults
#   vitals.sigma_accel: 0.4 -> 0.0277 m/s^2  95% [0.02748, 0.02791] (bootstrap, 200 replicates)  written
#   vitals.sigma_heading_rate: 0.4 -> 0.04234 rad/s  95% [0.03796, 0.04629] (bootstrap, 200 replicates)  written
#   vitals.sigma_voltage_rate: 0.4 -> 0.4046 V/s  95% [0.4013, 0.4083] (bootstrap, 200 replicates)  written
#   vitals.k_distance_rate: 20 -> 7.55 s/m  95% [7.307, 7.794] (covariance)  written
#   vitals.x0_distance_rate_m_s: 0.1 -> -0.2253 m/s  95% [-0.2272, -0.2233] (covariance)  written
#   heading_threshold.c: 0.03491 -> 0.2454 rad  95% [0.1024, 0.2454] (bootstrap, 200 replicates)  written
#   velocity_threshold.c: 0.02 -> 0.02409 m/s  95% [0.02333, 0.02409] (bootstrap, 200 replicates)  written
# Use: roverhm run FILE | roverhm reproduce FILE | roverhm montecarlo STUDY --config FILE
monitor:
  vitals:
    sigma_accel: 0.027695738075260695
    sigma_heading_rate: 0.042343513250524725
    sigma_voltage_rate: 0.40455469630910645
    k_distance_rate: 7.550486108565049
    x0_distance_rate_m_s: -0.22527248565001556
    gaussian_form: normalised
    voltage_signal: common-mode
    heading_rate_source: gyro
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
    c: 0.24535347443227748
    kappa: 1
    input: residual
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
    c: 0.02408941317511104
    kappa: 1
    input: residual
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
  initial_state: steady-state
  detection:
    window_s: 10
    recovery_epsilon: 0.05
    prefault_window_s: 2
    recovery_hold_s: 1
