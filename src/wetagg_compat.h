/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: the one place for differences between LAMMPS versions.

   WETAGG_LAMMPS_VERSION is the numeric date (YYYYMMDD) of the LAMMPS tree the plugin
   is compiled against; CMake parses it from that tree's version.h. The API breaks that
   matter to us came with the 24 Mar 2022 feature release.
------------------------------------------------------------------------- */

#ifndef WETAGG_COMPAT_H
#define WETAGG_COMPAT_H

#include "comm.h"
#include "fix.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"

#ifndef WETAGG_LAMMPS_VERSION
#error "WETAGG_LAMMPS_VERSION must be defined by the build system"
#endif

#define WETAGG_NEW_NEIGHBOR_API (WETAGG_LAMMPS_VERSION >= 20220324)

namespace wetagg {
namespace compat {

  // Half neighbor list whose cutoff follows the particle radii (like the granular
  // styles), with newton off whatever the global setting: pairs with a ghost appear
  // on both ranks, so every rank updates its owned atoms and no impulse is lost.
  inline void request_size_newtoff_list(LAMMPS_NS::Neighbor *neighbor, LAMMPS_NS::Pair *pair,
                                        int instance_me)
  {
#if WETAGG_NEW_NEIGHBOR_API
    (void) instance_me;
    neighbor->add_request(pair, LAMMPS_NS::NeighConst::REQ_SIZE | LAMMPS_NS::NeighConst::REQ_NEWTON_OFF);
#else
    int irequest = neighbor->request(pair, instance_me);
    neighbor->requests[irequest]->size = 1;
    neighbor->requests[irequest]->newton = 2;
#endif
  }

  // The same list for a fix (fix binder/bridges: bridge formation on contact).
  inline void request_size_newtoff_list(LAMMPS_NS::Neighbor *neighbor, LAMMPS_NS::Fix *fix,
                                        int instance_me)
  {
#if WETAGG_NEW_NEIGHBOR_API
    (void) instance_me;
    neighbor->add_request(fix, LAMMPS_NS::NeighConst::REQ_SIZE | LAMMPS_NS::NeighConst::REQ_NEWTON_OFF);
#else
    int irequest = neighbor->request(fix, instance_me);
    neighbor->requests[irequest]->pair = 0;
    neighbor->requests[irequest]->fix = 1;
    neighbor->requests[irequest]->size = 1;
    neighbor->requests[irequest]->newton = 2;
#endif
  }

  // Forward and reverse communication of a fix's per-atom values ('size' values per atom;
  // at most the fix's comm_forward / comm_reverse). Both run whatever the newton setting.
  inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix, int size)
  {
#if WETAGG_LAMMPS_VERSION >= 20220324
    comm->forward_comm(fix, size);
#else
    comm->forward_comm_fix(fix, size);
#endif
  }

  inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix, int size)
  {
#if WETAGG_LAMMPS_VERSION >= 20220324
    comm->reverse_comm(fix, size);
#else
    comm->reverse_comm_fix(fix, size);
#endif
  }

  inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
  {
#if WETAGG_LAMMPS_VERSION >= 20220324
    comm->forward_comm(pair);
#else
    comm->forward_comm_pair(pair);
#endif
  }

}    // namespace compat
}    // namespace wetagg

#endif
