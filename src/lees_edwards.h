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

#include <cmath>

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

// a displacement d in box vectors (fractions of the box edges; h_inv, Voigt order)
inline void fractional_displacement(const LAMMPS_NS::Domain *domain, const double *d, double *frac)
{
  const double *hi = domain->h_inv;
  frac[0] = hi[0] * d[0] + hi[5] * d[1] + hi[4] * d[2];
  frac[1] = hi[1] * d[1] + hi[3] * d[2];
  frac[2] = hi[2] * d[2];
}

// image flags that put atom position x (in the box) at the periodic image nearest to ref
// (an unwrapped point) in box coordinates: used when an atom joins a cluster that is
// tracked in unwrapped coordinates
inline LAMMPS_NS::imageint image_nearest(const LAMMPS_NS::Domain *domain, const double *x,
                                         const double *ref)
{
  // the displacement ref - x in box vectors, rounded per periodic axis
  const double d[3] = {ref[0] - x[0], ref[1] - x[1], ref[2] - x[2]};
  double frac[3];
  fractional_displacement(domain, d, frac);
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  LAMMPS_NS::imageint n[3];
  for (int k = 0; k < 3; ++k)
    n[k] = static_cast<LAMMPS_NS::imageint>((periodic[k] ? std::lround(frac[k]) : 0) + IMGMAX);
  return (n[2] << IMG2BITS) | (n[1] << IMGBITS) | n[0];
}

}    // namespace wetagg

#endif
