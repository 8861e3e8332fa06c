/* ----------------------------------------------------------------------
   WETAGG: fix hard/overlap/stats.

   Stock fix deform turns its rate into a fixed tilt increment per step when a run
   starts, so the time step may only change between runs. This fix therefore only
   measures: over the current run it accumulates the overlap at detection of fresh
   contacts and offers (vector element 6) the time step that brings its mean to the
   target fraction; an input deck applies it with 'timestep' between runs.
------------------------------------------------------------------------- */

#include "fix_hard_overlap_stats.h"

#include "comm.h"
#include "error.h"
#include "force.h"
#include "pair_hard_overlap.h"
#include "update.h"
#include "utils.h"
#include "wetagg_output.h"

#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

enum { STEPS = 0, COLL_PER_STEP, FRESH_PER_STEP, MEAN_OVERLAP, MAX_OVERLAP, DT_TARGET, NVEC };

FixHardOverlapStats::FixHardOverlapStats(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), target(0.0), growth(2.0), pair(nullptr), nsteps(0), reduced_at(-1),
    nsteps_reduced(0), resume(false), resume_step(-1), resume_nsteps(0)
{
  restart_global = 1;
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
  // the run a mid-run restart file was written in goes on: keep its sums
  if (resume && resume_step == update->ntimestep) {
    nsteps = resume_nsteps;
    local = resume_local;
  }
  resume = false;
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

/* ----------------------------------------------------------------------
   Restart data: the sums of the current run, per rank, so that a run continued from a
   file written during it (restart command) reports what the uninterrupted run reports.
   A file written between runs (write_restart) marks them as finished: the next run
   starts from zero, as it would in the same process. Doubles:
     RESTART_MARKER, version, step, written during a run (0/1), steps, ranks,
     then per rank: collisions, fresh, overlap sum, largest overlap
------------------------------------------------------------------------- */

static constexpr double RESTART_MARKER = -8.0e7;    // no old format: checked to reject others
static constexpr int RESTART_VERSION = 1;
static constexpr int RESTART_HEAD = 6;

void FixHardOverlapStats::write_restart(FILE *fp)
{
  const int nprocs = comm->nprocs;
  const double mine[4] = {local.collisions, local.fresh, local.overlap_sum, local.overlap_max};
  std::vector<double> list(RESTART_HEAD + 4 * static_cast<size_t>(nprocs));
  MPI_Gather(mine, 4, MPI_DOUBLE, list.data() + RESTART_HEAD, 4, MPI_DOUBLE, 0, world);
  if (comm->me != 0) return;
  list[0] = RESTART_MARKER;
  list[1] = RESTART_VERSION;
  list[2] = static_cast<double>(update->ntimestep);
  list[3] = update->whichflag != 0 ? 1.0 : 0.0;    // between runs whichflag is 0
  list[4] = static_cast<double>(nsteps);
  list[5] = nprocs;
  const int size = static_cast<int>(list.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixHardOverlapStats::restart(char *buf)
{
  const auto list = reinterpret_cast<double *>(buf);
  if (list[0] != RESTART_MARKER || list[1] != RESTART_VERSION)
    error->all(FLERR, "Fix {}: restart data of another format ({} {}; this WETAGG writes {} {})",
               style, list[0], list[1], RESTART_MARKER, RESTART_VERSION);
  resume = list[3] != 0.0;
  resume_step = static_cast<bigint>(list[2]);
  resume_nsteps = static_cast<bigint>(list[4]);
  const int written_on = static_cast<int>(list[5]);
  const double *sums = list + RESTART_HEAD;
  resume_local = wetagg::OverlapStats();
  if (written_on == comm->nprocs) {
    // each rank its own sums: the totals are then reduced exactly as in the uninterrupted run
    const double *m = sums + 4 * comm->me;
    resume_local.collisions = m[0];
    resume_local.fresh = m[1];
    resume_local.overlap_sum = m[2];
    resume_local.overlap_max = m[3];
  } else if (comm->me == 0) {
    // other rank count: the totals on rank 0 (the sums then differ in the last bits)
    for (int p = 0; p < written_on; ++p) {
      wetagg::OverlapStats s;
      s.collisions = sums[4 * p];
      s.fresh = sums[4 * p + 1];
      s.overlap_sum = sums[4 * p + 2];
      s.overlap_max = sums[4 * p + 3];
      resume_local.merge(s);
    }
  }
}
