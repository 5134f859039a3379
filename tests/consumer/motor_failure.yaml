# A short straight mission with a motor failure on the middle-right wheel at 4 s (the input of
# run_results in check.sh: the wheel-speed and motor-current residuals alarm at the onset and
# isolation names the wheel).
mission: {kind: straight, duration_s: 10}
faults:
  - {type: motor-failure, onset_s: 4, wheel: middle-right}
