#!/usr/bin/env python3
"""Signature-to-noise ratio of each fault in each residual family, from stored run traces.

    python3 scripts/signature_to_noise.py TRACES_DIR [--calibration FILE] [--window 5] [--out FILE.md]

TRACES_DIR is a `--traces` directory of `roverhm calibrate` or `roverhm detectors` (one
run-<index>.trace per run, format in studies/calibrate/trace_store.h). For every residual
channel c the nominal noise is the standard deviation sigma_c of R_c over the nominal samples of
the fault-free runs (active samples; the residuals' own filters are not applied). For a faulty
run the signature of channel c is

    s_c = |mean(R_c over [onset + settle, onset + W]) - mean_nominal(R_c)| / sigma_c

(settle = 0.2 s skips the sample the fault lands in), read on the faulty wheel's channel for the
wheel-speed and motor-current families, on the faulty wheel's side for effort, and on the one
channel of heading and velocity. The table gives, per fault type (groups named small-* are
left out: they are the range below each target) and family, the median and the 10th percentile
of s over the runs, and the threshold's constant level c of the family (from the calibration
file's monitor section) in the same unit, c / sigma. A fault is visible to a family's constant
level when s exceeds c/sigma; the adaptive threshold adds the command term th_d and kappa*H*|R|
on top of c, so c/sigma is the lower bound of the level the fault has to clear.
"""
import argparse
import glob
import math
import os
import statistics
import struct
import sys

from report_text import write_text

FAMILIES = [("heading", 1, "heading_threshold"), ("velocity", 1, "velocity_threshold"),
            ("wheel_speed", 6, "wheel_speed_threshold"), ("motor_current", 6, "motor_current_threshold"),
            ("effort", 2, "effort_threshold")]
WHEELS = ["front-left", "middle-left", "rear-left", "front-right", "middle-right", "rear-right"]
MAGIC = b"roverhm-trace 1\n"


class Reader:
    def __init__(self, data):
        self.d, self.p = data, 0

    def u64(self):
        v = struct.unpack_from("<Q", self.d, self.p)[0]
        self.p += 8
        return v

    def f64(self):
        v = struct.unpack_from("<d", self.d, self.p)[0]
        self.p += 8
        return v

    def text(self):
        n = self.u64()
        s = self.d[self.p:self.p + n].decode()
        self.p += n
        return s

    def column(self, n):
        v = struct.unpack_from("<%dd" % n, self.d, self.p)
        self.p += 8 * n
        return v


def read_trace(path):
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(MAGIC):
        raise ValueError(path + ": not a roverhm trace (format 1)")
    r = Reader(data)
    r.p = len(MAGIC)
    r.text()  # key
    run = {"run_index": r.u64(), "group": r.text(), "seed": r.u64(), "mission": r.text(), "fault": r.text(),
           "wheel": r.text(), "onset": r.f64(), "magnitude": r.f64(), "status": r.text()}
    r.text()  # config
    run["onset"] = r.f64()
    run["T"] = r.f64()
    n, channels = r.u64(), r.u64()
    run["t"] = r.column(n)
    run["active"] = r.column(n)
    for _ in range(4):
        r.column(n)
    run["R"] = []
    for _ in range(channels):
        run["R"].append(r.column(n))
        r.column(n)  # command
    return run


def channel_of(family_index, run):
    """First channel index of the family, and the channel the run's fault shows on."""
    first = sum(f[1] for f in FAMILIES[:family_index])
    name = FAMILIES[family_index][0]
    if FAMILIES[family_index][1] == 1:
        return first
    if run["wheel"] not in WHEELS:
        return None
    w = WHEELS.index(run["wheel"])
    return first + (w if name != "effort" else w // 3)


def load_levels(path):
    if not path:
        return {}
    import yaml
    with open(path) as f:
        monitor = yaml.safe_load(f).get("monitor", {})
    return {name: monitor[key]["c"] for name, _, key in FAMILIES if key in monitor}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("traces")
    ap.add_argument("--calibration", help="calibration.yaml whose monitor section gives each family's c")
    ap.add_argument("--window", type=float, default=5.0, help="W [s] of the signature's window")
    ap.add_argument("--settle", type=float, default=0.2, help="seconds after onset left out")
    ap.add_argument("--out", help="write the Markdown table here (default stdout)")
    a = ap.parse_args()
    paths = sorted(glob.glob(os.path.join(a.traces, "run-*.trace")))
    if not paths:
        sys.exit("signature_to_noise: no run-*.trace in " + a.traces)
    runs = [read_trace(p) for p in paths]
    nominal = [r for r in runs if math.isnan(r["onset"]) and r["status"] == "completed"]
    if not nominal:
        sys.exit("signature_to_noise: no completed fault-free run in " + a.traces)
    channels = len(nominal[0]["R"])
    mean, sd = [], []
    for c in range(channels):
        s = s2 = m = 0.0
        for r in nominal:
            for k, v in enumerate(r["R"][c]):
                if r["active"][k]:
                    s += v
                    s2 += v * v
                    m += 1
        mu = s / m
        mean.append(mu)
        sd.append(math.sqrt(max(s2 / m - mu * mu, 0.0)))
    levels = load_levels(a.calibration)
    by_fault = {}
    for r in runs:
        if math.isnan(r["onset"]) or r["group"].startswith("small-") or r["status"] != "completed":
            continue
        for fi, (name, count, _) in enumerate(FAMILIES):
            if fi > 1 and channels <= 2:
                break
            c = channel_of(fi, r)
            if c is None:
                continue
            vals = [v for k, v in enumerate(r["R"][c])
                    if r["active"][k] and r["onset"] + a.settle <= r["t"][k] <= r["onset"] + a.window]
            if not vals or sd[c] == 0:
                continue
            by_fault.setdefault(r["fault"], {}).setdefault(name, []).append(
                abs(statistics.fmean(vals) - mean[c]) / sd[c])
    lines = ["Signature-to-noise s = |mean R over [onset + %.1f s, onset + %g s] − nominal mean| / nominal σ, "
             "on the faulty wheel's channel (wheel families) or side (effort); %d fault-free runs give σ; "
             "groups small-* left out. c/σ: the family's constant level from %s." %
             (a.settle, a.window, len(nominal), a.calibration or "(no calibration given)"), "",
             "| fault | family | runs | median s | 10th pct s | nominal σ | c | c/σ |", "|---|---|---|---|---|---|---|---|"]
    for fault in sorted(by_fault):
        for fi, (name, count, _) in enumerate(FAMILIES):
            vals = sorted(by_fault[fault].get(name, []))
            if not vals:
                continue
            first = sum(f[1] for f in FAMILIES[:fi])
            sigma = statistics.fmean(sd[first:first + count])
            c = levels.get(name)
            lines.append("| %s | %s | %d | %.2f | %.2f | %.4g | %s | %s |" % (
                fault, name, len(vals), statistics.median(vals), vals[int(0.1 * (len(vals) - 1))], sigma,
                "%.4g" % c if c is not None else "–", "%.2f" % (c / sigma) if c is not None else "–"))
    text = "\n".join(lines) + "\n"
    write_text(text, a.out)


if __name__ == "__main__":
    main()
