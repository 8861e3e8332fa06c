/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: fix neighbor/shear, neighbor-list rebuilds decided from displacements
   relative to the box's deformation (core/affine_skin.h), so that a sheared
   (Lees-Edwards) flow is not rebuilt every step. See doc/fix_neighbor_shear.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(neighbor/shear,FixNeighborShear);
// clang-format on
#else

#ifndef LMP_FIX_NEIGHBOR_SHEAR_H
#define LMP_FIX_NEIGHBOR_SHEAR_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixNeighborShear : public Fix {
 public:
  FixNeighborShear(class LAMMPS *, int, char **);
  ~FixNeighborShear() override;

  int setmask() override;
  void init() override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void post_integrate() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  int saved_build_once;        // the user's neigh_modify once setting, restored on unfix
  std::vector<double> xhold;   // owned positions at the last build (3 per atom)
  int nhold;                   // atoms held
  double hhold[6], lohold[3];  // box matrix (Voigt) and origin at the last build
  bigint forced;               // rebuilds this fix asked for
  bigint checks;               // steps checked
  double last_disp, last_stretch;

  void hold();
};

}    // namespace LAMMPS_NS

#endif
#endif
