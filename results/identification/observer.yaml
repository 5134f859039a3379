# roverhm identify /tmp/tmp.1vVvz4GVh8/log/timeseries.csv studies/calibrate/mismatched_observer.yaml
#   mass_scale x 1.243  95% [1.205, 1.283]
#   motor_resistance_scale x 0.8052  95% [0.781, 0.8301]
#   motor_torque_scale x 1.001  95% [0.9944, 1.007]
#   friction_scale x 0.9856  95% [0.9179, 1.058]
# ceres CONVERGENCE in 3 iterations, cost 1281.16 -> 994.423
# identified
observer:
  mismatch:
    mass_scale: 0.99456545148765607
    motor_resistance_scale: 1.0064565879944105
    motor_torque_scale: 1.0005116136319969
    friction_scale: 0.98560807856250177
