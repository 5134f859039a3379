# roverhm calibrate studies/evaluation/development.yaml --fit detector: 1220 runs (400 fault-free, 820 faulty)
# Targets: 95% of nominal samples with each Gaussian vital <= 0.1; detector: 0.02 false alarms per hour of nominal driving (fitted: detector).
# old = built-in defaults
#   heading_threshold.c: 0.01745 -> 0.0253 rad  95% [0.02182, 0.02928] (bootstrap, 200 replicates)  written
#   heading_threshold.kappa: 0.3 -> 0.2 1  95% – (none)  written
#   heading_threshold.hpf.cutoff_hz: 0.5 -> 0.5 Hz  95% – (none)  written
#   heading_threshold.lpf.cutoff_hz: 1 -> 1 Hz  95% – (none)  written
#   heading_threshold.terrain_slope_gain: 0 -> 5.548 1  95% – (none)  written
#   heading_threshold.terrain_roughness_gain_per_m: 0 -> 45.5 1/m  95% – (none)  written
#   heading_threshold.cusum.drift: 0.5 -> 0.5 1  95% – (none)  written
#   heading_threshold.cusum.threshold: 5 -> 24.18 1  95% [12.44, 34.69] (bootstrap, 200 replicates)  written
#   static_thresholds.heading_rad: 0.08727 -> 0.271 rad  95% [0.1986, 0.3394] (bootstrap, 200 replicates)  written
#   velocity_threshold.c: 0.025 -> 0.05293 m/s  95% [0.0424, 0.06599] (bootstrap, 200 replicates)  written
#   velocity_threshold.kappa: 0.3 -> 0 1  95% – (none)  written
#   velocity_threshold.hpf.cutoff_hz: 0.5 -> 0.5 Hz  95% – (none)  written
#   velocity_threshold.lpf.cutoff_hz: 1 -> 0.5 Hz  95% – (none)  written
#   velocity_threshold.terrain_slope_gain: 0 -> 22.19 1  95% – (none)  written
#   velocity_threshold.terrain_roughness_gain_per_m: 0 -> 22.75 1/m  95% – (none)  written
#   velocity_threshold.cusum.drift: 0.5 -> 0.1 1  95% – (none)  written
#   velocity_threshold.cusum.threshold: 5 -> 30.48 1  95% [22.58, 37.64] (bootstrap, 200 replicates)  written
#   static_thresholds.velocity_m_s: 0.05 -> 0.1823 m/s  95% [0.1259, 0.2385] (bootstrap, 200 replicates)  written
#   wheel_speed_threshold.c: 0.3 -> 0.1119 rad/s  95% [0.07735, 0.1507] (bootstrap, 200 replicates)  written
#   wheel_speed_threshold.kappa: 0.3 -> 0 1  95% – (none)  written
#   wheel_speed_threshold.hpf.cutoff_hz: 0.5 -> 0.5 Hz  95% – (none)  written
#   wheel_speed_threshold.lpf.cutoff_hz: 1 -> 1 Hz  95% – (none)  written
#   wheel_speed_threshold.terrain_slope_gain: 0 -> 22.19 1  95% – (none)  written
#   wheel_speed_threshold.terrain_roughness_gain_per_m: 0 -> 22.75 1/m  95% – (none)  written
#   wheel_speed_threshold.cusum.drift: 0.5 -> 0.1 1  95% – (none)  written
#   wheel_speed_threshold.cusum.threshold: 5 -> 52.99 1  95% [35.57, 76.27] (bootstrap, 200 replicates)  written
#   static_thresholds.wheel_speed_rad_s: 0.5 -> 1.187 rad/s  95% [0.9217, 1.638] (bootstrap, 200 replicates)  written
#   motor_current_threshold.c: 0.1 -> 0.06901 A  95% [0.05303, 0.09861] (bootstrap, 200 replicates)  written
#   motor_current_threshold.kappa: 0.3 -> 0 1  95% – (none)  written
#   motor_current_threshold.hpf.cutoff_hz: 0.5 -> 0.5 Hz  95% – (none)  written
#   motor_current_threshold.lpf.cutoff_hz: 1 -> 1 Hz  95% – (none)  written
#   motor_current_threshold.terrain_slope_gain: 0 -> 0 1  95% – (none)  written
#   motor_current_threshold.terrain_roughness_gain_per_m: 0 -> 45.5 1/m  95% – (none)  written
#   motor_current_threshold.cusum.drift: 0.5 -> 0.1 1  95% – (none)  written
#   motor_current_threshold.cusum.threshold: 5 -> 34.06 1  95% [24.13, 41.11] (bootstrap, 200 replicates)  written
#   static_thresholds.motor_current_A: 0.15 -> 0.2912 A  95% [0.2291, 0.3741] (bootstrap, 200 replicates)  written
#   effort_threshold.c: 0.4 -> 0.2529 V  95% [0.1956, 0.3343] (bootstrap, 200 replicates)  written
#   effort_threshold.kappa: 0.3 -> 0 1  95% – (none)  written
#   effort_threshold.hpf.cutoff_hz: 0.5 -> 0.5 Hz  95% – (none)  written
#   effort_threshold.lpf.cutoff_hz: 1 -> 0.5 Hz  95% – (none)  written
#   effort_threshold.terrain_slope_gain: 0 -> 0 1  95% – (none)  written
#   effort_threshold.terrain_roughness_gain_per_m: 0 -> 91.01 1/m  95% – (none)  written
#   effort_threshold.cusum.drift: 0.5 -> 0.5 1  95% – (none)  written
#   effort_threshold.cusum.threshold: 5 -> 28.2 1  95% [17.33, 39.85] (bootstrap, 200 replicates)  written
#   static_thresholds.effort_V: 0.8 -> 1.778 V  95% [1.293, 2.269] (bootstrap, 200 replicates)  written
# Use: roverhm run FILE | roverhm reproduce FILE | roverhm montecarlo STUDY --config FILE
# roverhm 0.1.0, commit 54c822f, `roverhm calibrate`; layers: preset default; rover.preset default; study studies/evaluation/development.yaml; flags --fit detector --force --traces /work/runs/traces/development --out /work/runs/cal/calibration.yaml --report /work/runs/cal/report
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
    c: 0.025299941240311943
    kappa: 0.2
    demand_gain: 0.25
    input: command
    unwrap_angle: true
    hpf: {order: 1, cutoff_hz: 0.5, damping: 0.7071067811865476}
    lpf: {order: 1, cutoff_hz: 1, damping: 0.7071067811865476}
    terrain_slope_gain: 5.548143263846957
    terrain_roughness_gain_per_m: 45.504271151663964
    cusum:
      drift: 0.5
      threshold: 24.179750252800552
  velocity_threshold:
    c: 0.05293495125091684
    kappa: 0
    demand_gain: 1
    input: command
    unwrap_angle: false
    hpf: {order: 1, cutoff_hz: 0.5, damping: 0.7071067811865476}
    lpf: {order: 1, cutoff_hz: 0.5, damping: 0.7071067811865476}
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
