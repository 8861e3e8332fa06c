/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: fix binder/stokes, Stokes drag of a viscous binder on the particles of a wet
   agglomerate relative to the agglomerate's rigid-body motion (Talu, Tardos & Khan,
   eq. 8-16). The fix integrates its group. See doc/fix_binder_stokes.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(binder/stokes,FixBinderStokes);
// clang-format on
#else

#ifndef LMP_FIX_BINDER_STOKES_H
#define LMP_FIX_BINDER_STOKES_H

#include "binder_capture.h"
#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixBinderStokes : public Fix {
 public:
  FixBinderStokes(class LAMMPS *, int, char **);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void end_of_step() override;
  void reset_dt() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  double tau;          // relaxation time, or 0 when taken from the viscosity
  double viscosity;    // binder viscosity, or 0 when tau is given
  double beta;         // mass enhancement already in the masses (for tau from viscosity)
  double dissipated;   // energy removed by the drag, this rank, since the fix was defined
  double rotations;    // integral of omega_z dt / 2 pi
  double omega_z;      // angular velocity of the last step
  double group_mass;
  wetagg::CaptureRule capture;    // dry atoms touching members join (binder_capture.h)
  int release_bits;        // group bits of the other integrators, cleared on capture
  double captured;         // atoms captured since the fix was defined
  double centre[3];        // group centre of mass (unwrapped) at the start of the step
  std::vector<int> touching;    // per owned atom: members it overlaps (capture)
  class PairHardOverlap *contact_list = nullptr;    // capture: whose neighbors() it reads (init)

  double relaxation_time(int i) const;
  int capture_dry_atoms();
};

}    // namespace LAMMPS_NS

#endif
#endif
