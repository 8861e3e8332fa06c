#!/bin/bash
# Records the state the unit test "WarmStart.RecordedAgglomerateState" solves: the Table 2
# case (examples/agglomerate, St_def 0.018, seed 20011) after 2 strain units, the
# agglomerate and the disks within 3 diameters of it, as the end of a step leaves them.
#   tests/unit/data/record_agglomerate_state.sh /path/to/lmp /path/to/wetaggplugin.so
# writes tests/unit/data/agglomerate_state.txt: a line "# d_p dt", then one line per disk:
# binder-held (0/1), mass, x, y, vx, vy.
set -euo pipefail
lmp=$1 plugin=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$here/../../../examples/agglomerate/in.agglomerate" "$work/in.record"
cat >>"$work/in.record" <<'LMP'
region         near sphere 0.5 0.5 0 $(v_da/2+3.5*v_dp) side in units box
group          near region near
write_dump     near custom state.txt type mass x y vx vy modify format float %.17g sort id
print          "RECORD dp ${dp} dt $(dt:%.17g)"
LMP
(cd "$work" && "$lmp" -in in.record -var plugin "$plugin" -var strain 2 -log none >out.txt)
python3 - "$work" "$here/agglomerate_state.txt" <<'PY'
import sys
work, out = sys.argv[1], sys.argv[2]
rec = [l.split() for l in open(f"{work}/out.txt") if l.startswith("RECORD")][-1]
lines = open(f"{work}/state.txt").read().splitlines()
start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
with open(out, "w") as f:
    f.write(f"# {rec[2]} {rec[4]}\n")
    for l in lines[start:]:
        t, m, x, y, vx, vy = l.split()
        f.write(f"{1 if t == '2' else 0} {m} {x} {y} {vx} {vy}\n")
PY
echo "wrote $here/agglomerate_state.txt"
