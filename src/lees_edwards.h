/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: unwrapped positions and velocities of atoms in a (possibly Lees-Edwards
   sheared) periodic box. With fix deform ... remap v, an atom's periodic image k boxes
   up moves faster by k times the box's rate of change, so the velocity of the unwrapped
   atom (continuous across the boundary) adds the same image counts times h_rate.
------------------------------------------------------------------------- */

#ifndef WETAGG_LEES_EDWARDS_H
#define WETAGG_LEES_EDWARDS_H

#include "atom.h"
#include "domain.h"
#include "lmptype.h"

namespace wetagg {

// mass of atom i, per atom (atom_style sphere) or per type
inline double atom_mass(const LAMMPS_NS::Atom *atom, int i)
{
  return atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
}

// velocity offset of the unwrapped atom with image flags 'image'
inline void image_velocity_offset(const LAMMPS_NS::Domain *domain, LAMMPS_NS::imageint image,
                                  double *dv)
{
  dv[0] = dv[1] = dv[2] = 0.0;
  if (!domain->deform_vremap) return;
  const int xbox = (image & IMGMASK) - IMGMAX;
  const int ybox = (image >> IMGBITS & IMGMASK) - IMGMAX;
  const int zbox = (image >> IMG2BITS) - IMGMAX;
  const double *r = domain->h_rate;
  dv[0] = xbox * r[0] + ybox * r[5] + zbox * r[4];
  dv[1] = ybox * r[1] + zbox * r[3];
  dv[2] = zbox * r[2];
}

}    // namespace wetagg

#endif
