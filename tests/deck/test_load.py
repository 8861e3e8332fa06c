"""The plugin loads into stock LAMMPS, registers its styles, and every failed load is loud."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, run_lmp  # noqa: E402

c = Checks()

rc, out, _ = run_lmp(PREAMBLE + "plugin list\n")
c.check(rc == 0, f"plugin loads (exit code {rc})")
c.check("hard/overlap" in out and "hard/overlap/stats" in out, "plugin list shows pair hard/overlap and fix hard/overlap/stats")
c.check("WETAGG 0.1.0 loaded" in out, "command wetagg reports the package")

# a plugin file that does not exist: LAMMPS only logs it, the deck's guard stops the run
rc, out, _ = run_lmp(PREAMBLE + "print 'SHOULD NOT RUN'\n", variables={"plugin": "/nonexistent/wetaggplugin.so"})
c.check(rc != 0 and "Unknown command" in out and "wetagg" in out and "SHOULD NOT RUN" not in out,
        f"missing plugin file fails loudly through the guard (exit code {rc})")

# a plugin built for another LAMMPS version is refused with a message naming both versions
wrong = os.environ.get("WETAGG_WRONG_PLUGIN", "")
c.check(os.path.exists(wrong), f"wrong-version test plugin exists ({wrong})")
rc, out, _ = run_lmp("plugin load ${plugin}\nprint 'SHOULD NOT RUN'\n", variables={"plugin": wrong})
c.check(rc != 0 and "compiled for LAMMPS" in out and "20000101" in out and "SHOULD NOT RUN" not in out,
        f"plugin for another LAMMPS version is refused (exit code {rc})")
c.finish()
