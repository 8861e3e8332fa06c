"""Restart files written by earlier WETAGG versions are read by this one.

The styles that keep state in restart files have changed their formats over time; each
reads every earlier format (the rules in their read functions):
  pair hard/overlap    1: no counters (the counts start at 0); 2: + steps unconverged,
                       cascades, step of the last solve; 3: + steps with a deep overlap
  fix binder/stokes    1: dissipated total, rotations, captured; 2: + per-rank dissipated,
                       omega_z
  fix recenter/shear   1: boosted, total shift (the first run recentres at its setup); 2:
                       + last shift and its step
  fix binder/bridges   1: ruptures, formations, dissipated, iterations, residual, last solve,
                       rotations; 2: + omega_z; 3: + atoms captured; 4: + steps unconverged
                       and unsettled
The files in tests/deck/data/restart_formats were written by the plugin of three earlier
commits (python3 tests/deck/test_restart_formats.py --write TAG --plugin OLD.so --lmp LMP,
run by hand with a plugin built from that commit; LAMMPS 29 Sep 2021), with the outputs
the writer printed at the moment of writing beside them ({TAG}.json):
  7382dd6  pair 1, stokes 1, recenter 1, bridges 1
  7c7e736  pair 2, stokes 2, recenter 2, bridges 2
  bfb719a  pair 3, stokes 2, recenter 2, bridges 3
Checked, for each file, on 1 and 2 ranks, with the LAMMPS this test runs with: the outputs
after read_restart and run 0 are those the writer printed where the format stores them,
and 0 where it does not (the counts an older format lacks start from zero); a 20-step
continuation runs, its counters do not go back, and it ends where the 1-rank continuation
does (1e-9). The old plugins' own continuations are not compared: their physics differs."""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import Checks, read_dump, run_lmp, run_ok, thermo, turning_cluster  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "restart_formats")
FMT = "%20.15g"
STEPS = 150    # written after this many steps
MORE = 20      # continuation after reading

HEAD = """units lj
dimension 2
atom_style sphere
atom_modify map array sort 0 0.0
boundary p p p
comm_modify vel yes cutoff 2.0
plugin load ${plugin}
"""

# the styles, given again after read_restart; {deep} is where the pair style counts deep
# overlaps (maxoverlap, not known to the oldest writer)
STOKES_STYLES = """pair_style hard/overlap tolerance 1e-10 sweeps 3{deep}
pair_coeff * * 0.5
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix shear all deform 1 xy erate 0.5 remap v flip yes
fix drag all binder/stokes tau 0.02
fix 2d all enforce2d
fix centre all recenter/shear
compute coll all pair hard/overlap
"""
STOKES_COLS = ["c_coll[5]", "f_drag[1]", "f_drag[2]", "f_drag[3]", "f_drag[5]"] + \
              [f"f_centre[{k}]" for k in range(1, 7)]

BRIDGES_BUILD = """region box prism -12 12 -12 12 -0.5 0.5 0 0 0 units box
create_box 1 box
lattice sq 1.0 origin 0.5 0.5 0
region block block -2.5 2.5 -2.5 2.5 -0.5 0.5 units box
create_atoms 1 region block
set group all diameter 1.0
set group all mass 1.0
velocity all create 0.5 7331 dist gaussian mom yes rot yes loop geom
pair_style hard/overlap
pair_coeff * * 0.0
timestep 0.01
"""
BRIDGES_STYLES = """pair_style hard/overlap tolerance 1e-12 sweeps 1000{deep}
pair_coeff * * 0.0
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix move all nve/sphere disc
fix 2d all enforce2d
fix br all binder/bridges law constant tau 0.5 rupture 0.04 form 0.03 tolerance 1e-10
compute coll all pair hard/overlap
"""
BRIDGES_COLS = ["c_coll[5]"] + [f"f_br[{k}]" for k in (1, 2, 3, 4, 7, 8, 9)]

DECKS = {"stokes": (turning_cluster(sweeps=3), STOKES_STYLES, STOKES_COLS),
         "bridges": (BRIDGES_BUILD, BRIDGES_STYLES, BRIDGES_COLS)}

# the formats each writer used: which outputs the file holds
WRITERS = {"7382dd6": dict(pair=1, stokes=1, recenter=1, bridges=1),
           "7c7e736": dict(pair=2, stokes=2, recenter=2, bridges=2),
           "bfb719a": dict(pair=3, stokes=2, recenter=2, bridges=3)}


def thermo_lines(cols, every):
    return (f"thermo_style custom step {' '.join(cols)}\nthermo_modify norm no format float {FMT}\n"
            f"thermo {every}\n")


def write_files(tag, deep):
    """Runs both decks with the plugin given (an old one) and writes its files here; the
    outputs that writer's styles have (f_br[9] came with format 3, c_coll[6] with the pair
    style's format 3, with 'deep' set)."""
    os.makedirs(DATA, exist_ok=True)
    written = {}
    for name, (build, styles, cols) in DECKS.items():
        wcols = [k for k in cols if k != "f_br[9]" or WRITERS[tag]["bridges"] >= 3]
        wcols += ["c_coll[6]"] if deep else []
        deck = (HEAD + build + styles.format(deep=deep) + thermo_lines(wcols, STEPS) +
                f"run {STEPS}\nwrite_restart {tag}.{name}.restart\n")
        out, wd = run_ok(deck)
        last = thermo(out)[-1]
        written[name] = {k: last[k] for k in wcols}
        os.replace(os.path.join(wd, f"{tag}.{name}.restart"), os.path.join(DATA, f"{tag}.{name}.restart"))
    with open(os.path.join(DATA, f"{tag}.json"), "w") as fh:
        json.dump(written, fh, indent=1, sort_keys=True)
    print(json.dumps(written, indent=1, sort_keys=True))


