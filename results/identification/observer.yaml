# roverhm identify /tmp/tmp.kXXIQXIPAD/log/timeseries.csv studies/calibrate/mismatched_observer.yaml
#   mass_scale x 1.242  95% [1.205, 1.281]
#   motor_resistance_scale x 0.8035  95% [0.7797, 0.828]
#   motor_torque_scale x 0.9986  95% [0.9917, 1.006]
#   friction_scale x 1.008  95% [0.9299, 1.092]
# ceres CONVERGENCE in 5 iterations, cost 1277.29 -> 994.951
# identified
observer:
  mismatch:
    mass_scale: 0.99398313814985451
    motor_resistance_scale: 1.0043381412141934
    motor_torque_scale: 0.99859481588313848
    friction_scale: 1.0077622142616947
