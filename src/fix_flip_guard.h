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
  void post_integrate() override;
  void end_of_step() override;

 protected:
  bool flip_due;     // a tilt is past half a box length: fix deform flips next step
  bigint ncrossed;   // atoms moved across a boundary here

  bool tilt_past_half() const;
  void cross(int i, int dim, int direction);
};

}    // namespace LAMMPS_NS

#endif
#endif
