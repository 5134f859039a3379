# The paper's literal monitor and loop, as an overlay (`--config studies/montecarlo/paper_preset.yaml`,
# or a CONFIG of `roverhm run`): the threshold HPF fed the residual with κ = 1 (the paper's
# Fig. 3), the raw vitals with σ = 0.4, no actuator residuals, controllers on the raw sensor
# samples (navigation.mode raw), an observer that collects its waypoints on its own position
# only (observer.follow_waypoints false) and, like the paper's, is an idealised copy of the rover
# that knows its terrain, soil and start pose (observer.knowledge oracle). The preset resets
# those sections before any key below it; scoring (e.g. a study's 1 s detection window) is not
# part of it.
preset: paper
