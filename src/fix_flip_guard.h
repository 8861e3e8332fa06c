/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: internal fix WETAGG/FLIPGUARD, created by pair_style hard/overlap.

   When fix deform flips a tilted box it puts every atom that lies outside the new box
   back in with Domain::remap() (in its pre_exchange, before the periodic remap of the
   neighbor-list rebuild). In LAMMPS 29 Sep 2021 that remap moves an atom by a box
   vector without the Lees-Edwards velocity change that 'remap v' requires, so an atom
   that crossed the y (or z) boundary since the last rebuild keeps a velocity off by the
   full shear velocity shear_rate x Ly, and its next collision blows up the granular
   temperature. On a step where a flip is due, this fix does that periodic crossing
   itself just after the drift (post_integrate, before fix deform's pre_exchange),
   with the velocity change, as the rebuild's own remap would; a rebuild follows on
   that step anyway. Newer LAMMPS remaps velocities in the flip too; then the fix finds
   nothing to do.

   Time-step changes between runs. Fix deform sets the box of step n at the end of step n,
   so during step n+1 the atoms are at t(n+1) but the periodic images still sit in the box
   of t(n): the images lag the deformation by h_rate x dt. With a constant dt that is a
   constant offset (a Lees-Edwards condition with a shifted time origin). When dt changes
   between runs, the offset changes by h_rate x (dt_new - dt_old) at once, and pairs across
   the sheared boundary jump by that much relative to each other (ly x shear rate x the
   change of dt: up to a particle diameter while a set-point loop is still growing dt). In
   the setup of a run with a new dt, this fix moves every atom of the deformed group by the
   affine map of that change about the box centre, so the images and the atoms near them
   keep their relative positions (what is left is the same affine strain, shear rate x the
   change of dt, everywhere: a pair d apart moves by that times d). Particles held by a
   binder (fix binder/stokes, binder/bridges) move as a body, by the map at their group's
   centre of mass: the correction must not shear an agglomerate. The dt of the last run
   is kept in restart files.
   Atoms left outside the box at the end of a run. An atom can leave the box after the
   periodic remap of a step's rebuild (pair hard/overlap's contact rule moves atoms after it,
   and a step need not rebuild); an uninterrupted run puts it back at the next step's
   rebuild, in the box of the step before, so that it joins the images' lag. Between runs,
   LAMMPS puts it back (in the next run's setup, or in write_restart and write_data) in the
   current box, without the lag: an atom crossing the sheared boundary then lands h_rate x
   dt (a step of the shear, ly x shear rate x dt: about 4.6 particle diameters in the dense
   granular deck) off its neighbours across it, often deep inside one of them. At the end
   of a run on a sheared box this fix does that crossing itself, by the box vector less its
   lag (h_rate x dt) and with the velocity change of 'remap v': after the next drift the
   atom is where the uninterrupted run would have it. It does the same at the end of a step
   on which LAMMPS writes a restart file ('restart N'): the file would hold such an atom
   (fix recenter/shear moves atoms after the rebuild, so an atom near the boundary is
   outside whenever a step ends) with its coordinates wrapped but neither its image flag nor
   its velocity changed, and the lists are rebuilt on the next step.
   Reproducible runs on 3 or more ranks: fix deform's flip and load balancing migrate atoms
   with Irregular, which appends what a rank receives in the order the messages arrive; right
   after a flip or a fix balance's step (this fix's pre_exchange follows theirs, being made
   later, at the pair style's init), and at the start of each run, the owned atoms are put in
   an order of their positions and IDs alone.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(WETAGG/FLIPGUARD,FixFlipGuard);
// clang-format on
#else

#ifndef LMP_FIX_FLIP_GUARD_H
#define LMP_FIX_FLIP_GUARD_H

#include "fix.h"

namespace LAMMPS_NS {

class FixFlipGuard : public Fix {
 public:
  FixFlipGuard(class LAMMPS *, int, char **);
  int setmask() override;
  void setup(int) override;
  void setup_pre_exchange() override;
  void post_integrate() override;
  void pre_exchange() override;
  void end_of_step() override;
  // on a step that writes a restart file: the atoms outside the box put back in (see
  // end_of_step); also called by a fix that moves atoms at end_of_step after this one
  void put_in_for_restart();
  void post_run() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  bool flip_due;     // a tilt is past half a box length: fix deform flips next step
  double last_dt;    // time step of the last run set up (0: none yet)

  bool tilt_past_half() const;
  bool sheared_box() const;
  void cross(int i, int dim, int direction, double lag);
  void put_back_in(int lowest, double lag);
  bool balancing_now() const;
  void put_in_fixed_order();
  void follow_image_lag(double change_of_dt);
};

}    // namespace LAMMPS_NS

#endif
#endif
