# The paper's setting with randomness (roverhm montecarlo studies/montecarlo/paper.yaml).
# Both missions of the paper (straight, serpentine) on the embedded synthetic terrain: 250
# fault-free runs per mission (the false-alarm rate needs them: 1 % of 500 runs has a Wilson
# upper bound of 2.3 %), and 125 runs per mission and fault — gyro offset (the paper's test B,
# any magnitude and onset), gyro drift, motor failure (test C, any wheel and onset), partial
# motor degradation and extra wheel friction. Every run differs in its sensor-noise
# realisation, terrain, start pose, soil friction and observer model error. --quick runs 3 per
# group (CI size).
seed: 2024
quick_runs: 3
# The detection targets (judged in summary.md's Targets table on the Wilson / Garwood bound:
# a "≥ p" target needs the lower end of the 95 % interval ≥ p, a "≤ p" one the upper end ≤ p).
targets:
  - {fault: none, metric: false_alarm, at_most: 0.01}
  - {metric: false_alarms_per_hour, at_most: 0.5}
  - {fault: gyro-offset, metric: within_1s, at_least: 0.99}
  - {fault: motor-failure, metric: within_1s, at_least: 0.99}
  - {fault: motor-failure, metric: wheel_isolated, at_least: 0.95}
  - {fault: motor-degradation, metric: within_5s, at_least: 0.90}
  - {fault: motor-degradation, metric: side_isolated, at_least: 0.80}
vary:
  terrain.synthetic.seed: {uniform_int: [1, 20]}
  mission.start.x_m: {uniform: [-2, 2]}
  mission.start.y_m: {uniform: [-2, 2]}
  mission.start.heading_deg: {normal: [0, 5]}
  rover.peak_friction_coefficient: {uniform: [0.5, 0.7]}
  observer.mismatch.mass_scale: {truncated_normal: [1, 0.02, 0.95, 1.05]}
  observer.mismatch.motor_resistance_scale: {truncated_normal: [1, 0.03, 0.9, 1.1]}
  observer.mismatch.motor_torque_scale: {truncated_normal: [1, 0.02, 0.95, 1.05]}
  observer.mismatch.friction_scale: {truncated_normal: [1, 0.1, 0.7, 1.3]}
groups:
  - {name: none-straight, runs: 250, config: {mission: {kind: straight}}}
  - {name: none-serpentine, runs: 250, config: {mission: {kind: serpentine}}}
  - name: gyro-offset-straight
    runs: 125
    config: {mission: {kind: straight}, faults: [{type: gyro-offset}]}
    vary: &gyro
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [5, 15]}
  - name: gyro-offset-serpentine
    runs: 125
    config: {mission: {kind: serpentine}, faults: [{type: gyro-offset}]}
    vary: *gyro
  - name: motor-failure-straight
    runs: 125
    config: {mission: {kind: straight}, faults: [{type: motor-failure}]}
    vary: &motor
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: motor-failure-serpentine
    runs: 125
    config: {mission: {kind: serpentine}, faults: [{type: motor-failure}]}
    vary: *motor
  - name: motor-degradation-straight
    runs: 125
    config: {mission: {kind: straight}, faults: [{type: motor-degradation}]}
    vary: &degradation
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [0.5, 0.9]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: motor-degradation-serpentine
    runs: 125
    config: {mission: {kind: serpentine}, faults: [{type: motor-degradation}]}
    vary: *degradation
  - name: gyro-drift-straight
    runs: 125
    config: {mission: {kind: straight}, faults: [{type: gyro-drift}]}
    vary: &drift
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude_deg: {uniform: [0.2, 1.0]}
  - name: gyro-drift-serpentine
    runs: 125
    config: {mission: {kind: serpentine}, faults: [{type: gyro-drift}]}
    vary: *drift
  - name: friction-straight
    runs: 125
    config: {mission: {kind: straight}, faults: [{type: friction}]}
    vary: &friction
      faults[0].onset_s: {uniform: [5, 25]}
      faults[0].magnitude: {uniform: [1, 4]}
      faults[0].wheel: {choice: [front-left, middle-left, rear-left, front-right, middle-right, rear-right]}
  - name: friction-serpentine
    runs: 125
    config: {mission: {kind: serpentine}, faults: [{type: friction}]}
    vary: *friction
