#!/usr/bin/env python3
"""Benchmark (a report, not a test): scale. Sheared hard disks (2D, solid fraction 0.65) and
spheres (3D, 0.45) at 10^4-10^6 particles, granular alone and with a binder-held
agglomerate scaled with the box (the Table 2 proportions: diameter 0.161 of the box edge,
e = 0 inside, the paper's drag at St_def 0.018, recentring), on 1 and 2 ranks. Reports
particle-steps per second over a timed run after a short warm-up, the memory per particle
(largest resident set of each rank, summed, from /usr/bin/time -v, less an empty LAMMPS's),
strong scaling (same N on 1 and 2 ranks) and weak scaling (N per rank fixed), and LAMMPS's
own breakdown of where the time goes.

  python3 examples/bench/bench_scale.py [--largest 1000000] [--repeats 3] [--write-doc doc/performance.md]
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from bench import LMP, PLUGIN, report_table  # noqa: E402

MPIRUN = os.environ.get("WETAGG_MPIRUN", "mpirun")
TIME = "/usr/bin/time"


def deck(dim, n, agglomerate, steps, warm):
    """A deck for about n particles; 'steps' timed after 'warm' warm-up steps."""
    if dim == 2:
        a = math.sqrt(math.pi / (4 * 0.65))             # square lattice spacing, nu 0.65
        side = round(math.sqrt(n)) * a
        box = f"region box prism 0 {side} 0 {side} -0.5 0.5 0 0 0 units box"
        lat_g, lat_a, two_d = f"lattice sq {1 / a ** 2} origin 0.5 0.5 0", "lattice sq 1.0", "fix 2d all enforce2d"
        centre = f"{side / 2} {side / 2} 0"
        nua = math.pi / 4
    else:
        a = (math.pi / (6 * 0.45)) ** (1 / 3)          # simple cubic spacing, nu 0.45
        side = round(n ** (1 / 3)) * a
        box = f"region box prism 0 {side} 0 {side} 0 {side} 0 0 0 units box"
        lat_g, lat_a, two_d = f"lattice sc {1 / a ** 3} origin 0.5 0.5 0.5", "lattice sc 1.0", ""
        centre = f"{side / 2} {side / 2} {side / 2}"
        nua = math.pi / 6
    ra = 0.161 * side / 2
    beta = 1 + 0.5 * (1 - nua) / nua                   # the paper's eq. 14 with alpha 2
    if agglomerate:
        build = f"""region agg sphere {centre} {ra} side in units box
region outer sphere {centre} {ra + 0.5} side out units box
{lat_a} origin 0.5 0.5 {0 if dim == 2 else 0.5}
create_atoms 2 region agg
{lat_g}
create_atoms 1 region outer"""
        binder = f"""fix drag agg binder/stokes tau {0.018 / 18}
fix centre agg recenter/shear"""
    else:
        build = f"{lat_g}\ncreate_atoms 1 box"
        binder = ""
    return f"""plugin load {PLUGIN}
