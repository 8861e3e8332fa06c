#include "fault_watch.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "output.h"
#include "thermo.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

void FaultWatch::check_atoms(const char *style)
{
  const int nlocal = atom->nlocal;
  double **x = atom->x, **v = atom->v;
  int bad = -1;
  for (int i = 0; i < nlocal && bad < 0; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(x[i][k]) || !std::isfinite(v[i][k])) {
        bad = i;
        break;
      }
  // one reduction answers both questions: is any atom bad, and how many are left
  bigint mine[2] = {bad >= 0 ? 1 : 0, nlocal}, all[2];
  MPI_Allreduce(mine, all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (all[0] > 0) {
    // the first rank with such an atom shares it, and every rank stops with the message
    int first = bad >= 0 ? comm->me : comm->nprocs, from = 0;
    MPI_Allreduce(&first, &from, 1, MPI_INT, MPI_MIN, world);
    double state[7] = {0, 0, 0, 0, 0, 0, 0};
    if (comm->me == from) {
      state[0] = static_cast<double>(atom->tag[bad]);
      for (int k = 0; k < 3; ++k) {
        state[1 + k] = x[bad][k];
        state[4 + k] = v[bad][k];
      }
    }
    MPI_Bcast(state, 7, MPI_DOUBLE, from, world);
    error->all(FLERR, "Pair style {}: atom {} has position ({}, {}, {}) and velocity ({}, {}, {}) "
               "on step {}: a non-finite value (check the time step, the masses and the other "
               "forces on it)", style, static_cast<tagint>(state[0]), state[1], state[2], state[3],
               state[4], state[5], state[6], update->ntimestep);
  }
  if (all[1] == atom->natoms) return;
  const int lost = output->thermo ? output->thermo->lostflag : Thermo::ERROR;
  if (lost == Thermo::IGNORE) return;

  // which atoms: every rank's IDs to rank 0 (only now, when something went wrong)
  int n = nlocal, total = 0;
  std::vector<int> counts(comm->nprocs), offsets(comm->nprocs);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  if (comm->me == 0)
    for (int p = 0; p < comm->nprocs; ++p) {
      offsets[p] = total;
      total += counts[p];
    }
  std::vector<tagint> ids(comm->me == 0 ? total : 0);
  MPI_Gatherv(atom->tag, n, MPI_LMP_TAGINT, ids.data(), counts.data(), offsets.data(),
              MPI_LMP_TAGINT, 0, world);
  std::string missing;    // only rank 0 prints an error or warning
  if (comm->me == 0) {
    std::sort(ids.begin(), ids.end());
    int listed = 0;
    tagint expect = 1;
    for (tagint id : ids) {
      for (; expect < id && listed < 10; ++expect, ++listed) missing += " " + std::to_string(expect);
      expect = id + 1;
    }
    for (; expect <= static_cast<tagint>(atom->natoms) && listed < 10; ++expect, ++listed)
      missing += " " + std::to_string(expect);
  }
  const std::string what = fmt::format("Pair style {}: {} of {} atoms lost on step {} (first IDs "
                                       "missing:{}); they left a non-periodic boundary or moved "
                                       "farther than the ghost cutoff in one step",
                                       style, atom->natoms - all[1], atom->natoms,
                                       update->ntimestep, missing);
  if (lost == Thermo::WARN) {
    if (comm->me == 0) error->warning(FLERR, what);
    atom->natoms = all[1];    // as LAMMPS's own 'lost warn': warned once, then the new count
    return;
  }
  error->all(FLERR, what);
}

void FaultWatch::largest(double mine, const tagint *pair, int count, double &value, tagint *ids, double *at) const
{
  struct {
    double value;
    int rank;
  } in = {mine, comm->me}, out;
  MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  value = out.value;
  for (int k = 0; k < count; ++k) ids[k] = pair[k];
  MPI_Bcast(ids, count, MPI_LMP_TAGINT, out.rank, world);
  if (at) MPI_Bcast(at, 3, MPI_DOUBLE, out.rank, world);
}

void FaultWatch::end_step(const char *style, double max_overlap, bool converged, double fastest,
                          int sweeps)
{
  double mine[2] = {deepest, worst}, all[2];
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_MAX, world);
  tagint ids[3];
  double value;
  last_deepest = all[0] > 0.0 ? all[0] : 0.0;
  if (max_overlap > 0.0 && all[0] > max_overlap) {
    ++deep_steps;
    if (overlap_warnings.take()) {    // on every rank: all of them take part in largest()
      double at[3] = {deep_at[0], deep_at[1], deep_at[2]};
      largest(deepest, deep_pair, 2, value, ids, at);
      if (comm->me == 0)
        error->warning(FLERR, "Pair style {}: atoms {} and {} overlap by {:.4g} of their contact "
                       "distance at ({:.6g}, {:.6g}, {:.6g}) on step {} (maxoverlap {}){}", style, ids[0],
                       ids[1], value, at[0], at[1], at[2], update->ntimestep, max_overlap,
                       overlap_warnings.tail("compute pair hard/overlap, element 6"));
    }
  }
  if (!converged) {
    if (solve_warnings.take()) {
      largest(worst, worst_pair, 3, value, ids);
      const std::string more = solve_warnings.tail("compute pair hard/overlap, element 5");
      const double relative = fastest > 0.0 ? value / fastest : value;
      if (comm->me == 0 && ids[2])
        error->warning(FLERR, "Pair style {}: contact solve cut short on step {}: its {} sweeps ran "
                       "out with atoms {} and {} still approaching at {:.3g} of the step's fastest "
                       "approach (raise 'sweeps'){}", style, update->ntimestep, sweeps, ids[0], ids[1],
                       relative, more);
      else if (comm->me == 0)
        error->warning(FLERR, "Pair style {}: contact solve not converged on step {} after {} "
                       "sweeps: atoms {} and {} miss their target by {:.3g} of the step's fastest "
                       "approach (raise 'sweeps'){}", style, update->ntimestep, sweeps, ids[0],
                       ids[1], relative, more);
    }
  }
}
