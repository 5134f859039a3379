# Threshold settings that trade the defaults (docs/model.md §7.3) for motor-failure
# sensitivity (a run config, applied with --config). Not the default: see
# results/montecarlo/motor_failure_1s/.
#   input: command  th_d = |HPF(commanded heading / speed)|, the paper's text ("the input, U")
#                   rather than its figure (R), so th_d no longer grows with the residual itself;
#   kappa: 0.3      th_l = 0.3·H·|R| instead of H·|R|: a residual growing over a second passes
#                   once 0.7|R| > c instead of (1 − H)|R| > c;
#   c               1° (5σ of the 0.2° heading noise) and 0.025 m/s (5σ of the speed noise).
monitor:
  heading_threshold: {c: 0.0174533, kappa: 0.3, input: command}
  velocity_threshold: {c: 0.025, kappa: 0.3, input: command}