def expected(tag, col, value):
    """What this version must report after reading the file: the written value where the
    writer's format stores it, else None (not stored: must be 0), 'near' (the written value
    to 1e-6, then moved by the setup's round-off), 'small' (set by that setup: at most 1e-9)
    or 'any' (set again by the setup: not compared)."""
    f = WRITERS[tag]
    if col == "c_coll[5]":
        return value if f["pair"] >= 2 else None
    if col == "c_coll[6]":
        return value if f["pair"] >= 3 else None
    if col == "f_drag[3]":
        return value if f["stokes"] >= 2 else "any"    # omega_z: set again by the setup
    if col.startswith("f_centre"):
        # format 1 holds the total shift, and the first run recentres at its setup: by
        # round-off only (the group was centred when the file was written), which is then
        # the last shift
        if f["recenter"] >= 2:
            return value
        return "near" if col in ("f_centre[1]", "f_centre[2]", "f_centre[3]") else "small"
    if col == "f_br[8]":
        return value if f["bridges"] >= 2 else "any"
    if col == "f_br[9]":
        return value if f["bridges"] >= 3 else None
    return value


def check_reading(c, tag, np_):
    with open(os.path.join(DATA, f"{tag}.json")) as fh:
        written = json.load(fh)
    ends = {}
    for name, (_, styles, cols) in DECKS.items():
        deep = " maxoverlap 0.5"
        rcols = cols + ["c_coll[6]"]
        if name == "bridges":
            rcols += ["f_br[11]", "f_br[12]"]
        # (fix deform under another ID: LAMMPS of 2026 refuses the restart data of a 2021
        # fix deform as 'not consistent', and these files were written with LAMMPS 2021)
        styles = styles.format(deep=deep).replace("fix shear all deform", "fix shear_on all deform")
        deck = (HEAD + f"read_restart {os.path.join(DATA, f'{tag}.{name}.restart')}\n" + styles + thermo_lines(rcols, MORE) + "run 0\n" +
                f"dump d all custom {MORE} end.dump id x y vx vy\n"
                f"dump_modify d sort id format float {FMT}\nrun {MORE}\n")
        rc, out, wd = run_lmp(deck, nprocs=np_)
        if rc != 0:
            print(out[-3000:])
            c.check(False, f"{tag} {name} np {np_}: lmp exited with {rc}")
            continue
        rows = thermo(out)
        first, last = rows[0], rows[-1]
        misses = []
        for col in rcols:
            want = expected(tag, col, written[name].get(col))
            got = first[col]
            if want == "any":
                continue
            if want == "small":
                ok = abs(got) <= 1e-9
            elif want == "near":
                ok = math.isclose(got, written[name][col], rel_tol=1e-6, abs_tol=1e-9)
            elif want is None:
                ok = got == 0.0
            else:
                ok = math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-300)
            if not ok:
                misses.append(f"{col} {got!r} (written {written[name].get(col)!r}, want {want!r})")
        c.check(not misses, f"{tag} {name} np {np_}: outputs after read_restart as written"
                f" ({len(rcols)} compared)" + ("; " + "; ".join(misses) if misses else ""))
        counters = ["c_coll[5]"] + (["f_br[2]", "f_br[3]"] if name == "bridges" else [])
        back = [k for k in counters if last[k] < first[k]]
        finite = all(math.isfinite(v) for v in last.values())
        c.check(not back and finite, f"{tag} {name} np {np_}: {MORE} more steps, counters "
                f"{', '.join(f'{k} {first[k]:.0f} -> {last[k]:.0f}' for k in counters)}")
        ends[name] = read_dump(os.path.join(wd, "end.dump"))
    return ends


def largest_difference(a, b):
    (_, da), (_, db) = a, b
    if set(da) != set(db):
        return math.inf
    return max(abs(x - y) for k in da for x, y in zip(da[k], db[k]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", metavar="TAG", help="write TAG's files with the plugin given")
    ap.add_argument("--plugin")
    ap.add_argument("--lmp")
    ap.add_argument("--deep", default="", help="pair style words that count deep overlaps")
    a = ap.parse_args()
    if a.write:
        if a.plugin:
            os.environ["WETAGG_PLUGIN"] = a.plugin
        if a.lmp:
            os.environ["WETAGG_LMP"] = a.lmp
        import wetagg_testlib
        wetagg_testlib.PLUGIN = os.environ["WETAGG_PLUGIN"]
        wetagg_testlib.LMP = os.environ["WETAGG_LMP"]
        return write_files(a.write, a.deep)
    c = Checks()
    for tag in WRITERS:
        ends = {np_: check_reading(c, tag, np_) for np_ in (1, 2)}
        for name in DECKS:
            if name in ends[1] and name in ends[2]:
                diff = largest_difference(ends[1][name], ends[2][name])
                c.check(diff <= 1e-9, f"{tag} {name}: the continuation on 2 ranks ends where "
                        f"the 1-rank one does ({diff:.1e})")
    c.finish()


if __name__ == "__main__":
    main()
