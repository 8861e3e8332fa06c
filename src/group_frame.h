/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: the rigid-body frame of a LAMMPS group (core/rigid_frame.h) from its owned
   atoms' unwrapped positions and Lees-Edwards-continuous velocities, summed over all
   ranks. Shared by fix binder/stokes (its drag) and fix binder/bridges (its rotations).
------------------------------------------------------------------------- */

#ifndef WETAGG_GROUP_FRAME_H
#define WETAGG_GROUP_FRAME_H

#include "atom.h"
#include "core/rigid_frame.h"
#include "domain.h"
#include "lees_edwards.h"

#include <mpi.h>

namespace wetagg {

inline void group_rigid_frame(LAMMPS_NS::Atom *atom, LAMMPS_NS::Domain *domain, int groupbit,
                              MPI_Comm world, RigidFrame &frame)
{
  double **x = atom->x, **v = atom->v;
  const int *mask = atom->mask;
  const LAMMPS_NS::imageint *image = atom->image;
  frame.clear();
  double xu[3], off[3], vu[3];
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    domain->unmap(x[i], image[i], xu);
    image_velocity_offset(domain, image[i], off);
    for (int k = 0; k < 3; ++k) vu[k] = v[i][k] + off[k];
    frame.add(atom_mass(atom, i), xu, vu);
  }
  double all[RigidFrame::NSUMS];
  MPI_Allreduce(frame.sums(), all, RigidFrame::NSUMS, MPI_DOUBLE, MPI_SUM, world);
  for (int k = 0; k < RigidFrame::NSUMS; ++k) frame.sums()[k] = all[k];
  frame.solve(domain->dimension);
}

}    // namespace wetagg

#endif
