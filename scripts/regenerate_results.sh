#!/usr/bin/env bash
# Regenerates every committed result under results/ with the code of the current checkout, in
# dependency order, with the commands each results/*/README.md gives. Run it after a change that
# alters the simulations, the reports or the figures, then read each README against the new
# numbers. It needs the Release build (bash scripts/main.sh builds it). On the 2-core
# development machine it takes about three hours (the Monte Carlo step about 100 min of it,
# plus 20-45 for bench --tolerance and ~10-20 for detectability); `--only NAME[,NAME...]` runs a subset: paper, accuracy, calibration,
# tuning, identification, monitor, montecarlo, detectors, detectability, bench.
set -euo pipefail
cd "$(dirname "$0")/.."
R=./build/roverhm
[ -x "$R" ] || { echo "regenerate_results: $R not built (run bash scripts/main.sh first)" >&2; exit 1; }
only="${2:-}"
[ "${1:-}" = "--only" ] || only="paper,accuracy,calibration,tuning,identification,monitor,montecarlo,detectors,detectability,bench"
want() { [[ ",$only," == *",$1,"* ]]; }
step() { echo "== $1 ($(date +%H:%M:%S))"; }

if want paper; then
  step paper
  "$R" reproduce --force --quiet
fi
if want accuracy; then
  step accuracy
  "$R" accuracy --out results/accuracy
fi
if want calibration; then
  step calibration
  # Every channel's detector constants of the default rover on the development set (the
  # built-in defaults: then python3 scripts/calibration_defaults.py and rebuild; docs/model.md 9.1).
  "$R" calibrate studies/evaluation/development.yaml --fit detector --quiet --force \
      --traces out/traces/development --out results/calibration/calibration.yaml --report results/calibration
fi
if want tuning; then
  step tuning
  # --runs 10: the committed size (results/tuning/README.md); 30 per group takes about 3x as long.
  "$R" tune studies/evaluation/development.yaml --runs 10 --config results/calibration/calibration.yaml \
      --max-evals 150 --quiet --force --out results/tuning/tuned.yaml --report results/tuning
fi
if want identification; then
  step identification
  tmp=$(mktemp -d)
  "$R" run studies/calibrate/mismatched_observer.yaml --duration 20 --out "$tmp/log" --quiet
  "$R" identify "$tmp/log/timeseries.csv" studies/calibrate/mismatched_observer.yaml --force \
      --out results/identification/observer.yaml --report results/identification
  "$R" montecarlo studies/calibrate/identification.yaml --out "$tmp/id-before" --quiet
  "$R" montecarlo studies/calibrate/identification.yaml --config results/identification/observer.yaml \
      --out "$tmp/id-after" --quiet
  cp "$tmp/id-before/summary.md" results/identification/false_alarms_before.md
  cp "$tmp/id-after/summary.md" results/identification/false_alarms_after.md
  rm -rf "$tmp"
fi
if want monitor; then
  step monitor
  /usr/bin/env python3 scripts/make_monitor_example.py --roverhm "$R"
  "$R" monitor results/monitor/example_log.csv results/monitor/monitor.yaml --out results/monitor/out --force --quiet
  rm -f results/monitor/out/timeseries.csv
fi
if want montecarlo; then
  step montecarlo
  # The evaluation (docs/evaluation.md): the held-out set is the headline, the development set
  # the generalisation gap beside it, each with the realistic observer and the oracle ablation.
  # The committed sizes (results/montecarlo/README.md): the evaluation at full size (2040 runs,
  # ~75 min on 2 cores), the development set and the oracle ablations at the first N runs of
  # every group (the full development set, 1220 runs, ~25 min: without --runs).
  mc() {  # set runs out [overlay]
    "$R" montecarlo "studies/evaluation/$1.yaml" ${2:+--runs "$2"} --force --quiet --out "results/montecarlo/$3" \
        ${4:+--config "$4"}
  }
  mc evaluation "" evaluation
  mc development 15 development
  mc evaluation 8 evaluation-oracle studies/evaluation/oracle.yaml
  mc development 8 development-oracle studies/evaluation/oracle.yaml
  python3 scripts/evaluation_table.py --out results/montecarlo/evaluation_table.md
  rm -f results/montecarlo/*/study.sqlite*
fi
if want detectors; then
  step detectors
  # The three detectors on the same runs (results/detectors/README.md): the development set at
  # 15 runs per group (~5 min on 2 cores), the evaluation set at 8 (~10 min); then the CUSUM
  # ablation through montecarlo (~5 + 9 min).
  "$R" detectors studies/evaluation/development.yaml --runs 15 --force --quiet --out results/detectors/development
  "$R" detectors studies/evaluation/evaluation.yaml --runs 8 --force --quiet --out results/detectors/evaluation
  python3 scripts/detectors_table.py results/detectors/development results/detectors/evaluation \
      --out results/detectors/pooled.md
  # The CUSUM ablation on the targets' windows, paired run by run with results/montecarlo (the
  # montecarlo step above): the same studies and seeds with studies/evaluation/cusum.yaml.
  "$R" montecarlo studies/evaluation/development.yaml --runs 15 --config studies/evaluation/cusum.yaml \
      --force --quiet --out results/detectors/development-cusum
  "$R" montecarlo studies/evaluation/evaluation.yaml --runs 8 --config studies/evaluation/cusum.yaml \
      --force --quiet --out results/detectors/evaluation-cusum
  rm -f results/detectors/*/study.sqlite*
  python3 scripts/paired_targets.py --pair results/montecarlo/evaluation results/detectors/evaluation-cusum \
      --pair results/montecarlo/development results/detectors/development-cusum --out results/detectors/targets.md
fi
if want detectability; then
  step detectability
  "$R" detectability studies/detectability/default.yaml --threads 2 --force --quiet
  rm -f results/detectability/default/study.sqlite*
fi
if want bench; then
  step bench
  "$R" bench --repeat 5
  "$R" bench --tolerance   # tolerance.csv and its README section, both restart policies (20-45 min)
fi
step done
