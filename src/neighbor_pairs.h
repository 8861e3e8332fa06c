/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: a view of a half neighbor list (radius-sized cutoffs, newton off) in LAMMPS's
   layout, whether LAMMPS built it or pair_style hard/overlap did (core/size_neighbors.h).
   Styles that walk the pairs take this view, so they need not know which one it is.
------------------------------------------------------------------------- */

#ifndef WETAGG_NEIGHBOR_PAIRS_H
#define WETAGG_NEIGHBOR_PAIRS_H

#include "core/size_neighbors.h"
#include "neigh_list.h"

namespace wetagg {

struct NeighborPairs {
  int inum = 0;
  int *ilist = nullptr, *numneigh = nullptr;
  int **firstneigh = nullptr;

  static NeighborPairs of(const LAMMPS_NS::NeighList *list)
  {
    return NeighborPairs{list->inum, list->ilist, list->numneigh, list->firstneigh};
  }
  static NeighborPairs of(SizeNeighborList &list)
  {
    return NeighborPairs{list.owned(), list.ilist(), list.numneigh(), list.firstneigh()};
  }
};

}    // namespace wetagg

#endif
