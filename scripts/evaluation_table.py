#!/usr/bin/env python3
"""The evaluation table of results/montecarlo (docs/evaluation.md): every target of the study
files, measured on the development and the evaluation set, each with the realistic and the
oracle observer, and the generalisation gap (development minus evaluation, realistic).

Reads DIR/summary.json of the four Monte Carlo outputs written by
  roverhm montecarlo studies/evaluation/{development,evaluation}.yaml [--config studies/evaluation/oracle.yaml]
and writes a Markdown table to --out (default: stdout). It computes nothing the report does not:
every number is the report's own (rate, Wilson/Garwood interval, verdict)."""
import argparse
import json
import os
import sys

from report_text import write_text


def load(path):
    try:
        with open(os.path.join(path, "summary.json")) as f:
            return json.load(f)
    except OSError as e:
        sys.exit(f"evaluation_table: {e}")


def cell(t):
    if t is None:
        return "–"
    if "false_alarms_per_hour" in t:
        r = t["false_alarms_per_hour"]
        lo, hi = r["garwood95"]
        text = f"{r['per_hour']:.3g}/h ({r['false_alarm_runs']} in {r['at_risk_h']:.1f} h) [{lo:.3g}, {hi:.3g}]"
    else:
        r = t["rate"]
        lo, hi = r["wilson95"]
        text = f"{100 * r['rate']:.1f} % ({r['successes']}/{r['trials']}) [{100 * lo:.1f}, {100 * hi:.1f}]"
    return text + ("" if t["met"] else " ✗")


def rate(t):
    if t is None:
        return None
    return t["false_alarms_per_hour"]["per_hour"] if "false_alarms_per_hour" in t else t["rate"]["rate"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default="results/montecarlo", help="where the four outputs are (default %(default)s)")
    ap.add_argument("--out", help="Markdown file to write (default: stdout)")
    a = ap.parse_args()
    names = ["evaluation", "evaluation-oracle", "development", "development-oracle"]
    s = {n: load(os.path.join(a.dir, n)) for n in names}
    keyed = {n: {t["target"]: t for t in s[n].get("targets", [])} for n in names}
    order = [t["target"] for t in s["evaluation"].get("targets", [])]
    lines = ["| target | evaluation, realistic (headline) | evaluation, oracle | development, realistic "
             "(in-sample) | development, oracle | gap dev − eval (realistic) |",
             "|---|---|---|---|---|---|"]
    for name in order:
        row = [keyed[n].get(name) for n in names]
        d, e = rate(row[2]), rate(row[0])
        if d is None or e is None:
            gap = "–"
        elif row[0] and "false_alarms_per_hour" in row[0]:
            gap = f"{d - e:+.3g}/h"
        else:
            gap = f"{100 * (d - e):+.1f} points"
        lines.append("| " + " | ".join([name] + [cell(t) for t in row] + [gap]) + " |")
    runs = ", ".join(f"{n} {s[n]['runs']['total']} runs" for n in names)
    lines += ["", f"Rates with 95 % intervals (Wilson; Garwood per hour), ✗ = target missed on its bound. {runs}."]
    text = "\n".join(lines) + "\n"
    write_text(text, a.out)


if __name__ == "__main__":
    main()
