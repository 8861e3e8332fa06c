#!/usr/bin/env python3
"""Regression: Table 1 of the paper (Hopkins & Louge's sheared disks, e = 0.9, L/d = 83).

Runs examples/hopkins-louge at nu = 0.3, 0.5, 0.6 to steady state, averages the kinetic
and collisional stresses, normalises them by rho_p d^2 shear_rate^2 (rho_p = m/(pi d^2/4))
and compares with Hopkins & Louge (H&L) and the paper's own values. Fails if a normal
component differs from H&L by more than 7 %, a shear component by more than 10 %, or the
collisional/kinetic pressure ratio from Enskog's (1+e) nu g0 by more than 3 %; and if the
stresses at f = 0.02 and f = 0.01 (nu = 0.5) differ by more than 3 %.

  python3 tests/regression/table1.py [--strain 80] [--discard 20] [--write-doc doc/validation.md]
"""
import argparse
import concurrent.futures as cf
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_lmp  # noqa: E402

sys.path.insert(0, os.path.join(SOURCE, "examples", "hopkins-louge"))
from analyze import HL, NAMES, mean_stresses  # noqa: E402

E = 0.9
# the paper's own values (Table 1, 'Present simulations'); H&L's come from analyze.py
PAPER = {0.3: (1.673, -0.411, 1.381, 1.576, -0.379, 1.496),
         0.5: (1.302, -0.262, 1.141, 3.664, -1.012, 3.567),
         0.6: (1.361, -0.222, 1.196, 6.759, -1.951, 6.648)}


def g0(nu):
    return (1 - 7 * nu / 16) / (1 - nu) ** 2


def simulate(nu, f, strain, discard, seed, rule):
    with open(os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge")) as fh:
        deck = fh.read()
    tag = f"t1_{rule}_nu{nu}_f{f}"
    wd = os.path.join(os.getcwd(), tag)
    os.makedirs(wd, exist_ok=True)
    rc, out, _ = run_lmp(deck, variables={"nu": nu, "e": E, "Ld": 83, "f": f, "strain": strain,
                                          "seed": seed, "out": tag, "rule": rule}, workdir=wd, timeout=3000)
    if rc != 0:
        print(out[-3000:])
        raise RuntimeError(f"run {tag} failed with exit code {rc}")
    stats, samples = mean_stresses(os.path.join(wd, tag + ".stress.dat"), discard)
    means, errs = [m for m, _ in stats], [e for _, e in stats]
    overlap = [l for l in out.splitlines() if l.startswith("WETAGG chunk")][-1].split()
    return {"nu": nu, "f": f, "mean": means, "err": errs, "samples": samples,
            "dt": float(overlap[6]), "overlap": float(overlap[8]), "max_overlap": float(overlap[10])}


def pct(a, b):
    return 100.0 * (a - b) / abs(b)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--strain", type=float, default=float(os.environ.get("WETAGG_T1_STRAIN", 200)))
    ap.add_argument("--discard", type=float, default=20.0)
    ap.add_argument("--seed", type=int, default=4928459)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--rule", default="contact", choices=("contact", "overlap"))
    ap.add_argument("--report-only", action="store_true", help="print the table, assert nothing")
    ap.add_argument("--write-doc", default="")
    args = ap.parse_args()

    jobs = [(nu, 0.02) for nu in (0.3, 0.5, 0.6)] + [(0.5, 0.01)]
    with cf.ThreadPoolExecutor(args.jobs) as pool:
        futs = {j: pool.submit(simulate, j[0], j[1], args.strain, args.discard, args.seed, args.rule) for j in jobs}
        res = {j: f.result() for j, f in futs.items()}

    c = Checks()
    lines = ["| nu | component | WETAGG | +- | H&L | diff vs H&L | paper | diff vs paper |",
             "|----|----|----|----|----|----|----|----|"]
    for nu in (0.3, 0.5, 0.6):
        r = res[(nu, 0.02)]
        for k, name in enumerate(NAMES):
            ours, hl, pp = r["mean"][k], HL[nu][k], PAPER[nu][k]
            d = pct(ours, hl)
            tol = 10.0 if "t12" in name else 7.0
            lines.append(f"| {nu} | {name} | {ours:.3f} | {r['err'][k]:.3f} | {hl:.3f} | {d:+.1f} % | {pp:.3f} | {pct(ours, pp):+.1f} % |")
            c.check(abs(d) <= tol, f"nu={nu} {name}: {ours:.3f} +- {r['err'][k]:.3f} vs H&L {hl:.3f} ({d:+.1f} %, tolerance {tol:.0f} %)")
    enskog = ["| nu | coll/kin pressure | (1+e) nu g0 | diff |", "|----|----|----|----|"]
    for nu in (0.3, 0.5, 0.6):
        m = res[(nu, 0.02)]["mean"]
        ratio = (m[3] + m[5]) / (m[0] + m[2])
        theory = (1 + E) * nu * g0(nu)
        d = pct(ratio, theory)
        enskog.append(f"| {nu} | {ratio:.3f} | {theory:.3f} | {d:+.1f} % |")
        c.check(abs(d) <= 3.0, f"nu={nu}: collisional/kinetic pressure {ratio:.3f} vs Enskog {theory:.3f} ({d:+.1f} %, tolerance 3 %)")
    fcmp = ["| component | f = 0.02 | f = 0.01 | diff |", "|----|----|----|----|"]
    a, b = res[(0.5, 0.02)], res[(0.5, 0.01)]
    for k, name in enumerate(NAMES):
        d = pct(b["mean"][k], a["mean"][k])
        fcmp.append(f"| {name} | {a['mean'][k]:.3f} | {b['mean'][k]:.3f} | {d:+.1f} % |")
        c.check(abs(d) <= 3.0, f"nu=0.5 {name}: f=0.01 {b['mean'][k]:.3f} vs f=0.02 {a['mean'][k]:.3f} ({d:+.1f} %, tolerance 3 %)")
    runs = ["| nu | f | dt | mean overlap at detection | max overlap | samples |", "|----|----|----|----|----|----|"]
    for (nu, f), r in sorted(res.items()):
        runs.append(f"| {nu} | {f} | {r['dt']:.5f} | {r['overlap']:.4f} | {r['max_overlap']:.4f} | {r['samples']} |")
    report = "\n".join(["### Stresses (normalised by rho_p d^2 shear_rate^2)", "", *lines, "",
                        "### Enskog check", "", *enskog, "", "### Time-step independence (nu = 0.5)", "", *fcmp, "",
                        "### Runs", "", *runs, ""])
    print(report)
    if args.write_doc:
        with open(args.write_doc) as fh:
            doc = fh.read()
        begin, end = f"<!-- table1-{args.rule}:begin -->", f"<!-- table1-{args.rule}:end -->"
        head, rest = doc.split(begin)
        _, tail = rest.split(end)
        settings = (f"Rule {args.rule}; strain {args.strain:g} per run, first {args.discard:g} discarded, "
                    f"seed {args.seed}. Measured by `tests/regression/table1.py --rule {args.rule}`.\n\n")
        with open(args.write_doc, "w") as fh:
            fh.write(head + begin + "\n" + settings + report + end + tail)
    if args.report_only:
        print(f"report only: {c.failed} of {c.failed + c.passed} checks would fail")
        return
    c.finish()


if __name__ == "__main__":
    main()
