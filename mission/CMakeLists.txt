# One mission, end to end: the run configuration (YAML schema, validation, resolved form) and
# RunMission (terrain, rover, observer, monitor, CVODE through the hybrid driver, scoring).
# It sits between the integrators it drives and the calibration that fits to its runs.
roverhm_layer(roverhm_mission mission)
target_link_libraries(roverhm_mission PUBLIC roverhm_integrators)
