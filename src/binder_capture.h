/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: capture of dry atoms by a binder (keyword 'capture N TYPE' of fix binder/stokes
   and fix binder/bridges; not in the paper, which mentions it without a rule). After a
   step's collisions, an atom outside the binder's group that overlaps at least N members
   is wetted: it joins the group, takes TYPE (so the pair coefficients of binder pairs
   apply to it) and leaves the groups of the integrators that move none of the binder's
   atoms (the granular phase's), keeping its position, velocity and mass.
------------------------------------------------------------------------- */

#ifndef WETAGG_BINDER_CAPTURE_H
#define WETAGG_BINDER_CAPTURE_H

#include "neighbor_pairs.h"
#include "pointers.h"

#include <vector>

namespace wetagg {

struct CaptureRule {
  int contacts = 0;    // overlapped members needed (0: no capture)
  int type = 0;        // the type a captured atom takes
  bool on() const { return contacts > 0; }
};

// Atoms in both groups (bit masks), summed over all ranks: which integrators move a binder's
// atoms (the dry phase's move none of them; a captured atom leaves those).
int atoms_in_both(LAMMPS_NS::LAMMPS *lmp, int groupbit, int otherbit);

// Reads "capture N TYPE" starting at arg[iarg] (== "capture"); errors name the bad value.
// Returns the number of arguments used (3).
int parse_capture(LAMMPS_NS::LAMMPS *lmp, const char *style, int narg, char **arg, int iarg,
                  CaptureRule &rule);

// Per owned atom outside the group (groupbit): the group atoms it overlaps, over a newton-off
// list (a pair with a ghost is also listed by the ghost's owner, so each owned end is
// counted once). Group members get 0.
void count_wet_contacts(LAMMPS_NS::LAMMPS *lmp, const NeighborPairs &list, int groupbit,
                        std::vector<int> &touching);

// Wets the owned atoms with touching >= rule.contacts: mask (release bits cleared, groupbit
// set), type, and image flags that put the atom at the periodic image nearest to 'centre'
// (the group's unwrapped centre, so the group stays compact in unwrapped coordinates).
// Returns how many were wetted on this process.
int wet_atoms(LAMMPS_NS::LAMMPS *lmp, const std::vector<int> &touching, const CaptureRule &rule,
              int groupbit, int release, const double *centre);

}    // namespace wetagg

#endif
