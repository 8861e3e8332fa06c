"""examples/bench/bench_neighbor_build.cpp: the benchmark of the per-step pair search runs,
reports its figures, and the list it times holds exactly the pairs that trying every pair
one by one finds (its --check) in the plane and in space, with and without a skin; a bad
option or value stops it with an ERROR naming it.

  python3 tests/tools/test_bench_neighbor_build.py /path/to/bench_neighbor_build   (seconds)"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import Checks  # noqa: E402

if len(sys.argv) != 2 or not os.path.isfile(sys.argv[1]):
    print("ERROR: give the bench_neighbor_build executable (built with the tests)")
    sys.exit(2)
BENCH = sys.argv[1]


def run(*args):
    p = subprocess.run([BENCH, *args], capture_output=True, text=True, timeout=100)
    return p.returncode, p.stdout + p.stderr


c = Checks()
for dim, n, skin in (("2", "3000", "0"), ("2", "3000", "0.3"), ("3", "1500", "0"), ("3", "1500", "0.3")):
    rc, out = run("--particles", n, "--dimension", dim, "--skin", skin, "--repeats", "3", "--check", "1")
    pairs = re.search(r"pairs (\d+), checksum ([0-9a-f]{16})", out)
    timed = re.search(r"build: median ([0-9.]+) us \(([0-9.]+) ns per particle\)", out)
    c.check(rc == 0 and pairs is not None and timed is not None and "check: the list holds every pair" in out,
            f"{dim}D, {n} particles, skin {skin}: figures reported, the list is every pair within the cutoff"
            + (f" ({pairs.group(1)} pairs)" if pairs else f"\n{out}"))
    if pairs:
        c.check(int(pairs.group(1)) > 0, f"{dim}D, skin {skin}: the configuration has pairs to find")
# the same configuration and list from the same seed (the checksum covers the pairs' order)
sums = [re.search(r"checksum (\w+)", run("--particles", "2000", "--repeats", "2")[1]) for _ in range(2)]
c.check(all(sums) and sums[0].group(1) == sums[1].group(1), "the same seed gives the same list, in the same order")
for args, needle in ((("--dimension", "4"), "--dimension 4"), (("--skin", "x"), "'x'"), (("--particles",), "needs a value")):
    rc, out = run(*args)
    c.check(rc != 0 and "ERROR:" in out and needle in out, f"bad input {' '.join(args)}: ERROR naming it ({out.splitlines()[0]})")
c.finish()
