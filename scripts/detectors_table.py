#!/usr/bin/env python3
"""The pooled comparison of results/detectors: adaptive threshold, static level and CUSUM on the
same runs, per fault type, at each operating point of `roverhm detectors` (the levels in force,
and the equal-false-alarm-rate points).

Reads DIR/summary.csv of one or more `roverhm detectors` outputs (one row per detector x point x
group) and writes a Markdown table per output to --out (default: stdout). Groups are pooled by
fault type: "<fault>-<mission>" is the fault's target range, "small-<fault>-<mission>" its small
range (reported apart: the targets are stated on the target range). A row is a detector at an
operating point; a fault cell is the detection rate within the report's window W with its
Wilson 95 % interval and the mean delay of the detected runs (weighted by their count), beside
the false alarms per hour and the fault-free runs that alarmed, as the report gives them. Nothing else is computed."""
import argparse
import csv
import os
import sys
from collections import OrderedDict, defaultdict

from report_text import wilson, write_text


def fault_of(group):
    small = group.startswith("small-")
    name = group[len("small-"):] if small else group
    fault = name.rsplit("-", 1)[0]
    return ("small " if small else "") + fault


def table(path):
    try:
        with open(os.path.join(path, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"detectors_table: {e}")
    detectors = list(OrderedDict.fromkeys(r["detector"] for r in rows))
    points = list(OrderedDict.fromkeys(r["point"] for r in rows))
    faults = sorted(OrderedDict.fromkeys(fault_of(r["group"]) for r in rows), key=lambda f: (f.startswith("small"), f))
    pooled = defaultdict(lambda: [0, 0, 0.0])  # (detector, point, fault) -> runs, detected, delay sum
    header = {}
    for r in rows:
        key = (r["detector"], r["point"])
        header[key] = r
        p = pooled[key + (fault_of(r["group"]),)]
        n, k = int(r["runs"]), int(r["detected"])
        p[0] += n
        p[1] += k
        if k:
            p[2] += k * float(r["mean_detected_delay_s"])
    out = [f"### {path}\n", "| detector, operating point | false alarms / h | fault-free runs alarmed | " +
           " | ".join(faults) + " |", "|---|---|---|" + "---|" * len(faults)]
    for d in detectors:
        for pt in points:
            h = header[(d, pt)]
            cells = [f"{d}, {pt} (s = {float(h['scale']):.3g})",
                     f"{float(h['false_alarms_per_h']):.3g} ({h['false_alarms']} in {float(h['at_risk_h']):.3g} h)",
                     f"{h['fault_free_alarms']} / {h['fault_free_runs']}"]
            for fault in faults:
                n, k, total = pooled[(d, pt, fault)]
                lo, hi = wilson(k, n)
                delay = f", {total / k:.3g} s" if k else ""
                cells.append(f"{100 * k / n:.1f} % ({k}/{n}) [{100 * lo:.1f}, {100 * hi:.1f}]{delay}")
            out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", help="roverhm detectors output directories")
    ap.add_argument("--out", help="Markdown file to write (default: stdout)")
    a = ap.parse_args()
    text = "\n".join(table(d) for d in a.dirs)
    write_text(text, a.out)


if __name__ == "__main__":
    main()
