#include "wetagg_info.h"

#include "comm.h"
#include "error.h"
#include "utils.h"
#include "version.h"

using namespace LAMMPS_NS;

#ifndef WETAGG_VERSION
#define WETAGG_VERSION "unknown"
#endif

void WetaggInfo::command(int narg, char **arg)
{
  if (narg > 0)
    error->all(FLERR, "Command wetagg takes no arguments, got '{}'", arg[0]);
  if (comm->me == 0)
    utils::logmesg(lmp, "WETAGG {} loaded, built for LAMMPS {}: pair_style hard/overlap, "
                   "fix hard/overlap/stats, fix binder/stokes, fix binder/bridges, fix neighbor/shear, "
                   "fix recenter/shear, compute agglomerate, compute fragments\n", WETAGG_VERSION, LAMMPS_VERSION);
}
