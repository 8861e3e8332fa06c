"""Every bad input gives an ERROR: naming the problem and a non-zero exit, never a crash."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, expect_error, run_lmp  # noqa: E402

c = Checks()



def with_pair(lines, atom_style="sphere", comm="comm_modify vel yes", ntypes=1, run="run 10"):
    return f"""{PREAMBLE}
units lj
dimension 2
atom_style {atom_style}
{comm}
region box block 0 10 0 10 -0.5 0.5
create_box {ntypes} box
create_atoms 1 random 20 1234 NULL
{lines}
fix 1 all nve
{run}
"""


expect_error(c, "pair_style with a stray argument", with_pair("pair_style hard/overlap 2.5\npair_coeff * * 0.5"),
             "Unknown pair style hard/overlap keyword '2.5'")
expect_error(c, "pair_style keyword without value", with_pair("pair_style hard/overlap sweeps\npair_coeff * * 0.5"),
             "keyword 'sweeps' needs a value")
expect_error(c, "pair_style unknown rule", with_pair("pair_style hard/overlap rule sticky\npair_coeff * * 0.5"),
             "rule 'sticky' is not 'contact' or 'overlap'")
expect_error(c, "pair_style sweeps below 1", with_pair("pair_style hard/overlap sweeps 0\npair_coeff * * 0.5"),
             "sweeps 0 must be at least 1")
expect_error(c, "pair_style tolerance out of range", with_pair("pair_style hard/overlap tolerance 2\npair_coeff * * 0.5"),
             "tolerance 2 must lie in (0,1)")
expect_error(c, "pair_style separate out of range", with_pair("pair_style hard/overlap separate 1.5\npair_coeff * * 0.5"),
             "separate 1.5 must lie in [0,1]")
expect_error(c, "pair_style separate without a binder", with_pair("pair_style hard/overlap separate 0.5\npair_coeff * * 0.5"),
             "acts on particles held by a fix binder/stokes, but there is none")
expect_error(c, "pair_style unknown network", with_pair("pair_style hard/overlap network all\npair_coeff * * 0.5"),
             "network 'all' is not 'whole' or 'layers'")
expect_error(c, "pair_style non-numeric sweeps", with_pair("pair_style hard/overlap sweeps many\npair_coeff * * 0.5"),
             "many")
expect_error(c, "pair_coeff with too few arguments", with_pair("pair_style hard/overlap\npair_coeff 1 1"),
             "expects 'I J e'")
expect_error(c, "pair_coeff with too many arguments", with_pair("pair_style hard/overlap\npair_coeff 1 1 0.5 0.1"),
             "expects 'I J e'")
expect_error(c, "restitution above 1", with_pair("pair_style hard/overlap\npair_coeff 1 1 1.5"),
             "restitution 1.5 is outside [0,1]")
expect_error(c, "restitution below 0", with_pair("pair_style hard/overlap\npair_coeff 1 1 -0.2"),
             "restitution -0.2 is outside [0,1]")
expect_error(c, "non-numeric restitution", with_pair("pair_style hard/overlap\npair_coeff 1 1 abc"),
             "abc")
expect_error(c, "type out of range", with_pair("pair_style hard/overlap\npair_coeff 1 3 0.5"),
             "3")
expect_error(c, "missing comm_modify vel yes", with_pair("pair_style hard/overlap\npair_coeff * * 0.5", comm=""),
             "comm_modify vel yes")
expect_error(c, "atom style without diameters", with_pair("mass * 1.0\npair_style hard/overlap\npair_coeff * * 0.5",
                                                         atom_style="atomic"),
             "atom_style sphere")
expect_error(c, "coefficient I,J missing (no mixing)",
             with_pair("pair_style hard/overlap\npair_coeff 1 1 0.5\npair_coeff 2 2 0.5", ntypes=2),
             "atom types 1 and 2 is not set")
expect_error(c, "coefficient I,I missing",
             with_pair("pair_style hard/overlap\npair_coeff 1 1 0.5", ntypes=2), "pair coeffs are not set")
expect_error(c, "unknown material in file",
             with_pair("pair_style hard/overlap\npair_coeff * * wetagg_table2.restitution granular glass", ntypes=2),
             "no restitution for materials 'granular' and 'glass'")
expect_error(c, "wrong number of material names",
             with_pair("pair_style hard/overlap\npair_coeff * * wetagg_table2.restitution granular", ntypes=2),
             "one material name per atom type")
expect_error(c, "missing restitution file",
             with_pair("pair_style hard/overlap\npair_coeff * * no_such_file.restitution granular"),
             "no_such_file.restitution")
expect_error(c, "stats fix without hard/overlap",
             with_pair("pair_style zero 1.0\npair_coeff * *\ncomm_modify vel yes\nfix s all hard/overlap/stats"),
             "requires pair style hard/overlap")
expect_error(c, "stats fix target out of range",
             with_pair("pair_style hard/overlap\npair_coeff * * 0.5\nfix s all hard/overlap/stats target 0.7"),
             "target 0.7 must lie in (0, 0.5)")
expect_error(c, "stats fix growth not above 1",
             with_pair("pair_style hard/overlap\npair_coeff * * 0.5\nfix s all hard/overlap/stats growth 1"),
             "growth 1 must be larger than 1")
expect_error(c, "stats fix unknown keyword",
             with_pair("pair_style hard/overlap\npair_coeff * * 0.5\nfix s all hard/overlap/stats goal 0.1"),
             "Unknown fix hard/overlap/stats keyword: goal")

# and the good file works: types mapped to materials
rc, out, _ = run_lmp(with_pair("pair_style hard/overlap\npair_coeff * * wetagg_table2.restitution granular agglomerate\n"
                               "set type 1 diameter 1.0", ntypes=2))
c.check(rc == 0, f"pair_coeff from the shipped potential file runs (exit {rc})")
c.finish()
