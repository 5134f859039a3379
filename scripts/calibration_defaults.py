#!/usr/bin/env python3
"""Copies the detector constants of a calibration file into the built-in defaults.

    python3 scripts/calibration_defaults.py [results/calibration/calibration.yaml]

Rewrites the table between "BEGIN CALIBRATION" and "END CALIBRATION" in
core/monitor/calibrated_defaults.cc from the file's monitor section (every family's c, kappa,
HPF and LPF cut-offs, terrain gains, CUSUM drift and threshold, static level; docs/model.md
9.1), with every number as the file writes it (17 significant digits: the same double). Run it
after regenerating results/calibration/calibration.yaml with the command of
results/calibration/README.md, then rebuild: tests/studies/calibrate/committed_calibration_test.cc
checks that the two agree.
"""
import re
import sys

import yaml

FAMILIES = [("kHeading", "heading", "heading_rad"), ("kVelocity", "velocity", "velocity_m_s"),
            ("kWheelSpeed", "wheel_speed", "wheel_speed_rad_s"),
            ("kMotorCurrent", "motor_current", "motor_current_A"), ("kEffort", "effort", "effort_V")]
TARGET = "core/monitor/calibrated_defaults.cc"


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "results/calibration/calibration.yaml"
    with open(path) as f:
        text = f.read()
    monitor = yaml.safe_load(text)["monitor"]
    header = [l for l in text.splitlines() if l.startswith("# roverhm calibrate")]
    lines = ["// From " + path + (": " + header[0][2:] if header else "") + "."]
    for name, family, static_key in FAMILIES:
        t = monitor[family + "_threshold"]
        values = [t["c"], t["kappa"], t["hpf"]["cutoff_hz"], t["lpf"]["cutoff_hz"], t["terrain_slope_gain"],
                  t["terrain_roughness_gain_per_m"], t["cusum"]["drift"], t["cusum"]["threshold"],
                  monitor["static_thresholds"][static_key]]
        lines.append("constexpr Calibrated %s{%s};" % (name, ", ".join(repr(float(v)) for v in values)))
    with open(TARGET) as f:
        code = f.read()
    block = re.compile(r"(// BEGIN CALIBRATION[^\n]*\n).*?(// END CALIBRATION)", re.S)
    if not block.search(code):
        sys.exit("calibration_defaults: no BEGIN/END CALIBRATION block in " + TARGET)
    code = block.sub(lambda m: m.group(1) + "\n".join(lines) + "\n" + m.group(2), code)
    with open(TARGET, "w") as f:
        f.write(code)
    print("calibration_defaults: wrote " + TARGET + " from " + path)


if __name__ == "__main__":
    main()
