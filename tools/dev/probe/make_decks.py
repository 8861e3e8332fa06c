#!/usr/bin/env python3
"""Development probes of session 16 (doc/validation.md, "Session 16"), not part of the package.
Writes three variants of examples/agglomerate/in.agglomerate into the current directory:

  in.press   the granular disks' summed pair virial (compute stress/atom on group gran) and
             the temperature, as running averages printed after every strain unit
             ("PRESSNOW step time sxx syy sxy T"); window averages: window_stress.py
  in.radial  the same, plus a dump of every disk's virial every 10 steps (stress.dump) for
             radial_stress.py (the granular stress in shells around the agglomerate)
  in.switch  -var strain N units with the paper's drag, then -var post M units with viscous
             bridges (formed between disks closer than -var form diameters, default 0.01;
             speculative yes), printing "SWITCH pre ..." and "SWITCH post j ... E ..."

  python3 tools/dev/probe/make_decks.py && lmp -in in.press -var plugin ... -var f 0.01 ...
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
DECK = open(os.path.join(HERE, "..", "..", "..", "examples", "agglomerate", "in.agglomerate")).read()
PROGRESS = '  print        "WETAGG progress ${i} of ${nchunks} strain $(time:%.5g)"'
STRESS = ("compute        sg gran stress/atom NULL pair\n"
          "compute        sgr gran reduce sum c_sg[1] c_sg[2] c_sg[4]\n"
          "fix            pavg all ave/time 1 1 1 c_sgr[1] c_sgr[2] c_sgr[3] c_tdef ave running\n")
NOW = '\n  print        "PRESSNOW $(step) $(time:%.6g) $(f_pavg[1]:%.8g) $(f_pavg[2]:%.8g) $(f_pavg[3]:%.8g) $(f_pavg[4]:%.8g)"'
COLL = "compute        coll all pair hard/overlap\n"


def press(dump=False):
    extra = "dump           sd all custom 10 stress.dump id type xs ys c_sg[1] c_sg[2] c_sg[4]\ndump_modify    sd sort id\n" if dump else ""
    return DECK.replace(COLL, COLL + STRESS + extra, 1).replace(PROGRESS, PROGRESS + NOW, 1)


def switch():
    s = DECK.replace('if "${binder} != rigid" then "atom_modify map array"', "atom_modify map array", 1)
    s = s.replace("variable plugin  index wetaggplugin.so",
                  "variable plugin  index wetaggplugin.so\nvariable post    index 5\nvariable form    index 0.01", 1)
    s = s[:s.index('print          "WETAGG done time')]
    return s + '''
print          "SWITCH pre time $(time:%.8g) E $(c_shape[2]:%.8g) step $(step)"
unfix          shapeout
unfix          drag
fix            aggmove agg nve/sphere disc
fix            bridges agg binder/bridges law constant tau ${tau} form $(v_form*v_dp) speculative yes
variable       rotations equal f_bridges[7]
variable       j loop ${post}
label          chunk2
  run          $(ceil(1.0/dt))
  print        "SWITCH post ${j} time $(time:%.8g) E $(c_shape[2]:%.8g) bridges $(f_bridges[1])"
  timestep     $(f_stats[6])
next           j
jump           SELF chunk2
'''


for name, text in (("in.press", press()), ("in.radial", press(dump=True)), ("in.switch", switch())):
    assert "PRESSNOW" in text or "SWITCH" in text
    open(name, "w").write(text)
    print("wrote", name)
