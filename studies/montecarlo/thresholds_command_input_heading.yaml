# The heading half of thresholds_command_input.yaml alone (a run config, applied with --config);
# the velocity threshold keeps the defaults. See results/montecarlo/motor_failure_1s/.
#   input: command  th_d = |HPF(commanded heading)|: the paper's text ("the input, U") rather
#                   than its figure (R); the commanded heading jumps at every planned turn, so
#                   the threshold rises there instead of with the residual itself;
#   kappa: 0.3      th_l = 0.3·H·|R|: a residual growing over a second passes once 0.7|R| > c;
#   c: 1°           5σ of the 0.2° heading noise.
monitor:
  heading_threshold: {c: 0.0174533, kappa: 0.3, input: command}
