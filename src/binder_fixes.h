/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: which fixes hold particles by a binder (fix binder/stokes, fix binder/bridges).
   Their particles are not in free flight (pair hard/overlap) and move as bodies, not
   with the granular flow (WETAGG/FLIPGUARD).
------------------------------------------------------------------------- */

#ifndef WETAGG_BINDER_FIXES_H
#define WETAGG_BINDER_FIXES_H

#include "fix.h"

#include <cstring>

namespace wetagg {

inline bool is_binder_fix(const LAMMPS_NS::Fix *fix)
{
  return strcmp(fix->style, "binder/stokes") == 0 || strcmp(fix->style, "binder/bridges") == 0;
}

}    // namespace wetagg

#endif