wetagg
units lj
dimension {dim}
atom_style sphere
boundary p p p
comm_modify vel yes
{box}
create_box 2 box
{build}
group gran type 1
group agg type 2
set group all diameter 1.0
set group gran mass 1.0
set group agg mass {beta}
pair_style hard/overlap sweeps 10000 tolerance 1e-4
pair_coeff 1 1 0.5
pair_coeff 2 2 0.0
pair_coeff 1 2 0.5
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
velocity gran create 0.09 4821 dist gaussian mom yes loop geom
velocity gran ramp vx 0.0 {side} y 0.0 {side} sum yes units box
velocity gran zero linear
fix move gran nve
{binder}
fix shear all deform 1 xy erate 1.0 remap v flip yes
{two_d}
timestep 0.02
thermo 1000
run {warm}
run {steps}
print "SCALE atoms $(atoms)"
"""


def run_case(dim, n, agglomerate, ranks, steps, wd):
    path = os.path.join(wd, f"in.scale-{dim}d-{n}-{int(agglomerate)}")
    with open(path, "w") as fh:
        fh.write(deck(dim, n, agglomerate, steps, 10 if n <= 100000 else 3))
    args = [TIME, "-v", LMP, "-in", path, "-log", "none"]
    if ranks > 1:
        args = [MPIRUN, "-np", str(ranks), "--oversubscribe"] + args
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    t0 = time.perf_counter()
    proc = subprocess.run(args, cwd=wd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - t0
    out = proc.stdout
    if proc.returncode != 0:
        sys.exit(out[-3000:] + f"\nrun failed: {' '.join(args)}")
    loops = re.findall(r"^Loop time of (\S+) on \d+ procs for (\d+) steps", out, re.M)
    loop, nsteps = float(loops[-1][0]), int(loops[-1][1])
    atoms = int(re.search(r"^SCALE atoms (\d+)", out, re.M).group(1))
    # one report per rank; if the ranks' reports interleave and one is lost, say so
    rss = re.findall(r"Maximum resident set size \(kbytes\): (\d+)", out)
    rss_kb = sum(int(x) for x in rss) if len(rss) == ranks else None
    # the last run's breakdown: Section | min | avg | max | %varavg | %total
    tail = out[out.rfind("MPI task timing breakdown"):]
    parts = {m.group(1): float(m.group(2)) for m in
             re.finditer(r"^(Pair|Neigh|Comm|Modify|Output|Other)\s*\|.*\|\s*([0-9.]+)\s*$", tail, re.M)}
    return {"atoms": atoms, "loop": loop, "steps": nsteps, "wall": wall, "rss_kb": rss_kb, "parts": parts,
            "rate": atoms * nsteps / loop}


def empty_rss(wd):
    path = os.path.join(wd, "in.empty")
    with open(path, "w") as fh:
        fh.write(f"plugin load {PLUGIN}\nunits lj\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n")
    out = subprocess.run([TIME, "-v", LMP, "-in", path, "-log", "none"], cwd=wd, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True).stdout
    return int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", out).group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--largest", type=int, default=1000000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--write-doc", default=None)
    args = ap.parse_args()
    wd = tempfile.mkdtemp(prefix="wetagg-scale-")
    base = empty_rss(wd)
    sizes2 = [n for n in (10000, 100000, 1000000) if n <= args.largest]
    sizes3 = [n for n in (100000, 1000000) if n <= args.largest]
    cases = [(2, n, False) for n in sizes2] + [(2, n, True) for n in sizes2] + [(3, n, False) for n in sizes3]
    # weak scaling: twice the 10^5 case on 2 ranks
    weak_cases = [(2, 2 * sizes2[1], False), (2, 2 * sizes2[1], True)] if len(sizes2) > 1 else []
    results = {}
    for dim, n, agg in cases + weak_cases:
        for ranks in ((2,) if (dim, n, agg) in weak_cases else (1, 2)):
            # the agglomerate's network solve grows faster than N (its iterations grow with
            # its size): fewer steps there
            # (by the size class, so the weak-scaling pair runs the same steps)
            size_class = 10 ** math.floor(math.log10(n))
            steps = max(5, min(200, int((2e6 if agg else 2e7) / size_class)))
            # the median of 'repeats' runs where one run is short, one run otherwise
            runs = [run_case(dim, n, agg, ranks, steps, wd)]
            while len(runs) < args.repeats and runs[0]["wall"] < 30.0:
                runs.append(run_case(dim, n, agg, ranks, steps, wd))
            runs.sort(key=lambda x: x["rate"])
            r = runs[len(runs) // 2]
            r["repeats"] = len(runs)
            results[(dim, n, agg, ranks)] = r
            print(f"{dim}D N={r['atoms']} agglomerate={agg} ranks={ranks}: {r['rate']:.3g} particle-steps/s, "
                  f"{r['steps']} steps in {r['loop']:.2f} s, RSS {(r['rss_kb'] or 0) / 1024:.0f} MB", flush=True)
    lines = [f"Empty LAMMPS with the plugin: {base / 1024:.0f} MB resident per rank.", "",
             "| case | particles | ranks | runs | particle-steps per second (median) | memory per particle (bytes) | "
             "Pair % | Neigh % | Comm % | Modify % | 2 ranks vs 1 (efficiency) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (dim, n, agg, ranks), r in sorted(results.items()):
        one = results.get((dim, n, agg, 1))
        # speed-up and efficiency of the same N on 2 ranks against 1
        strong = f"{r['rate'] / one['rate']:.2f} x ({r['rate'] / (2 * one['rate']):.0%})" if ranks == 2 and one else ""
        mem = f"{(r['rss_kb'] - ranks * base) * 1024 / r['atoms']:.0f}" if r["rss_kb"] else "n/a"
        p = r["parts"]
        lines.append(f"| {dim}D {'with agglomerate' if agg else 'granular'} | {r['atoms']} | {ranks} | {r['repeats']} | "
                     f"{r['rate']:.3g} | {mem} | {p.get('Pair', 0):.0f} | {p.get('Neigh', 0):.0f} | "
                     f"{p.get('Comm', 0):.0f} | {p.get('Modify', 0):.0f} | {strong} |")
    weak = []
    for agg in (False, True):
        one, two = results.get((2, sizes2[1] if len(sizes2) > 1 else 0, agg, 1)), \
            results.get((2, 2 * sizes2[1] if len(sizes2) > 1 else 0, agg, 2))
        if one and two:
            weak.append(f"2D {'with agglomerate' if agg else 'granular'}: {one['atoms']} particles on 1 rank, "
                        f"{two['atoms']} on 2: weak scaling efficiency {two['rate'] / (2 * one['rate']):.2f}")
    lines += [""] + weak
    report_table(lines, args.write_doc, "bench-scale")


if __name__ == "__main__":
    main()
