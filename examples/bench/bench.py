#!/usr/bin/env python3
"""Benchmark (a report, not a test): the paper's granular phase, 10,000 disks at nu = 0.65,
e = 0.5, sheared for 100 strain units with pair_style hard/overlap (f = 0.02), against
stock LAMMPS soft spheres (pair gran/hooke) tuned to the same restitution and a 2 %
maximum overlap, in the same invocation, one core each. The hard run is timed twice,
interleaved: with the Table 1 deck's neighbor defaults (LAMMPS's rebuild check) and with
fix neighbor/shear, a 0.5 d skin and bins of the list cutoff (same physics, fewer rebuilds).

  python3 examples/bench/bench.py [--repeats 3] [--gran-warmup 30] [--gran-strain 5]
                                  [--write-doc doc/performance.md]

Soft-sphere parameters (linear spring-dashpot, meff = m/2, F = kn delta - meff gn v_n):
  zeta  = -ln e / sqrt(pi^2 + ln^2 e)                 damping ratio for restitution e
  v_ref = 2 sqrt(T)                                   rms normal impact speed of a 2D
                                                      Maxwellian at the hard-disk run's T
  kn    = meff (v_ref phi / (0.02 d))^2,  phi = exp(-zeta/sqrt(1-zeta^2) atan(sqrt(1-zeta^2)/zeta))
                                                      so a v_ref impact overlaps 2 % at most
  gn    = 2 zeta sqrt(kn/meff),  dt = t_c/50,  t_c = pi / (sqrt(kn/meff) sqrt(1-zeta^2))
The soft spheres start from the hard run's final state and are first sheared, untimed, for
--gran-warmup strain units (they heat up: their own steady state differs from the hard
disks'); the timed repeats start from that state and run --gran-strain units each, and the
soft-sphere stresses are taken over them (their first and second halves are both reported,
to show the state is steady). Costs are compared per unit strain.
"""
import argparse
import math
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "examples", "hopkins-louge"))
from analyze import COLUMNS, NAMES, NORM, mean_stresses  # noqa: E402

CACHE = os.environ.get("WETAGG_CACHE", os.path.expanduser("~/.cache/wetagg"))
LMP = os.environ.get("WETAGG_LMP", os.path.join(CACHE, "build-stable", "lmp"))
PLUGIN = os.environ.get("WETAGG_PLUGIN", os.path.join(SOURCE, "build-stable", "wetaggplugin.so"))
N, NU, E, F = 10000, 0.65, 0.5, 0.02


