# The CUSUM ablation of the evaluation (results/detectors/README.md): every group's monitor alarms
# by the two-sided CUSUM (docs/model.md §7.9) instead of the paper's adaptive threshold, with the
# built-in (development-set calibrated) drift and threshold. Applied with --config over
# development.yaml or evaluation.yaml; nothing else changes, so the runs pair one to one with the
# adaptive runs of the same study and seed.
monitor:
  detector: cusum
