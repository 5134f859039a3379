# roverhm tune studies/montecarlo/paper.yaml: CRS2, detector adaptive, alpha 0.05 (Wilson 95% upper bound of the false-alarm rate)
# training: 240 runs, false-alarm rate 0.01667 (upper 0.04206), detection rate 0.3889, mean delay 6.383 s (a miss counts as the 10 s window; detected runs only: 0.6991 s)
# old = --config calibration.yaml
#   heading_threshold.c: 0.2454 -> 0.02923 rad
#   velocity_threshold.c: 0.02409 -> 0.09605 m/s
#   hpf.cutoff_hz: 0.5 -> 3.14 Hz
#   lpf.cutoff_hz: 1 -> 0.7508 Hz
#   kappa: 1 -> 5 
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
    c: 0.029229535418269184
    kappa: 5
    input: residual
    unwrap_angle: true
    hpf:
      order: 1
      cutoff_hz: 3.1397911434762573
      damping: 0.7071067811865476
    lpf:
      order: 1
      cutoff_hz: 0.7508064115548287
      damping: 0.7071067811865476
  velocity_threshold:
    c: 0.09604580780559319
    kappa: 5
    input: residual
    unwrap_angle: false
    hpf:
      order: 1
      cutoff_hz: 3.1397911434762573
      damping: 0.7071067811865476
    lpf:
      order: 1
      cutoff_hz: 0.7508064115548287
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