def run(args, cwd):
    t0 = time.perf_counter()
    proc = subprocess.run(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(proc.stdout[-3000:] + f"\nrun failed: {' '.join(args)}")
    return wall, proc.stdout


def write_between(path, name, report):
    """Replaces the text between <!-- NAME:begin --> and <!-- NAME:end --> in path."""
    with open(path) as fh:
        doc = fh.read()
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    head, rest = doc.split(begin)
    _, tail_doc = rest.split(end)
    with open(path, "w") as fh:
        fh.write(head + begin + "\n" + report + end + tail_doc)


def median_and_all(walls):
    """'median (each, each, ...)' of wall times, and the median."""
    med = statistics.median(walls)
    return f"{med:.2f} ({', '.join(f'{w:.2f}' for w in walls)})", med


def report_table(lines, write_doc, name):
    """Prints the table and, if asked, writes it into the doc between NAME markers."""
    report = "\n".join(lines) + "\n"
    print(report)
    if write_doc:
        write_between(write_doc, name, report)


def loop_steps(out):
    return sum(int(m.group(1)) for m in re.finditer(r"^Loop time of \S+ on \d+ procs for (\d+) steps", out, re.M))


# the hard run's neighbor settings: the Table 1 deck's defaults (LAMMPS's own rebuild check,
# which rebuilds every step in shear, skin 0.3 d, LAMMPS's bins of half the list cutoff), and
# the fastest measured in doc/performance.md ("Neighbor lists in shear"): fix neighbor/shear,
# skin 0.5 d, bins of the list cutoff. The physics is the same; the pairs come in another order.
# A third run has the deck's defaults with a solver budget that lets every step converge:
# at this density the default of 100 sweeps per step leaves nearly every step unconverged
# (doc/pair_hard_overlap.rst), so the first column is the speed of the default setting and
# this one the speed of a converged solve.
CONVERGED_SWEEPS = 1000
NEIGHBOR = {"hard": [], "tuned": ["-var", "rebuild", "shear", "-var", "skin", "0.5", "-var", "bins", "1.5"],
            "converged": ["-var", "sweeps", str(CONVERGED_SWEEPS)]}


def hard_run(wd, strain, final, setting="hard"):
    ld = math.sqrt(N * math.pi / 4 / NU)
    wall, out = run([LMP, "-in", os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge"),
                     "-log", "none", "-var", "plugin", PLUGIN, "-var", "nu", str(NU), "-var", "e", str(E),
                     "-var", "Ld", f"{ld:.6f}", "-var", "f", str(F), "-var", "strain", str(strain),
                     "-var", "out", setting, "-var", "save", "1" if final else "0", "-var", "final", "steady.data",
                     *NEIGHBOR[setting]], wd)
    steps = loop_steps(out)
    coll = 0.0
    # collisions per step of each chunk times that chunk's steps
    chunks = re.findall(r"^Loop time of \S+ on \d+ procs for (\d+) steps", out, re.M)
    cps = [float(x) for x in re.findall(r"collisions_per_step (\S+)", out)]
    for n, c in zip(chunks[1:], cps):
        coll += int(n) * c
    temps = [float(l.split()[3]) for l in out.splitlines()
             if re.match(r"^\s+\d+\s+\S+\s+\S+\s+\S+\s", l) and len(l.split()) == 10]
    return wall, steps, coll, temps, out


def steps_unconverged(out):
    """Steps whose contact solve did not converge (the deck's last line reports compute pair
    hard/overlap's count since the style was defined)."""
    found = re.findall(r"^WETAGG done .* unconverged_steps (\S+)", out, re.M)
    return int(float(found[-1])) if found else -1


def window_halves(path):
    """[(mean over the first half of the windows, over the second half)] for NAMES."""
    rows = [list(map(float, l.split())) for l in open(path) if l.strip() and not l.startswith("#")]
    half = len(rows) // 2
    if half == 0:
        return [(float("nan"), float("nan"))] * len(NAMES)
    return [(sum(r[col] for r in rows[:half]) * NORM / half, sum(r[col] for r in rows[half:2 * half]) * NORM / half)
            for col in COLUMNS]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--strain", type=float, default=100)
    ap.add_argument("--gran-strain", type=float, default=5.0)
    ap.add_argument("--gran-warmup", type=float, default=30.0)
    ap.add_argument("--workdir", default=os.path.join(os.getcwd(), "bench-run"))
    ap.add_argument("--write-doc", default="")
    a = ap.parse_args()
    os.makedirs(a.workdir, exist_ok=True)

    hard, tuned, conv = [], [], []
    for k in range(a.repeats):    # interleaved, so that a drift of the machine's speed hits all
        hard.append(hard_run(a.workdir, a.strain, k == 0))
        tuned.append(hard_run(a.workdir, a.strain, False, "tuned"))
        conv.append(hard_run(a.workdir, a.strain, False, "converged"))
    walls = [h[0] for h in hard]
    twalls = [h[0] for h in tuned]
    cwalls = [h[0] for h in conv]
    steps, coll = hard[0][1], hard[0][2]
    temps = hard[0][3]
    tail = temps[len(temps) // 5:]
    T = statistics.mean(tail)
    hard_stress, _ = mean_stresses(os.path.join(a.workdir, "hard.stress.dat"), discard=min(20.0, a.strain / 5))
    tuned_stress, _ = mean_stresses(os.path.join(a.workdir, "tuned.stress.dat"), discard=min(20.0, a.strain / 5))
    conv_stress, _ = mean_stresses(os.path.join(a.workdir, "converged.stress.dat"), discard=min(20.0, a.strain / 5))
    tsteps = tuned[0][1]
    csteps = conv[0][1]
    unconverged = [steps_unconverged(h[4]) for h in (hard[0], tuned[0], conv[0])]

    zeta = -math.log(E) / math.sqrt(math.pi ** 2 + math.log(E) ** 2)
    phi = math.exp(-zeta / math.sqrt(1 - zeta ** 2) * math.atan(math.sqrt(1 - zeta ** 2) / zeta))
    meff, vref = 0.5, 2 * math.sqrt(T)
    kn = meff * (vref * phi / 0.02) ** 2
    w0 = math.sqrt(kn / meff)
    gn = 2 * zeta * w0
    tc = math.pi / (w0 * math.sqrt(1 - zeta ** 2))
    dt = tc / 50

    def gran_run(data, strain, out, save=0):
        return run([LMP, "-in", os.path.join(HERE, "in.bench-gran"), "-log", "none",
                    "-var", "data", data, "-var", "kn", repr(kn), "-var", "gamman", repr(gn),
                    "-var", "dt", repr(dt), "-var", "strain", str(strain), "-var", "out", out,
                    "-var", "save", str(save)], a.workdir)

    warm_wall, _ = gran_run("steady.data", a.gran_warmup, "granwarm", save=1)
    gran = []
    for _ in range(a.repeats):
        wall, out = gran_run("granwarm.final.data", a.gran_strain, "gran")
        gran.append((wall, loop_steps(out)))
    gran_wall = statistics.median(g[0] for g in gran)
    gran_steps = gran[0][1]
    try:
        gran_stress, _ = mean_stresses(os.path.join(a.workdir, "gran.stress.dat"), discard=0, nblock=4)
    except ValueError:
        gran_stress = [(float("nan"), float("nan"))] * 6
    halves = window_halves(os.path.join(a.workdir, "gran.stress.dat"))

    hard_wall = statistics.median(walls)
    tuned_wall = statistics.median(twalls)
    conv_wall = statistics.median(cwalls)
    per_strain_hard = hard_wall / a.strain
    per_strain_tuned = tuned_wall / a.strain
    per_strain_conv = conv_wall / a.strain
    per_strain_gran = gran_wall / a.gran_strain
    paired = statistics.median(w / t for w, t in zip(walls, twalls))
    paired_conv = statistics.median(c / w for w, c in zip(walls, cwalls))
    rows = [
        "| | hard/overlap (WETAGG), deck defaults | hard/overlap, fix neighbor/shear | "
        f"hard/overlap, sweeps {CONVERGED_SWEEPS} | gran/hooke (stock) |",
        "|---|---|---|---|---|",
        f"| strain simulated | {a.strain:g} | {a.strain:g} | {a.strain:g} | {a.gran_strain:g} |",
        f"| wall time, median of {a.repeats} (s) | {hard_wall:.2f} ({', '.join('%.2f' % w for w in walls)}) | "
        f"{tuned_wall:.2f} ({', '.join('%.2f' % w for w in twalls)}) | "
        f"{conv_wall:.2f} ({', '.join('%.2f' % w for w in cwalls)}) | "
        f"{gran_wall:.2f} ({', '.join('%.2f' % g[0] for g in gran)}) |",
        f"| steps | {steps} | {tsteps} | {csteps} | {gran_steps} |",
        f"| steps per unit strain | {steps / a.strain:.0f} | {tsteps / a.strain:.0f} | {csteps / a.strain:.0f} | "
        f"{gran_steps / a.gran_strain:.0f} |",
        f"| steps with the solve unconverged | {unconverged[0]} | {unconverged[1]} | {unconverged[2]} | - |",
        f"| collisions (impulses) | {coll:.3g} | {tuned[0][2]:.3g} | {conv[0][2]:.3g} | - |",
        f"| particle-steps per second | {N * steps / hard_wall:.3g} | {N * tsteps / tuned_wall:.3g} | "
        f"{N * csteps / conv_wall:.3g} | {N * gran_steps / gran_wall:.3g} |",
        f"| wall time per unit strain (s) | {per_strain_hard:.4f} | {per_strain_tuned:.4f} | {per_strain_conv:.4f} | "
        f"{per_strain_gran:.4f} |",
        f"| speed ratio per unit strain | {per_strain_gran / per_strain_hard:.1f} x | "
        f"{per_strain_gran / per_strain_tuned:.1f} x | {per_strain_gran / per_strain_conv:.1f} x | 1 |",
    ]
    best = max(per_strain_gran / per_strain_hard, per_strain_gran / per_strain_tuned)
    params = (f"Steady granular temperature of the hard run T = {T:.4f} (shear rate 1, d = m = 1), "
              f"v_ref = {vref:.4f}; soft spheres: zeta = {zeta:.4f}, kn = {kn:.4g}, gamma_n = {gn:.4g}, "
              f"t_c = {tc:.4g}, dt = {dt:.4g}.")
    stress = ["| stress / (rho_p d^2 rate^2) | hard/overlap, deck defaults | hard/overlap, fix neighbor/shear "
              f"| hard/overlap, sweeps {CONVERGED_SWEEPS} | gran/hooke | gran/hooke, halves of its window |",
              "|---|---|---|---|---|---|"]
    for name, (m1, e1), (mt, et), (mc, ec), (m2, e2), (h1, h2) in zip(NAMES, hard_stress, tuned_stress, conv_stress,
                                                                      gran_stress, halves):
        stress.append(f"| {name} | {m1:.3f} +- {e1:.3f} | {mt:.3f} +- {et:.3f} | {mc:.3f} +- {ec:.3f} | "
                      f"{m2:.3f} +- {e2:.3f} | {h1:.3f} / {h2:.3f} |")
    targets = [f"- 100-strain run under 10 s on one core: {'met' if hard_wall < 10 else 'MISSED'} "
               f"({hard_wall:.2f} s median; the paper needed about 3 CPU hours on a MIPS R8000)",
               f"- at least 30 x faster per unit strain than gran/hooke in its steady state: "
               f"{'met' if best >= 30 else 'MISSED'} ({per_strain_gran / per_strain_hard:.1f} x with the deck's "
               f"defaults, {per_strain_gran / per_strain_tuned:.1f} x with fix neighbor/shear; the two hard runs' "
               f"paired ratio {paired:.2f})",
               f"- the same with every step's solve converged (sweeps {CONVERGED_SWEEPS}): "
               f"{'met' if per_strain_gran / per_strain_conv >= 30 else 'MISSED'} "
               f"({per_strain_gran / per_strain_conv:.1f} x; paired against the deck's defaults "
               f"{paired_conv:.2f} of their time)"]
    report = "\n".join(rows + ["", params, "", *stress, "",
                               f"Hard-disk stresses over strain 20-{a.strain:g}; soft-sphere stresses over its "
                               f"{a.gran_strain:g} timed strain units (4 blocks), after {a.gran_warmup:g} untimed "
                               f"strain units of warm-up from the hard run's state ({warm_wall:.1f} s).", "",
                               "Targets:", *targets, ""])
    print(report)
    if a.write_doc:
        write_between(a.write_doc, "bench", report)


if __name__ == "__main__":
    main()
