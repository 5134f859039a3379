# Overlay for the ablation "what if the observer knew the truth" (docs/evaluation.md,
# docs/model.md §2.11): the observer drives on the real rover's terrain (rocks included), with
# the run's true soil, from the true start pose. Use with --config on any study or run, e.g.
#   roverhm montecarlo studies/evaluation/evaluation.yaml --config studies/evaluation/oracle.yaml \
#       --out results/montecarlo/evaluation-oracle
observer:
  knowledge: oracle
