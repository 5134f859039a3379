# The "real" rover of the example log (scripts/make_monitor_example.py runs `roverhm run` on
# it): the Glasgow motor preset, a constant heading-sensor bias of 0.5 deg (below the heading threshold: a nuisance, not the fault), and a 60 % motor
# degradation of the middle-left wheel at t = 12 s, on the straight mission cut to 30 s.
rover:
  preset: glasgow-motor
sensors:
  heading_bias_rad: 0.0087
mission:
  kind: straight
  duration_s: 30
faults:
  - type: motor-degradation
    wheel: middle-left
    magnitude: 0.6
    onset_s: 12
