# The development set (roverhm montecarlo studies/evaluation/development.yaml): the only study
# that calibrate, tune, probes and the choice of any default may use (docs/evaluation.md). The
# paper's two missions at the paper's speed on one terrain roughness, terrain seeds 1-100, and
# every fault type over its magnitude range: groups named after a fault are the range a
# detection target is stated for (gyro offset >= 5 deg, drift >= 0.5 deg/s, degradation
# >= 30 %, friction >= +100 %), groups named small-* the range below it. 200 fault-free runs
# and 100 runs of gyro offset and of motor failure per mission (a 99 % target with no miss
# needs >= 381 runs on its Wilson lower bound); 50 per mission of the other target ranges, 15 of
# each small range. The held-out set is studies/evaluation/evaluation.yaml: other seed, other
# terrain seeds, missions, speeds and roughness. --quick runs 2 per group (CI size).
seed: 7301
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
  terrain.synthetic.seed: {uniform_int: [1, 100]}
  mission.start.x_m: {uniform: [-2, 2]}
  mission.start.y_m: {uniform: [-2, 2]}
  mission.start.heading_deg: {normal: [0, 5]}
  rover.peak_friction_coefficient: {uniform: [0.5, 0.7]}
  observer.mismatch.mass_scale: {truncated_normal: [1, 0.02, 0.95, 1.05]}
  observer.mismatch.motor_resistance_scale: {truncated_normal: [1, 0.03, 0.9, 1.1]}
  observer.mismatch.motor_torque_scale: {truncated_normal: [1, 0.02, 0.95, 1.05]}
  observer.mismatch.friction_scale: {truncated_normal: [1, 0.1, 0.7, 1.3]}
groups:
  - {name: none-straight, runs: 200, config: {mission: {kind: straight}}}
  - {name: none-serpentine, runs: 200, config: {mission: {kind: serpentine}}}
  - name: gyro-offset-straight
    runs: 100
    config: {mission: {kind: straight}, faults: [{type: gyro-offset}]}
    vary: &gyro_offset
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [5, 15]}
  - name: gyro-offset-serpentine
    runs: 100
    config: {mission: {kind: serpentine}, faults: [{type: gyro-offset}]}
    vary: *gyro_offset
  - name: gyro-drift-straight
    runs: 50
    config: {mission: {kind: straight}, faults: [{type: gyro-drift}]}
    vary: &gyro_drift
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [0.5, 1.0]}
  - name: gyro-drift-serpentine
    runs: 50
    config: {mission: {kind: serpentine}, faults: [{type: gyro-drift}]}
    vary: *gyro_drift
  - name: motor-failure-straight
    runs: 100
    config: {mission: {kind: straight}, faults: [{type: motor-failure}]}
    vary: &motor_failure
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: motor-failure-serpentine
    runs: 100
    config: {mission: {kind: serpentine}, faults: [{type: motor-failure}]}
    vary: *motor_failure
  - name: motor-degradation-straight
    runs: 50
    config: {mission: {kind: straight}, faults: [{type: motor-degradation}]}
    vary: &motor_degradation
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [0.3, 0.9]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: motor-degradation-serpentine
    runs: 50
    config: {mission: {kind: serpentine}, faults: [{type: motor-degradation}]}
    vary: *motor_degradation
  - name: friction-straight
    runs: 50
    config: {mission: {kind: straight}, faults: [{type: friction}]}
    vary: &friction
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [1, 4]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: friction-serpentine
    runs: 50
    config: {mission: {kind: serpentine}, faults: [{type: friction}]}
    vary: *friction
  - name: small-gyro-offset-straight
    runs: 15
    config: {mission: {kind: straight}, faults: [{type: gyro-offset}]}
    vary: &small_gyro_offset
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [1, 5]}
  - name: small-gyro-offset-serpentine
    runs: 15
    config: {mission: {kind: serpentine}, faults: [{type: gyro-offset}]}
    vary: *small_gyro_offset
  - name: small-gyro-drift-straight
    runs: 15
    config: {mission: {kind: straight}, faults: [{type: gyro-drift}]}
    vary: &small_gyro_drift
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [0.1, 0.5]}
  - name: small-gyro-drift-serpentine
    runs: 15
    config: {mission: {kind: serpentine}, faults: [{type: gyro-drift}]}
    vary: *small_gyro_drift
  - name: small-motor-degradation-straight
    runs: 15
    config: {mission: {kind: straight}, faults: [{type: motor-degradation}]}
    vary: &small_motor_degradation
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [0.1, 0.3]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: small-motor-degradation-serpentine
    runs: 15
    config: {mission: {kind: serpentine}, faults: [{type: motor-degradation}]}
    vary: *small_motor_degradation
  - name: small-friction-straight
    runs: 15
    config: {mission: {kind: straight}, faults: [{type: friction}]}
    vary: &small_friction
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [0.25, 1]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: small-friction-serpentine
    runs: 15
    config: {mission: {kind: serpentine}, faults: [{type: friction}]}
    vary: *small_friction
