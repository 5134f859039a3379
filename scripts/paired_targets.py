#!/usr/bin/env python3
"""Two Monte Carlo outputs of the same study and seed, compared run by run on the targets'
windows: results/detectors (the adaptive threshold of results/montecarlo against the CUSUM
ablation, studies/evaluation/cusum.yaml).

Reads DIR/runs.csv of a baseline and of an ablation output (`roverhm montecarlo ... --out DIR`),
pairs their runs by (group, run_index) — the ablation may have fewer runs per group (--runs N
takes the first N of every group) — keeps the pairs that ran to the end in both (statuses
completed and time-limit, as the report does) and checks that each pair drew the same fault.
For each target metric over the target-range groups (a group "<fault>-<mission>"; the small-*
groups are not targets) it writes the rate with its Wilson 95 % interval for both, by the one
scoring rule: a run with a pre-onset alarm is a false alarm and neither detected nor isolated
(docs/model.md §8.1), detected within W = first alarm at most W after the onset, isolated = the
final decision names the fault (and its wheel, for wheel faults)."""
import argparse
import csv
import os
import sys

from report_text import wilson, write_text

RAN_TO_END = ("completed", "time-limit")


def load(path):
    try:
        with open(os.path.join(path, "runs.csv")) as f:
            return {(r["grp"], r["run_index"]): r for r in csv.DictReader(f)}
    except OSError as e:
        sys.exit(f"paired_targets: {e}")


def false_alarm(r):
    return r["any_adaptive_false_alarm"] == "1"  # the monitor's detector's alarm (any residual)


def within(r, w):
    d = r["any_adaptive_delay_s"]
    return not false_alarm(r) and d not in ("", "nan") and float(d) <= w


def isolated(r, wheel):
    if false_alarm(r) or r["isolated_fault"] != r["fault_type"]:
        return False
    return not wheel or r["isolated_wheel"] == r["fault_wheel"]


def target_group(prefix):
    return lambda r: r["grp"].startswith(prefix + "-")


METRICS = [
    ("fault-free: false alarm per run (≤ 1 %)", lambda r: r["fault_type"] == "none", false_alarm),
    ("gyro offset ≥ 5°: within 1 s (≥ 99 %)", target_group("gyro-offset"), lambda r: within(r, 1)),
    ("gyro offset ≥ 5°: class isolated", target_group("gyro-offset"), lambda r: isolated(r, False)),
    ("gyro drift ≥ 0.5°/s: within 5 s (≥ 95 %)", target_group("gyro-drift"), lambda r: within(r, 5)),
    ("motor failure: within 1 s (≥ 99 %)", target_group("motor-failure"), lambda r: within(r, 1)),
    ("motor failure: wheel isolated (≥ 97 %)", target_group("motor-failure"), lambda r: isolated(r, True)),
    ("motor degradation ≥ 30 %: within 5 s (≥ 95 %)", target_group("motor-degradation"), lambda r: within(r, 5)),
    ("motor degradation ≥ 30 %: wheel isolated (≥ 90 %)", target_group("motor-degradation"), lambda r: isolated(r, True)),
    ("friction ≥ +100 %: within 5 s (≥ 90 %)", target_group("friction"), lambda r: within(r, 5)),
    ("friction ≥ +100 %: wheel isolated (≥ 80 %)", target_group("friction"), lambda r: isolated(r, True)),
]


def compare(base_dir, ablation_dir, base_label, ablation_label):
    base, abl = load(base_dir), load(ablation_dir)
    pairs = [(base[k], r) for k, r in abl.items() if k in base]
    if len(pairs) < len(abl):
        sys.exit(f"paired_targets: {len(abl) - len(pairs)} runs of {ablation_dir} have no partner in {base_dir}")
    for b, a in pairs:
        if (b["fault_type"], b["fault_onset_s"], b["fault_magnitude"], b["fault_wheel"]) != (
                a["fault_type"], a["fault_onset_s"], a["fault_magnitude"], a["fault_wheel"]):
            sys.exit(f"paired_targets: run {a['grp']} #{a['run_index']} drew another fault in the two outputs")
    kept = [(b, a) for b, a in pairs if b["status"] in RAN_TO_END and a["status"] in RAN_TO_END]
    out = [f"### {ablation_dir} ({ablation_label}) against {base_dir} ({base_label})\n",
           f"{len(pairs)} paired runs ({base_dir} and {ablation_dir}), the same fault drawn in each pair; "
           f"{len(pairs) - len(kept)} pairs left out (a run left the terrain).\n",
           f"| target metric (target-range groups) | {base_label} | {ablation_label} |", "|---|---|---|"]
    for name, select, met in METRICS:
        cells = []
        for i in (0, 1):
            runs = [p[i] for p in kept if select(p[i])]
            n, k = len(runs), sum(1 for r in runs if met(r))
            lo, hi = wilson(k, n)
            cells.append(f"{100 * k / n:.1f} % ({k}/{n}) [{100 * lo:.1f}, {100 * hi:.1f}]" if n else "–")
        out.append(f"| {name} | {cells[0]} | {cells[1]} |")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pair", nargs=2, action="append", metavar=("BASELINE", "ABLATION"), required=True,
                    help="two montecarlo output directories of the same study and seed")
    ap.add_argument("--labels", nargs=2, default=["adaptive", "cusum"], help="column names")
    ap.add_argument("--out", help="Markdown file to write (default: stdout)")
    a = ap.parse_args()
    text = "\n".join(compare(b, c, *a.labels) for b, c in a.pair)
    write_text(text, a.out)


if __name__ == "__main__":
    main()
