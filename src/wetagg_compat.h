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

#include <type_traits>

#ifndef WETAGG_LAMMPS_VERSION
#error "WETAGG_LAMMPS_VERSION must be defined by the build system"
#endif

#define WETAGG_NEW_NEIGHBOR_API (WETAGG_LAMMPS_VERSION >= 20220324)

namespace wetagg {
namespace compat {

  // Half neighbor list whose cutoff follows the particle radii (like the granular
  // styles), with newton off whatever the global setting: pairs with a ghost appear
  // on both ranks, so every rank updates its owned atoms and no impulse is lost. For the
  // pair style (collisions) and for a fix (fix binder/bridges: formation on contact).
  template <class Requestor>
  inline void request_size_newtoff_list(LAMMPS_NS::Neighbor *neighbor, Requestor *requestor,
                                        int instance_me)
  {
    static_assert(std::is_base_of<LAMMPS_NS::Pair, Requestor>::value ||
                      std::is_base_of<LAMMPS_NS::Fix, Requestor>::value,
                  "neighbor lists are requested by a pair style or a fix");
#if WETAGG_NEW_NEIGHBOR_API
    (void) instance_me;
    neighbor->add_request(requestor, LAMMPS_NS::NeighConst::REQ_SIZE | LAMMPS_NS::NeighConst::REQ_NEWTON_OFF);
#else
    // request() may reallocate the requests array: index it only afterwards
    const int irequest = neighbor->request(requestor, instance_me);
    LAMMPS_NS::NeighRequest *request = neighbor->requests[irequest];
    if (std::is_base_of<LAMMPS_NS::Fix, Requestor>::value) {
      request->pair = 0;
      request->fix = 1;
    }
    request->size = 1;
    request->newton = 2;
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
