#!/usr/bin/env bash
# README's main job. Sets up what it needs (tools/bootstrap.sh), then runs the paper's
# agglomerate case (Table 2, Figures 3-6: examples/agglomerate) at St_def = 0.018 for 100
# strain units, plots Figure 6 (a)-(c) and the snapshots, and prints the shape measures.
# Output goes to run/agglomerate-St<St>/ in the clone.
#   tools/run_main.sh [St] [extra -var NAME VALUE pairs for the deck]
#   tools/run_main.sh 0.18          # the paper's Figure 5 case
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
st=${1:-0.018}
[ $# -gt 0 ] && shift
"$here/tools/bootstrap.sh" stable
cache=${WETAGG_CACHE:-$HOME/.cache/wetagg}
lmp="$cache/build-stable/lmp"
out="$here/run/agglomerate-St$st"
mkdir -p "$out"
cd "$out"
echo "[main] running examples/agglomerate at St_def = $st for 100 strain units in $out"
rm -f log.lammps
"$lmp" -in "$here/examples/agglomerate/in.agglomerate" -log log.lammps -screen none \
  -var plugin "$here/build-stable/wetaggplugin.so" -var St "$st" -var strain 100 -var out agg "$@" &
pid=$!
# progress while it runs: the plugin keeps the log line-buffered, so each strain unit's
# line appears as it is written (shown every 5 units); time left from the elapsed time and the strain done
start=$(date +%s)
while [ ! -f log.lammps ] && kill -0 "$pid" 2>/dev/null; do sleep 0.2; done
tail -n +1 -F --pid="$pid" log.lammps 2>/dev/null | while read -r w what done _ total _ strain; do
  [ "$w $what" = "WETAGG progress" ] || continue
  [ $((done % 5)) -eq 0 ] || [ "$done" = "$total" ] || continue    # every 5 strain units
  now=$(date +%s)
  awk -v d="$done" -v t="$total" -v s="$strain" -v e="$((now - start))" 'BEGIN {
    printf "[main] strain %5.1f (%d of %d strain units), %3d s elapsed, about %d s left\n", s, d, t, e, e * (t - d) / d }'
done
wait "$pid" || { echo "[main] ERROR: LAMMPS failed; end of $out/log.lammps:"; tail -n 20 log.lammps; exit 1; }
grep -E "^WETAGG (N|done)" log.lammps
grep -E "^Total wall time" log.lammps
# Debian's interpreter: bootstrap.sh installs python3-numpy and python3-matplotlib for it
/usr/bin/python3 "$here/examples/agglomerate/plot.py" --prefix agg --outdir "$out"
echo "[main] log: $out/log.lammps  shape measures: $out/agg.shape.dat"
