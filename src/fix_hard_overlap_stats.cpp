/* ----------------------------------------------------------------------
   WETAGG: fix hard/overlap/stats.

   Stock fix deform turns its rate into a fixed tilt increment per step when a run
   starts, so the time step may only change between runs. This fix therefore only
   measures: over the current run it accumulates the overlap at detection of fresh
   contacts and offers (vector element 6) the time step that brings its mean to the
   target fraction; an input deck applies it with 'timestep' between runs.
------------------------------------------------------------------------- */

#include "fix_hard_overlap_stats.h"

#include "error.h"
#include "force.h"
#include "pair_hard_overlap.h"
#include "update.h"
#include "utils.h"
#include "wetagg_output.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

enum { STEPS = 0, COLL_PER_STEP, FRESH_PER_STEP, MEAN_OVERLAP, MAX_OVERLAP, DT_TARGET, NVEC };

FixHardOverlapStats::FixHardOverlapStats(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), target(0.0), growth(2.0), pair(nullptr), nsteps(0), reduced_at(-1),
    nsteps_reduced(0)
{
  vector_flag = 1;
  size_vector = NVEC;
  global_freq = 1;
  extvector = 0;
  nevery = 1;

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "target") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix {} keyword target needs a value", style);
      target = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(target > 0.0 && target < 0.5))
        error->all(FLERR, "Fix {} target {} must lie in (0, 0.5): it is a fraction of the "
                   "contact distance", style, arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "growth") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix {} keyword growth needs a value", style);
      growth = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(growth > 1.0))
        error->all(FLERR, "Fix {} growth {} must be larger than 1", style, arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown fix {} keyword: {}", style, arg[iarg]);
    }
  }
}

int FixHardOverlapStats::setmask()
{
  return END_OF_STEP;
}

void FixHardOverlapStats::init()
{
  wetagg::keep_output_line_buffered(lmp);    // a log opened since the load too
  pair = dynamic_cast<PairHardOverlap *>(force->pair_match("hard/overlap", 1, 0));
  if (!pair) error->all(FLERR, "Fix {} requires pair style hard/overlap", style);
}

void FixHardOverlapStats::setup(int)
{
  nsteps = 0;
  local = wetagg::OverlapStats();
  reduced_at = -1;
}

void FixHardOverlapStats::end_of_step()
{
  local.merge(pair->step_stats());
  ++nsteps;
}

double FixHardOverlapStats::compute_vector(int n)
{
  if (reduced_at != update->ntimestep || nsteps_reduced != nsteps) {
    double sums[3] = {local.collisions, local.fresh, local.overlap_sum};
    double all[3];
    MPI_Allreduce(sums, all, 3, MPI_DOUBLE, MPI_SUM, world);
    total.collisions = all[0];
    total.fresh = all[1];
    total.overlap_sum = all[2];
    MPI_Allreduce(&local.overlap_max, &total.overlap_max, 1, MPI_DOUBLE, MPI_MAX, world);
    reduced_at = update->ntimestep;
    nsteps_reduced = nsteps;
  }
  const double steps = static_cast<double>(nsteps);
  switch (n) {
    case STEPS: return steps;
    case COLL_PER_STEP: return steps > 0 ? total.collisions / steps : 0.0;
    case FRESH_PER_STEP: return steps > 0 ? total.fresh / steps : 0.0;
    case MEAN_OVERLAP: return total.mean_overlap();
    case MAX_OVERLAP: return total.overlap_max;
    case DT_TARGET:
      // a cold start sees few, slow collisions and would suggest a far too large step
      return target > 0.0 ? MIN(total.dt_for_target(update->dt, target), growth * update->dt)
                          : update->dt;
    default: return 0.0;
  }
}
