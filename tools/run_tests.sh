#!/usr/bin/env bash
# README's test command: sets up what it needs (tools/bootstrap.sh), then runs the whole
# test suite (ctest: unit, deck and regression tests) against each LAMMPS version.
#
#   tools/run_tests.sh [all|stable|newest|sanitize] [extra ctest arguments]   (default: all)
#
# all: both LAMMPS versions, then the unit and deck tests once more with the package built
# under AddressSanitizer + UndefinedBehaviorSanitizer (tools/run_sanitized.sh).
# Fails if any test fails, is skipped or not run, or if no test ran at all.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
which=${1:-all}
[ $# -gt 0 ] && shift
sanitize=0
case "$which" in all) flavours=(stable newest); sanitize=1 ;; stable|newest) flavours=("$which") ;;
  sanitize) flavours=(); sanitize=1 ;;
  *) echo "ERROR: unknown LAMMPS flavour '$which' (use all, stable, newest or sanitize)" >&2; exit 2 ;; esac

status=0
for fl in "${flavours[@]+"${flavours[@]}"}"; do
  "$here/tools/bootstrap.sh" "$fl"
  echo "[tests] running ctest against LAMMPS ($fl)"
  log="$here/build-$fl/ctest.log"
  set +e
  (cd "$here/build-$fl" && ctest -j "${WETAGG_JOBS:-2}" --output-on-failure "$@") 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  set -e
  summary=$(grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" "$log" | tail -n1 || true)
  total=$(sed -nE 's/.*out of ([0-9]+).*/\1/p' <<<"$summary")
  if [ "$rc" -ne 0 ]; then
    echo "[tests] FAILED against LAMMPS ($fl): ctest exit code $rc"; status=1
  elif [ -z "$total" ] || [ "$total" -eq 0 ]; then
    echo "[tests] FAILED against LAMMPS ($fl): no test ran"; status=1
  elif grep -qE "\*\*\*Skipped|Not Run|\*\*\*Disabled|tests skipped|SKIP" "$log"; then
    echo "[tests] FAILED against LAMMPS ($fl): a test was skipped or not run"; status=1
  else
    echo "[tests] LAMMPS ($fl): all $total tests passed"
  fi
done
if [ "$sanitize" = 1 ]; then
  if "$here/tools/run_sanitized.sh" "$@"; then echo "[tests] sanitizers: no findings"
  else echo "[tests] FAILED under the sanitizers"; status=1; fi
fi
exit $status
