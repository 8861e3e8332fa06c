#include "fix_flip_guard.h"

#include "atom.h"
#include "domain.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;

FixFlipGuard::FixFlipGuard(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), flip_due(false), ncrossed(0)
{
  force_reneighbor = 1;
  next_reneighbor = -1;
  nevery = 1;
}

int FixFlipGuard::setmask()
{
  return POST_INTEGRATE | END_OF_STEP;
}

void FixFlipGuard::setup(int)
{
  flip_due = tilt_past_half();
}

// fix deform decides at the end of a step, from the tilt it has just set, to flip in
// the next one; looking one increment further covers this fix running before it
bool FixFlipGuard::tilt_past_half() const
{
  if (!domain->triclinic || !domain->deform_vremap) return false;
  const double dt = update->dt;
  const double tilt[3] = {domain->xy, domain->xz, domain->yz};
  const double rate[3] = {domain->h_rate[5], domain->h_rate[4], domain->h_rate[3]};
  const double length[3] = {domain->xprd, domain->xprd, domain->yprd};
  for (int k = 0; k < 3; ++k)
    if (std::fabs(tilt[k]) + std::fabs(rate[k] * dt) > 0.5 * length[k]) return true;
  return false;
}

void FixFlipGuard::end_of_step()
{
  flip_due = tilt_past_half();
}

// moves atom i by one box vector along dim (1 = y, 2 = z) with the Lees-Edwards
// velocity change, exactly as the periodic remap of a rebuild does
void FixFlipGuard::cross(int i, int dim, int direction)
{
  double *x = atom->x[i], *v = atom->v[i];
  const double *h = domain->h, *h_rate = domain->h_rate;
  // box vectors b = (xy, ly, 0), c = (xz, yz, lz); their rates likewise
  const double vec[2][3] = {{h[5], h[1], 0.0}, {h[4], h[3], h[2]}};
  const double rate[2][3] = {{h_rate[5], h_rate[1], 0.0}, {h_rate[4], h_rate[3], h_rate[2]}};
  for (int k = 0; k < 3; ++k) {
    x[k] += direction * vec[dim - 1][k];
    v[k] += direction * rate[dim - 1][k];
  }
  imageint &image = atom->image[i];
  const int shift = dim == 1 ? IMGBITS : IMG2BITS;
  imageint idim = (image >> shift) & IMGMASK;
  const imageint others = image ^ (idim << shift);
  idim = (idim - direction) & IMGMASK;    // moved up one box: image count down
  image = others | (idim << shift);
  ++ncrossed;
}

void FixFlipGuard::post_integrate()
{
  if (!flip_due) return;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  double lamda[3];
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & domain->deform_groupbit)) continue;
    for (int dim = 2; dim >= 1; --dim) {    // z first: crossing in z also shifts y
      if (dim == 2 && (domain->dimension == 2 || !domain->zperiodic)) continue;
      if (dim == 1 && !domain->yperiodic) continue;
      domain->x2lamda(x[i], lamda);
      if (lamda[dim] < 0.0)
        cross(i, dim, 1);
      else if (lamda[dim] >= 1.0)
        cross(i, dim, -1);
    }
  }
  // a flip rebuilds the lists on this step anyway; make sure of it (on every rank: the
  // decision to rebuild must be the same everywhere, and flip_due is)
  next_reneighbor = update->ntimestep;
}
