# The evaluation set (roverhm montecarlo studies/evaluation/evaluation.yaml): held out. No
# default, threshold or fix is chosen on it (docs/evaluation.md); the headline of
# results/montecarlo comes from it. Disjoint from the development set
# (studies/evaluation/development.yaml): another study seed, terrain seeds 1001-1300 (300
# terrains; development uses 1-100), and what development does not have: two more missions (a
# hairpin with turns of +120, -120 and -60 deg, and a closed square loop back to the start),
# three cruise speeds (0.15, 0.25, 0.35 m/s), two terrain roughness levels (fBm RMS 0.4 m and
# 0.7 m), wider soil friction and larger observer model errors. Every fault
# type over its magnitude range (target ranges, and small-* below them). Per mission: 100
# fault-free runs, 100 gyro offsets and 100 motor failures (400 each over the four missions: a
# 99 % target with no miss has a Wilson lower bound of 99.05 % at 400), 50 of each other target
# range, 15 of each small range. --quick runs 2 per group (CI size).
seed: 90417
quick_runs: 2
# The detection targets (issue 21's, judged in summary.md's Targets table on the 95 % bound: a
# "≥ p" target on the Wilson lower bound, a "≤ p" one on the Wilson / Garwood upper bound).
# They hold on the evaluation set; on the development set they show the generalisation gap.
targets:
  - {fault: none, metric: false_alarm, at_most: 0.01}
  - {metric: false_alarms_per_hour, at_most: 0.5}
  - {fault: gyro-offset, metric: within_1s, at_least: 0.99, magnitude_deg_at_least: 5}
  - {fault: gyro-drift, metric: within_5s, at_least: 0.95, magnitude_deg_at_least: 0.5}
  - {fault: motor-failure, metric: within_1s, at_least: 0.99}
  - {fault: motor-failure, metric: wheel_isolated, at_least: 0.97}
  - {fault: motor-degradation, metric: within_5s, at_least: 0.95, magnitude_at_least: 0.3}
  - {fault: motor-degradation, metric: wheel_isolated, at_least: 0.90, magnitude_at_least: 0.3}
  - {fault: friction, metric: within_5s, at_least: 0.90, magnitude_at_least: 1.0}
  - {fault: friction, metric: wheel_isolated, at_least: 0.80, magnitude_at_least: 1.0}
vary:
  terrain.synthetic.seed: {uniform_int: [1001, 1300]}
  terrain.synthetic.fbm_rms_m: {choice: [0.4, 0.7]}
  mission.start.x_m: {uniform: [-2, 2]}
  mission.start.y_m: {uniform: [-2, 2]}
  mission.start.heading_deg: {normal: [0, 8]}
  guidance.cruise_speed_m_s: {choice: [0.15, 0.25, 0.35]}
  rover.peak_friction_coefficient: {uniform: [0.45, 0.75]}
  observer.mismatch.mass_scale: {truncated_normal: [1, 0.03, 0.9, 1.1]}
  observer.mismatch.motor_resistance_scale: {truncated_normal: [1, 0.04, 0.88, 1.12]}
  observer.mismatch.motor_torque_scale: {truncated_normal: [1, 0.03, 0.92, 1.08]}
  observer.mismatch.friction_scale: {truncated_normal: [1, 0.12, 0.6, 1.4]}
