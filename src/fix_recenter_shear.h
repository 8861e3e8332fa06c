/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: fix recenter/shear, keeps a group's centre of mass at the box centre every
   step by moving the whole system, consistently with the Lees-Edwards flow of stock
   fix deform. See doc/fix_recenter_shear.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(recenter/shear,FixRecenterShear);
// clang-format on
#else

#ifndef LMP_FIX_RECENTER_SHEAR_H
#define LMP_FIX_RECENTER_SHEAR_H

#include "fix.h"

namespace LAMMPS_NS {

class FixRecenterShear : public Fix {
 public:
  FixRecenterShear(class LAMMPS *, int, char **);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  int boosted;          // velocities moved to the frame at rest at the box centre
  double shift[3];      // total displacement applied
  double last[3];       // displacement of the last step
  bigint last_step;     // step of the last recentring (-1: none); kept in restart files
  class FixFlipGuard *guard_before;    // pair hard/overlap's guard, if its end_of_step comes first

  void centre_frame();
  void recenter();
};

}    // namespace LAMMPS_NS

#endif
#endif
