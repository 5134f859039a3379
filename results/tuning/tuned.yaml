# roverhm tune studies/evaluation/development.yaml: CRS2, detector adaptive, alpha 0.05 (Wilson 95% upper bound of the false-alarm rate)
# training: 200 runs, false-alarm rate 0.01 (upper 0.03572), detection rate 0.7389, mean delay 3.383 s (a run not detected counts as the 10 s window; detected runs only: 1.044 s)
# old = --config calibration.yaml
#   heading_threshold.c: 0.0253 -> 0.01353 rad
#   velocity_threshold.c: 0.05293 -> 0.1281 m/s
#   hpf.cutoff_hz: 0.5 -> 0.5036 Hz
#   lpf.cutoff_hz: 1 -> 0.7359 Hz
#   kappa: 0.2 -> 0 
# roverhm 0.1.0, commit a78bcc3, `roverhm tune`; layers: preset default; rover.preset default; study studies/evaluation/development.yaml; overlay results/calibration/calibration.yaml; flags --runs 10 --config results/calibration/calibration.yaml --max-evals 150 --quiet --force --out /work/runs/tuning/tuned.yaml --report /work/runs/tuning
monitor:
  detector: adaptive
  actuator_residuals: true
  terrain:
    patch_spacing_m: 1
  vitals:
    reference: observer
    sigma_accel: 0.0721
    sigma_heading_rate: 0.1955
    sigma_voltage_rate: 0.952
    k_distance_rate: 77
    x0_distance_rate_m_s: 0.06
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
    c: 0.013528758478098792
    kappa: 0
    demand_gain: 0.25
    input: command
    unwrap_angle: true
    hpf: {order: 1, cutoff_hz: 0.5036402960659695, damping: 0.7071067811865476}
    lpf: {order: 1, cutoff_hz: 0.7359228047781059, damping: 0.7071067811865476}
    terrain_slope_gain: 5.548143263846957
    terrain_roughness_gain_per_m: 45.504271151663964
    cusum:
      drift: 0.5
      threshold: 24.179750252800552
  velocity_threshold:
    c: 0.12808907626222762
    kappa: 0
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf: {order: 1, cutoff_hz: 0.5036402960659695, damping: 0.7071067811865476}
    lpf: {order: 1, cutoff_hz: 0.7359228047781059, damping: 0.7071067811865476}
    terrain_slope_gain: 22.19257305538783
    terrain_roughness_gain_per_m: 22.752135575831982
    cusum:
      drift: 0.1
      threshold: 30.478273597860074
  wheel_speed_threshold:
    c: 0.11187914016514885
    kappa: 0
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf: {order: 1, cutoff_hz: 0.5, damping: 0.7071067811865476}
    lpf: {order: 1, cutoff_hz: 1, damping: 0.7071067811865476}
    terrain_slope_gain: 22.19257305538783
    terrain_roughness_gain_per_m: 22.752135575831982
    cusum:
      drift: 0.1
      threshold: 52.994715492441685
  motor_current_threshold:
    c: 0.06901309522853838
    kappa: 0
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf: {order: 1, cutoff_hz: 0.5, damping: 0.7071067811865476}
    lpf: {order: 1, cutoff_hz: 1, damping: 0.7071067811865476}
    terrain_slope_gain: 0
    terrain_roughness_gain_per_m: 45.504271151663964
    cusum:
      drift: 0.1
      threshold: 34.06103755059729
  effort_threshold:
    c: 0.2529194531739972
    kappa: 0
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf: {order: 1, cutoff_hz: 0.5, damping: 0.7071067811865476}
    lpf: {order: 1, cutoff_hz: 0.5, damping: 0.7071067811865476}
    terrain_slope_gain: 0
    terrain_roughness_gain_per_m: 91.00854230332793
    cusum:
      drift: 0.5
      threshold: 28.20442783906182
  static_thresholds:
    heading_rad: 0.2709962273733383
    velocity_m_s: 0.18232592556956215
    wheel_speed_rad_s: 1.1865532600673006
    motor_current_A: 0.2912133258347217
    effort_V: 1.7777343639853271
  initial_state: steady-state
