#!/usr/bin/env bash
# The package under AddressSanitizer + UndefinedBehaviorSanitizer: builds core, plugin and
# unit tests with -fsanitize=address,undefined into build-sanitize/ (against the stable
# LAMMPS that tools/bootstrap.sh builds), then runs the unit and deck tests; the deck
# tests run stock lmp with the sanitizer runtimes preloaded. Regression tests are left
# out (long runs; the sanitizers slow them several-fold).
#
#   tools/run_sanitized.sh [extra ctest arguments]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cache=${WETAGG_CACHE:-$HOME/.cache/wetagg}
"$here/tools/bootstrap.sh" stable
out="$here/build-sanitize"
cmake -S "$here" -B "$out" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWETAGG_SANITIZE=ON \
  -DLAMMPS_SOURCE_DIR="$cache/src-stable/lammps" -DLAMMPS_BINARY_DIR="$cache/build-stable" \
  -DLAMMPS_EXECUTABLE="$cache/build-stable/lmp" >"$out.configure.log" 2>&1 \
  || { tail -30 "$out.configure.log"; echo "[sanitize] ERROR: configuration failed"; exit 1; }
cmake --build "$out" -j "${WETAGG_JOBS:-$(nproc)}" >"$out.build.log" 2>&1 \
  || { tail -30 "$out.build.log"; echo "[sanitize] ERROR: build failed"; exit 1; }
echo "[sanitize] running unit and deck tests with ASan + UBSan"
log="$out/ctest.log"
set +e
(cd "$out" && ctest -j "${WETAGG_JOBS:-2}" -L "unit|deck" --output-on-failure "$@") 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
set -e
if [ "$rc" -ne 0 ]; then echo "[sanitize] FAILED: ctest exit code $rc"; exit 1; fi
if grep -qE "Skipped|Not Run|Disabled" "$log"; then echo "[sanitize] FAILED: a test was skipped"; exit 1; fi
summary=$(grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" "$log" | tail -n1 || true)
total=$(sed -nE 's/.*out of ([0-9]+).*/\1/p' <<<"$summary")
if [ -z "$total" ] || [ "$total" -eq 0 ]; then echo "[sanitize] FAILED: no test ran"; exit 1; fi
echo "$summary"
echo "[sanitize] no sanitizer findings"
