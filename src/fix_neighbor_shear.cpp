/* ----------------------------------------------------------------------
   WETAGG: fix neighbor/shear.

   Holds LAMMPS's own rebuild decision off (neigh_modify once yes, restored when the fix
   is deleted) and asks for a rebuild, through next_reneighbor as fix bond/break does,
   on the first step at which the lists might miss a pair: after the step's drift
   (post_integrate, the last moment before Neighbor::decide), with S the box's affine
   deformation since the last build and p each atom's displacement relative to it,
   when 2 max|p| > s_min(S) (rc + skin) - rc over all ranks (core/affine_skin.h).
   rc is the largest distance any list or ghost must cover: the largest neighbor cutoff
   or the user's ghost cutoff, less the skin. Box flips, restarts and other fixes that
   force rebuilds still do so.
------------------------------------------------------------------------- */

#include "fix_neighbor_shear.h"

#include "atom.h"
#include "comm.h"
#include "core/affine_skin.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "neighbor.h"
#include "update.h"
#include "wetagg_output.h"

#include <algorithm>
#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;

FixNeighborShear::FixNeighborShear(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), saved_build_once(-1), nhold(0), forced(0), checks(0), last_disp(0.0),
    last_stretch(1.0)
{
  if (narg > 3) error->all(FLERR, "Fix {} takes no arguments, got '{}'", style, arg[3]);
  if (igroup != 0)
    error->all(FLERR, "Fix {} decides rebuilds for all atoms: use group all, not {}", style,
               group->names[igroup]);
  force_reneighbor = 1;
  next_reneighbor = -1;
  nevery = 1;
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  for (double &v : hhold) v = 0.0;
  for (double &v : lohold) v = 0.0;
}

FixNeighborShear::~FixNeighborShear()
{
  // at the end of LAMMPS the neighbor class may already be gone (2026 deletes it first)
  if (neighbor && saved_build_once >= 0) neighbor->build_once = saved_build_once;
}

int FixNeighborShear::setmask()
{
  return POST_INTEGRATE | POST_NEIGHBOR;
}

void FixNeighborShear::init()
{
  wetagg::keep_output_line_buffered(lmp);    // a log opened since the load too
  if (neighbor->skin <= 0.0)
    error->all(FLERR, "Fix {} needs a positive neighbor skin, got {}", style, neighbor->skin);
  if (saved_build_once < 0) saved_build_once = neighbor->build_once;
  neighbor->build_once = 1;
}

void FixNeighborShear::hold()
{
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  xhold.resize(3 * static_cast<size_t>(nlocal));
  for (int i = 0; i < nlocal; ++i)
    for (int k = 0; k < 3; ++k) xhold[3 * i + k] = x[i][k];
  nhold = nlocal;
  for (int k = 0; k < 6; ++k) hhold[k] = domain->h[k];
  for (int k = 0; k < 3; ++k) lohold[k] = domain->boxlo[k];
}

void FixNeighborShear::setup_post_neighbor()
{
  hold();
}

void FixNeighborShear::post_neighbor()
{
  hold();
}

void FixNeighborShear::post_integrate()
{
  ++checks;
  double s[3][3];
  wetagg::deformation_since(domain->h, hhold, s);
  const double stretch = wetagg::smallest_stretch(s, domain->dimension);
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  // atoms added or removed without a rebuild: nothing to compare with, rebuild
  double local = nlocal == nhold ? 0.0 : INFINITY;
  for (int i = 0; i < nlocal && nlocal == nhold; ++i) {
    double p[3];
    wetagg::displacement_relative(s, x[i], domain->boxlo, &xhold[3 * i], lohold, p);
    if (domain->dimension == 2) p[2] = 0.0;
    local = std::max(local, p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  }
  double worst = 0.0;
  MPI_Allreduce(&local, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  last_disp = std::sqrt(worst);
  last_stretch = stretch;
  const double skin = neighbor->skin;
  const double rc = std::max(neighbor->cutneighmax, comm->cutghostuser) - skin;
  if (!wetagg::lists_still_valid(last_disp, stretch, rc, skin)) {
    next_reneighbor = update->ntimestep;
    ++forced;
  }
}

double FixNeighborShear::compute_vector(int n)
{
  switch (n) {
    case 0: return static_cast<double>(forced);
    case 1: return checks > 0 ? static_cast<double>(checks) / std::max<bigint>(forced, 1) : 0.0;
    case 2: return last_disp;
    case 3: return last_stretch;
    default: return 0.0;
  }
}

/* ----------------------------------------------------------------------
   Restart data (doubles): RESTART_MARKER, version, rebuilds asked for, steps checked, and
   the last check's displacement and stretch, so the counters go on. The positions held at
   the last build are not needed: every run, a restarted one too, starts with a build.
------------------------------------------------------------------------- */

static constexpr double RESTART_MARKER = -4.0e7;
static constexpr int RESTART_VERSION = 1;

void FixNeighborShear::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double list[6] = {RESTART_MARKER, RESTART_VERSION, static_cast<double>(forced),
                          static_cast<double>(checks), last_disp, last_stretch};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 6, fp);
}

void FixNeighborShear::restart(char *buf)
{
  const auto list = reinterpret_cast<double *>(buf);
  if (list[0] != RESTART_MARKER || list[1] != RESTART_VERSION)
    error->all(FLERR, "Fix {}: restart data of an unknown format ({} {}; this WETAGG writes "
               "{} {})", style, list[0], list[1], RESTART_MARKER, RESTART_VERSION);
  forced = static_cast<bigint>(list[2]);
  checks = static_cast<bigint>(list[3]);
  last_disp = list[4];
  last_stretch = list[5];
}
