"""The plugin loads into stock LAMMPS, registers its styles (failed loads: test_bad_inputs.py)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, run_lmp  # noqa: E402

c = Checks()

rc, out, _ = run_lmp(PREAMBLE + "plugin list\n")
c.check(rc == 0, f"plugin loads (exit code {rc})")
c.check("hard/overlap" in out and "hard/overlap/stats" in out, "plugin list shows pair hard/overlap and fix hard/overlap/stats")
c.check("WETAGG 0.1.0 loaded" in out, "command wetagg reports the package")

# failed loads (a missing file, a plugin built for another LAMMPS) must be loud:
# tests/deck/test_bad_inputs.py
c.finish()
