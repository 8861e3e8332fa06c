#include "binder_capture.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "lees_edwards.h"
#include "neigh_list.h"
#include "utils.h"

using namespace LAMMPS_NS;

namespace wetagg {

int atoms_in_both(LAMMPS *lmp, int groupbit, int otherbit)
{
  const int *mask = lmp->atom->mask;
  int local = 0, all = 0;
  for (int i = 0; i < lmp->atom->nlocal; ++i)
    if ((mask[i] & groupbit) && (mask[i] & otherbit)) ++local;
  MPI_Allreduce(&local, &all, 1, MPI_INT, MPI_SUM, lmp->world);
  return all;
}

int parse_capture(LAMMPS *lmp, const char *style, int narg, char **arg, int iarg, CaptureRule &rule)
{
  if (iarg + 3 > narg)
    lmp->error->all(FLERR, "Fix {} keyword 'capture' needs two values: contacts and type", style);
  rule.contacts = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
  rule.type = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
  if (rule.contacts < 1)
    lmp->error->all(FLERR, "Fix {} capture contacts {} must be at least 1", style, arg[iarg + 1]);
  if (rule.type < 1 || rule.type > lmp->atom->ntypes)
    lmp->error->all(FLERR, "Fix {} capture type {} is not an atom type (1-{})", style, arg[iarg + 2],
                    lmp->atom->ntypes);
  return 3;
}

void count_wet_contacts(LAMMPS *lmp, const NeighborPairs &list, int groupbit, std::vector<int> &touching)
{
  const Atom *atom = lmp->atom;
  double **x = atom->x;
  const int *mask = atom->mask;
  const double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  touching.assign(nlocal, 0);
  for (int ii = 0; ii < list.inum; ++ii) {
    const int i = list.ilist[ii];
    const bool wet_i = mask[i] & groupbit;
    const int *jlist = list.firstneigh[i];
    for (int jj = 0; jj < list.numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      const bool wet_j = mask[j] & groupbit;
      if (wet_i == wet_j) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double contact = radius[i] + radius[j];
      if (dx * dx + dy * dy + dz * dz >= contact * contact) continue;
      if (!wet_i) ++touching[i];
      if (!wet_j && j < nlocal) ++touching[j];
    }
  }
}

int wet_atoms(LAMMPS *lmp, const std::vector<int> &touching, const CaptureRule &rule, int groupbit,
              int release, const double *centre)
{
  Atom *atom = lmp->atom;
  int *mask = atom->mask, *type = atom->type;
  int now = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (touching[i] < rule.contacts) continue;
    mask[i] = (mask[i] & ~release) | groupbit;
    type[i] = rule.type;
    // a dry atom's image flags count its trips round the box: give it those of the
    // group's side
    atom->image[i] = image_nearest(lmp->domain, atom->x[i], centre);
    ++now;
  }
  return now;
}

}    // namespace wetagg
