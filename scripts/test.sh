#!/usr/bin/env bash
# Command 2 of the README: install missing Debian packages, build in Release and run the
# whole test suite with ctest and the CLI's smoke runs; then build the unit tests of the layers
# below studies/ with AddressSanitizer + UndefinedBehaviorSanitizer and run them again.
#
# What the sanitizer half covers (tests/CMakeLists.txt): the unit tests of terrain/, core/,
# integrators/, mission/ (with the run-config reader) and calibration/, and the seeded
# reader-mutation loop over the run-config, study-file and DTM readers (label fuzz): the
# numerical kernels and the code that reads untrusted input. The studies layer, whole missions
# and the command line as a process run in the Release half only, and so do four optimiser
# convergence tests of calibration/ (the asan test preset's filter, CMakePresets.json: three
# TuneThresholds and one TuneParetoFront test that run the NLopt loop over the trace scorer
# thousands of times; at -O1 with the sanitizers they took 215 of that half's 275 CPU-s). The
# tuner and the scorer still run under the sanitizers in calibration/'s other tests.
#
# Measured on this 2-core machine from a fresh clone, packages installed, no ccache (2026-12-20,
# commit 0b3ca83): build 296 s, ctest 106 s, smoke runs 51 s, asan-build 277 s, asan-ctest 41 s:
# 779 s in all (README "Two commands"); the machine is noisy, the same phases varied by 10 %.
#
# Every phase prints its wall time ("== phase NAME: N s"), so a CI log shows where the time goes.
# CI runs this on a fresh clone of a 2-core machine without ccache. Both builds compile every
# library layer and test suite eight files to a translation unit (ROVERHM_UNITY) and link with lld
# when it is installed (ROVERHM_LLD); see the README's "Two commands".
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
start=$SECONDS
phase() {
  local name=$1 t0=$SECONDS
  shift
  "$@"
  echo "== phase $name: $((SECONDS - t0)) s" >&2  # stderr: a phase may redirect its stdout
}
phase deps bash scripts/install_deps.sh
phase configure cmake --preset release
phase build cmake --build --preset release -j "$jobs"
phase ctest ctest --preset release -j "$jobs"
# The CLI's own smoke checks (fast sizes).
phase smoke-bench ./build/roverhm bench --quick --out build/bench-smoke > /dev/null
phase smoke-tolerance ./build/roverhm bench --tolerance --quick --out build/bench-smoke > /dev/null
phase smoke-montecarlo ./build/roverhm montecarlo studies/montecarlo/paper.yaml --quick \
  --out build/mc-smoke --force --quiet
echo "== sanitizers (ASan + UBSan) =="
phase asan-configure cmake --preset asan
phase asan-build cmake --build --preset asan -j "$jobs" --target roverhm_tests
phase asan-ctest ctest --preset asan -j "$jobs"
echo "== scripts/test.sh: all passed in $((SECONDS - start)) s"
