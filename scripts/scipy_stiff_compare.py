#!/usr/bin/python3
"""How much faster than SciPy is roverhm's CVODE layer on the stiff test set, at matched error?

Times SciPy's solve_ivp (LSODA and BDF, analytic Jacobians) on Robertson, HIRES and OREGO with
the same definitions, reference solutions, tolerance rule (atol_i = rtol * s_i, s_i the error
floor of integrators/test_problems/*.cc) and error measure (max over the reference points and
components of |x - ref| / (|ref| + s_i)) as `roverhm accuracy`, then, for every SciPy run, finds
the cheapest roverhm CVODE run whose error is equal or better and prints the speed-up.

Inputs : the CSV that `roverhm accuracy --problem robertson,hires,orego` writes
         (default results/accuracy/accuracy.csv).
Output : a table on stdout; with --csv PATH also the SciPy timings as CSV.
Needs  : python3-scipy (Debian package; a dependency of this script alone, not of roverhm):
         apt-get install python3-scipy
Usage  : python3 scripts/scipy_stiff_compare.py [--roverhm-csv FILE] [--repeat 3] [--csv OUT]
"""
import argparse
import csv
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def robertson():
    def f(t, y):
        r3 = 3e7 * y[1] * y[1]
        return [-0.04 * y[0] + 1e4 * y[1] * y[2], 0.04 * y[0] - 1e4 * y[1] * y[2] - r3, r3]

    def jac(t, y):
        return [[-0.04, 1e4 * y[2], 1e4 * y[1]],
                [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
                [0.0, 6e7 * y[1], 0.0]]

    ref = [(1e11, [0.2083340149701255e-07, 0.8333360770334713e-13, 0.9999999791665050e+00])]
    return f, jac, [1.0, 0.0, 0.0], ref, np.array([1e-10, 1e-20, 1e-10])


def hires():
    def f(t, y):
        d6 = 280.0 * y[5] * y[7] - 1.81 * y[6]
        return [-1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007,
                1.71 * y[0] - 8.75 * y[1],
                -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4],
                8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3],
                -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6],
                -280.0 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6],
                d6, -d6]

    def jac(t, y):
        J = np.zeros((8, 8))
        J[0, 0], J[0, 1], J[0, 2] = -1.71, 0.43, 8.32
        J[1, 0], J[1, 1] = 1.71, -8.75
        J[2, 2], J[2, 3], J[2, 4] = -10.03, 0.43, 0.035
        J[3, 1], J[3, 2], J[3, 3] = 8.32, 1.71, -1.12
        J[4, 4], J[4, 5], J[4, 6] = -1.745, 0.43, 0.43
        J[5, 3], J[5, 4], J[5, 5], J[5, 6], J[5, 7] = 0.69, 1.71, -280.0 * y[7] - 0.43, 0.69, -280.0 * y[5]
        J[6, 5], J[6, 6], J[6, 7] = 280.0 * y[7], -1.81, 280.0 * y[5]
        J[7] = -J[6]
        return J

    y0 = [1.0, 0, 0, 0, 0, 0, 0, 0.0057]
    ref = [(321.8122, [0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4,
                       0.1175651343283149e-2, 0.2386356198831331e-2, 0.6238968252742796e-2,
                       0.2849998395185769e-2, 0.2850001604814231e-2])]
    return f, jac, y0, ref, np.full(8, 1e-9)


def orego():
    s, q, w = 77.27, 8.375e-6, 0.161

    def f(t, y):
        return [s * (y[1] + y[0] * (1.0 - q * y[0] - y[1])),
                (y[2] - (1.0 + y[0]) * y[1]) / s,
                w * (y[0] - y[2])]

    def jac(t, y):
        return [[s * (1.0 - 2.0 * q * y[0] - y[1]), s * (1.0 - y[0]), 0.0],
                [-y[1] / s, -(1.0 + y[0]) / s, 1.0 / s],
                [w, 0.0, -w]]

    ref = [(360.0, [0.1000814870318523e+01, 0.1228178521549917e+04, 0.1320554942846706e+03])]
    return f, jac, [1.0, 2.0, 3.0], ref, np.full(3, 1e-6)