groups:
  - {name: none-straight, runs: 100, config: {mission: {kind: straight, duration_s: 120}}}
  - {name: none-serpentine, runs: 100, config: {mission: {kind: serpentine, duration_s: 240}}}
  - {name: none-hairpin, runs: 100, config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}}}
  - {name: none-loop, runs: 100, config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}}}
  - name: gyro-offset-straight
    runs: 100
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: gyro-offset}]}
    vary: &gyro_offset
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [5, 15]}
  - name: gyro-offset-serpentine
    runs: 100
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: gyro-offset}]}
    vary: *gyro_offset
  - name: gyro-offset-hairpin
    runs: 100
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: gyro-offset}]}
    vary: *gyro_offset
  - name: gyro-offset-loop
    runs: 100
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: gyro-offset}]}
    vary: *gyro_offset
  - name: gyro-drift-straight
    runs: 50
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: gyro-drift}]}
    vary: &gyro_drift
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [0.5, 1.0]}
  - name: gyro-drift-serpentine
    runs: 50
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: gyro-drift}]}
    vary: *gyro_drift
  - name: gyro-drift-hairpin
    runs: 50
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: gyro-drift}]}
    vary: *gyro_drift
  - name: gyro-drift-loop
    runs: 50
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: gyro-drift}]}
    vary: *gyro_drift
  - name: motor-failure-straight
    runs: 100
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: motor-failure}]}
    vary: &motor_failure
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: motor-failure-serpentine
    runs: 100
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: motor-failure}]}
    vary: *motor_failure
  - name: motor-failure-hairpin
    runs: 100
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: motor-failure}]}
    vary: *motor_failure
  - name: motor-failure-loop
    runs: 100
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: motor-failure}]}
    vary: *motor_failure
  - name: motor-degradation-straight
    runs: 50
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: motor-degradation}]}
    vary: &motor_degradation
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [0.3, 0.9]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: motor-degradation-serpentine
    runs: 50
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: motor-degradation}]}
    vary: *motor_degradation
  - name: motor-degradation-hairpin
    runs: 50
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: motor-degradation}]}
    vary: *motor_degradation
  - name: motor-degradation-loop
    runs: 50
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: motor-degradation}]}
    vary: *motor_degradation
  - name: friction-straight
    runs: 50
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: friction}]}
    vary: &friction
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [1, 4]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: friction-serpentine
    runs: 50
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: friction}]}
    vary: *friction
  - name: friction-hairpin
    runs: 50
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: friction}]}
    vary: *friction
  - name: friction-loop
    runs: 50
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: friction}]}
    vary: *friction
  - name: small-gyro-offset-straight
    runs: 15
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: gyro-offset}]}
    vary: &small_gyro_offset
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [1, 5]}
  - name: small-gyro-offset-serpentine
    runs: 15
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: gyro-offset}]}
    vary: *small_gyro_offset
  - name: small-gyro-offset-hairpin
    runs: 15
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: gyro-offset}]}
    vary: *small_gyro_offset
  - name: small-gyro-offset-loop
    runs: 15
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: gyro-offset}]}
    vary: *small_gyro_offset
  - name: small-gyro-drift-straight
    runs: 15
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: gyro-drift}]}
    vary: &small_gyro_drift
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [0.1, 0.5]}
  - name: small-gyro-drift-serpentine
    runs: 15
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: gyro-drift}]}
    vary: *small_gyro_drift
  - name: small-gyro-drift-hairpin
    runs: 15
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: gyro-drift}]}
    vary: *small_gyro_drift
  - name: small-gyro-drift-loop
    runs: 15
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: gyro-drift}]}
    vary: *small_gyro_drift
  - name: small-motor-degradation-straight
    runs: 15
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: motor-degradation}]}
    vary: &small_motor_degradation
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [0.1, 0.3]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: small-motor-degradation-serpentine
    runs: 15
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: motor-degradation}]}
    vary: *small_motor_degradation
  - name: small-motor-degradation-hairpin
    runs: 15
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: motor-degradation}]}
    vary: *small_motor_degradation
  - name: small-motor-degradation-loop
    runs: 15
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: motor-degradation}]}
    vary: *small_motor_degradation
  - name: small-friction-straight
    runs: 15
    config: {mission: {kind: straight, duration_s: 120}, faults: [{type: friction}]}
    vary: &small_friction
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [0.25, 1]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: small-friction-serpentine
    runs: 15
    config: {mission: {kind: serpentine, duration_s: 240}, faults: [{type: friction}]}
    vary: *small_friction
  - name: small-friction-hairpin
    runs: 15
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [4, 6.928], [12, 6.928], [16, 0]], duration_s: 260}, faults: [{type: friction}]}
    vary: *small_friction
  - name: small-friction-loop
    runs: 15
    config: {mission: {kind: waypoints, waypoints: [[8, 0], [8, 8], [0, 8], [0, 0]], duration_s: 260}, faults: [{type: friction}]}
    vary: *small_friction
