#!/usr/bin/env bash
# Command 2 of the README: install missing Debian packages, build in Release and run the
# whole test suite with ctest; then build the unit tests with AddressSanitizer +
# UndefinedBehaviorSanitizer and run them again (the simulation and cli tests are not built there).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs="$(nproc)"
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release
# The CLI's own smoke checks (fast sizes).
./build/roverhm bench --quick --out build/bench-smoke > /dev/null
./build/roverhm bench --tolerance --quick --out build/bench-smoke > /dev/null
./build/roverhm montecarlo studies/montecarlo/paper.yaml --quick --out build/mc-smoke --force --quiet
echo "== sanitizers (ASan + UBSan) =="
cmake --preset asan
cmake --build --preset asan -j "$jobs" --target roverhm_tests
ctest --preset asan
