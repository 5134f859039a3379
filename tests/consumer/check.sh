#!/usr/bin/env bash
# Builds tests/consumer against the roverhm build tree and against an install tree made from
# it, and runs first_alarm on a good config (expects "first alarm at") and on a config with a
# misspelt key (expects exit 1 and "config error: ... magnitud_deg"), and run_results on a
# motor failure (expects every result, the wheel detected and isolated). Registered as the ctest test
# roverhm_consumer (tests/CMakeLists.txt, label cli).
#   usage: check.sh BUILD_DIR   (the configured and built roverhm build tree)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "$1" && pwd)"
work="$build/consumer"
rm -rf "$work"
mkdir -p "$work"

run_consumer() {  # $1 = tree label, $2 = prefix path
  local dir="$work/$1"
  echo "== consumer against the $1 tree ($2)"
  cmake -S "$here" -B "$dir" -DCMAKE_PREFIX_PATH="$2" -DCMAKE_BUILD_TYPE=Release > "$dir.configure.log" 2>&1 \
    || { cat "$dir.configure.log"; echo "FAIL: configure against the $1 tree"; exit 1; }
  cmake --build "$dir" > "$dir.build.log" 2>&1 \
    || { cat "$dir.build.log"; echo "FAIL: build against the $1 tree"; exit 1; }
  local out
  out="$("$dir/first_alarm" "$here/gyro_offset.yaml")"
  echo "$out"
  grep -q "^first alarm at " <<< "$out" || { echo "FAIL: expected 'first alarm at ...'"; exit 1; }
  local status=0 err
  err="$("$dir/first_alarm" "$here/bad_key.yaml" 2>&1 >/dev/null)" || status=$?
  echo "$err"
  [ "$status" -eq 1 ] || { echo "FAIL: bad config gave exit status $status, expected 1"; exit 1; }
  grep -q "config error: .*magnitud_deg" <<< "$err" \
    || { echo "FAIL: expected 'config error: ...magnitud_deg...'"; exit 1; }
  # The README's "Every result of a run" example on a motor failure: every channel printed,
  # the failed wheel's residuals detected, isolation right on class, wheel and side.
  out="$("$dir/run_results" "$here/motor_failure.yaml")"
  echo "$out"
  local expect
  for expect in "^  wheel_speed.middle-right \[rad/s\] +adaptive detected" \
                "^  motor_current.middle-right \[A\] +adaptive detected" \
                "^  effort.left \[V\] +static" "^  any +adaptive detected" \
                "^isolation decision at 5.00 s: motor-failure, wheel middle-right, side right \(alarm at 4.00 s; wheel_speed.middle-right z = " \
                "^isolated: motor-failure after 0 revision" \
                "^health: min " "^last sample t = 10.00 s: vital_accel" \
                "^scoring \(W = 10 s\): any adaptive detected" \
                "^isolation against the injected motor-failure: class right, wheel right, side right"; do
    grep -Eq "$expect" <<< "$out" || { echo "FAIL: run_results: expected a line matching '$expect'"; exit 1; }
  done
  [ "$(grep -Ec '^  [a-z_.-]+( \[[^]]+\])? +(adaptive|static) ' <<< "$out")" -eq 40 ] \
    || { echo "FAIL: run_results: expected 40 detection lines (16 channels, 3 families, any; 2 thresholds)"; exit 1; }
}

run_consumer build "$build"
rm -rf "$build/install"
cmake --install "$build" --prefix "$build/install" > "$build/install.log" 2>&1 \
  || { cat "$build/install.log"; echo "FAIL: cmake --install"; exit 1; }
run_consumer install "$build/install"
echo "consumer OK against the build and the install tree"