PROBLEMS = {"robertson": robertson, "hires": hires, "orego": orego}


def run_scipy(name, method, rtol, repeat):
    f, jac, y0, ref, floor = PROBLEMS[name]()
    t_eval = [t for t, _ in ref]
    best, sol = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        sol = solve_ivp(f, (0.0, t_eval[-1]), y0, method=method, rtol=rtol, atol=rtol * floor,
                        jac=jac, t_eval=t_eval)
        best = min(best, time.perf_counter() - t0)
    if not sol.success:
        return {"ok": False, "error": math.inf, "wall_ms": best * 1e3, "nfev": sol.nfev}
    err = 0.0
    for k, (_, yref) in enumerate(ref):
        yref = np.asarray(yref)
        err = max(err, float(np.max(np.abs(sol.y[:, k] - yref) / (np.abs(yref) + floor))))
    return {"ok": True, "error": err, "wall_ms": best * 1e3, "nfev": sol.nfev}


def read_roverhm(path):
    rows = {}
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            if r["method"] != "cvode-bdf" or r["ok"] != "1" or r["problem"] not in PROBLEMS:
                continue
            rows.setdefault(r["problem"], []).append((float(r["max_error"]), float(r["wall_ms"]),
                                                      float(r["rtol"])))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--roverhm-csv", default="results/accuracy/accuracy.csv")
    ap.add_argument("--repeat", type=int, default=3, help="runs per point; the best wall time is kept")
    ap.add_argument("--rtol", default="1e-4,1e-5,1e-6,1e-7,1e-8,1e-9,1e-10")
    ap.add_argument("--csv", help="also write the SciPy timings here")
    args = ap.parse_args()
    try:
        ours = read_roverhm(args.roverhm_csv)
    except OSError as e:
        sys.exit(f"scipy_stiff_compare: cannot read {args.roverhm_csv}: {e}")
    rtols = [float(x) for x in args.rtol.split(",")]
    out = []
    print("problem    scipy  rtol    scipy err  scipy ms | roverhm rtol  err        ms      | speed-up")
    summary = {}
    for name in PROBLEMS:
        if name not in ours:
            sys.exit(f"scipy_stiff_compare: {args.roverhm_csv} has no cvode-bdf rows for {name}")
        for method in ("LSODA", "BDF"):
            for rtol in rtols:
                s = run_scipy(name, method, rtol, args.repeat)
                out.append({"problem": name, "method": method, "rtol": rtol, **s})
                if not s["ok"]:
                    print(f"{name:10s} {method:6s} {rtol:.0e}  failed")
                    continue
                # The cheapest roverhm run with equal or better error.
                match = [o for o in ours[name] if o[0] <= s["error"]]
                if not match:
                    print(f"{name:10s} {method:6s} {rtol:.0e}  {s['error']:.2e}  {s['wall_ms']:8.2f} | "
                          f"no roverhm run this accurate")
                    continue
                err, ms, our_rtol = min(match, key=lambda o: o[1])
                speedup = s["wall_ms"] / ms
                if method == "LSODA":
                    summary.setdefault(name, []).append(speedup)
                print(f"{name:10s} {method:6s} {rtol:.0e}  {s['error']:.2e}  {s['wall_ms']:8.2f} | "
                      f"{our_rtol:.0e}  {err:.2e}  {ms:7.3f} | {speedup:6.1f}x")
    print("\nSpeed-up over LSODA at equal or better error (min / median over its tolerances):")
    for name, v in summary.items():
        print(f"  {name:10s} {min(v):6.1f}x / {float(np.median(v)):6.1f}x  ({len(v)} points)")
    if args.csv:
        with open(args.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=["problem", "method", "rtol", "ok", "error", "wall_ms", "nfev"])
            w.writeheader()
            w.writerows(out)


if __name__ == "__main__":
    main()
