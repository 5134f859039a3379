#!/usr/bin/env python3
"""Makes results/monitor/example_log.csv, the committed example log of `roverhm monitor`.

We have no real rover data, so the log is made the hard way: `roverhm run` on
results/monitor/rover_run.yaml (Glasgow-motor rover, 0.5 deg heading-sensor bias, 60 % motor
degradation of the middle-left wheel at 12 s, straight mission cut to 30 s); then only the
columns of the telemetry contract are kept (README "Monitoring recorded telemetry"), and 2 %
of the rows (never the first or the last) are dropped with a seeded generator.

Usage: scripts/make_monitor_example.py [--roverhm build/roverhm] [--seed 13]
"""
import argparse
import csv
import os
import random
import subprocess
import sys
import tempfile

WHEELS = ["front-left", "middle-left", "rear-left", "front-right", "middle-right", "rear-right"]
COLUMNS = (["t", "heading_meas", "speed_meas", "yaw_rate_meas", "accel_meas", "x_meas", "y_meas",
            "v_left", "v_right", "target_index", "heading_cmd"]
           + [f"omega_meas_{w}" for w in WHEELS] + [f"current_meas_{w}" for w in WHEELS])
DROP_FRACTION = 0.02


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--roverhm", default="build/roverhm")
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--out", default="results/monitor/example_log.csv")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([a.roverhm, "run", "results/monitor/rover_run.yaml", "--quiet", "--force",
                        "--out", tmp], check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(tmp, "timeseries.csv"), newline="") as f:
            rows = list(csv.reader(f))
    header = rows[0]
    names = [h.split(" [")[0] for h in header]
    keep = [names.index(c) for c in COLUMNS]
    rng = random.Random(a.seed)
    data = rows[1:]
    kept = [r for i, r in enumerate(data)
            if i == 0 or i == len(data) - 1 or rng.random() >= DROP_FRACTION]
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow([header[i] for i in keep])
        for r in kept:
            w.writerow([f"{float(r[i]):.6g}" for i in keep])  # 6 digits: telemetry-grade
    print(f"{a.out}: {len(kept)} of {len(data)} rows ({len(data) - len(kept)} dropped, seed {a.seed}), "
          f"{len(keep)} columns", file=sys.stderr)


if __name__ == "__main__":
    main()
