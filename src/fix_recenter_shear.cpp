/* ----------------------------------------------------------------------
   WETAGG: fix recenter/shear.

   Frame. In LAMMPS's Lees-Edwards convention (fix deform ... remap v, compute
   temp/deform) the streaming velocity is zero at the bottom of the box, so the box
   centre, where the agglomerate is to be held, streams at rate x Ly/2; holding it there
   would move every atom by that much per unit time and rebuild neighbor lists all the
   time. At its first setup the fix therefore moves the system's velocities, once, to the
   frame at rest at the box centre (vx -= rate x (y_c - ylo), a Galilean change that alters
   no peculiar velocity) and sets the box's streaming velocity at its bottom
   (domain->h_ratelo[0] = -rate x Ly/2) so compute temp/deform and the pressure computes
   subtract the same profile as before. After that the group only moves with its own
   peculiar motion and the shifts are small.

   Recentring. At the end of every step (end_of_step: after the collisions, whose position
   corrections move granular atoms, so that output of the step sees the group exactly at
   the centre) the group's unwrapped centre of mass is computed and every atom moved
   by d = centre - com; a vertical part d_y also changes every x velocity by rate x d_y,
   so the peculiar velocities, and with them the stresses and temperatures, are unchanged,
   and so is the total peculiar momentum.
------------------------------------------------------------------------- */

#include "fix_recenter_shear.h"

#include "atom.h"
#include "comm.h"
#include "core/shear_frame.h"
#include "domain.h"
#include "error.h"
#include "fix_flip_guard.h"
#include "group.h"
#include "lees_edwards.h"
#include "modify.h"
#include "update.h"
#include "wetagg_output.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;

FixRecenterShear::FixRecenterShear(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), boosted(0), shift{0, 0, 0}, last{0, 0, 0}, last_step(-1), guard_before(nullptr)
{
  if (narg != 3)
    error->all(FLERR, "Fix {} takes no arguments after the group, got '{}'", style, arg[3]);
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  dynamic_group_allow = 1;
}

int FixRecenterShear::setmask()
{
  return END_OF_STEP;
}

void FixRecenterShear::init()
{
  wetagg::keep_output_line_buffered(lmp);    // a log opened since the load too
  if (!domain->triclinic || !domain->deform_vremap)
    error->all(FLERR, "Fix {} needs a Lees-Edwards box: a triclinic box sheared by fix deform "
               "with 'remap v' (for a box at rest use fix recenter)", style);
  if (!domain->xperiodic || !domain->yperiodic)
    error->all(FLERR, "Fix {} needs a box periodic in x and y", style);
  const double *r = domain->h_rate;
  if (r[0] != 0.0 || r[1] != 0.0 || r[2] != 0.0 || r[3] != 0.0 || r[4] != 0.0)
    error->all(FLERR, "Fix {} supports simple shear by the xy tilt only (fix deform xy erate); "
               "this box also changes its lengths or its xz/yz tilts", style);
  // pair hard/overlap's WETAGG/FLIPGUARD puts atoms outside the box back in at the end
  // of a step that writes a restart file; made at the pair style's first run, it comes
  // before this fix if this fix was defined after that run, and then this fix asks it again
  // after its own move (see end_of_step)
  const int guard = modify->find_fix("WETAGG_FLIPGUARD");
  guard_before = guard >= 0 && guard < modify->find_fix(id) ? dynamic_cast<FixFlipGuard *>(modify->fix[guard])
                                                            : nullptr;
  // a dynamic group is only filled at setup: recenter() checks it then
  if (!group->dynamic[igroup] && group->count(igroup) == 0)
    error->all(FLERR, "Fix {} group {} is empty", style, group->names[igroup]);
}

void FixRecenterShear::setup(int)
{
  centre_frame();
  // a run that starts where the last recentring was done (next run, or a restart written
  // then) finds the group centred: recentring again would only move it by the round-off
  // of its centre of mass, which an uninterrupted run does not do
  if (last_step != update->ntimestep) recenter();
}

void FixRecenterShear::centre_frame()
{
  const double rate_ly = domain->h_rate[5];    // d(xy)/dt = shear rate x Ly
  if (!boosted) {
    // velocity of LAMMPS's streaming profile at the box centre
    const double ucentre = 0.5 * rate_ly + domain->h_ratelo[0];
    double **v = atom->v;
    for (int i = 0; i < atom->nlocal; ++i) v[i][0] -= ucentre;
    boosted = 1;
  }
  domain->h_ratelo[0] = -0.5 * rate_ly;
}

void FixRecenterShear::recenter()
{
  double **x = atom->x, **v = atom->v;
  const int *mask = atom->mask;
  const imageint *image = atom->image;
  const int nlocal = atom->nlocal;

  double local[4] = {0, 0, 0, 0}, xu[3];
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double m = wetagg::atom_mass(atom, i);
    domain->unmap(x[i], image[i], xu);
    local[0] += m;
    for (int k = 0; k < 3; ++k) local[1 + k] += m * xu[k];
  }
  double all[4];
  MPI_Allreduce(local, all, 4, MPI_DOUBLE, MPI_SUM, world);
  // the group emptied during the run (atoms lost, a dynamic group): holding nothing
  // would leave the frame drifting unnoticed (all[0] is the same on every rank)
  if (!(all[0] > 0.0))
    error->all(FLERR, "Fix {} group {} became empty on step {}: there is nothing left to hold "
               "at the box centre", style, group->names[igroup], update->ntimestep);

  // centre: middle of the x range, the y range and the z range of the box (x does not
  // follow the tilt, so the centre stays put while the box shears)
  const double centre[3] = {0.5 * (domain->boxlo[0] + domain->boxhi[0]),
                            0.5 * (domain->boxlo[1] + domain->boxhi[1]),
                            0.5 * (domain->boxlo[2] + domain->boxhi[2])};
  for (int k = 0; k < 3; ++k) last[k] = centre[k] - all[1 + k] / all[0];
  if (domain->dimension == 2) last[2] = 0.0;
  const double rate = domain->h_rate[5] / domain->yprd;
  const double dvx = wetagg::shear_velocity_shift(rate, last[1]);
  for (int i = 0; i < nlocal; ++i) {
    for (int k = 0; k < 3; ++k) x[i][k] += last[k];
    v[i][0] += dvx;
  }
  for (int k = 0; k < 3; ++k) shift[k] += last[k];
  last_step = update->ntimestep;
}

void FixRecenterShear::end_of_step()
{
  domain->h_ratelo[0] = -0.5 * domain->h_rate[5];
  recenter();
  if (guard_before) guard_before->put_in_for_restart();
}

double FixRecenterShear::compute_vector(int n)
{
  return n < 3 ? shift[n] : last[n - 3];
}

/* ----------------------------------------------------------------------
   Restart data, format 2 (doubles): RESTART_MARKER, version, boosted, total shift (3),
   shift of the last step (3), step of the last recentring. Format 1 was {boosted (0 or 1),
   total shift}: its first value is never the (negative) marker.
------------------------------------------------------------------------- */

static constexpr double RESTART_MARKER = -6.0e7;
static constexpr int RESTART_VERSION = 2;

void FixRecenterShear::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double list[10] = {RESTART_MARKER, RESTART_VERSION, static_cast<double>(boosted),
                           shift[0], shift[1], shift[2], last[0], last[1], last[2],
                           static_cast<double>(last_step)};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 10, fp);
}

void FixRecenterShear::restart(char *buf)
{
  const auto list = reinterpret_cast<double *>(buf);
  if (list[0] >= 0.0) {
    // format 1: the first run recentres at its setup, as it did when the file was written
    boosted = static_cast<int>(list[0]);
    for (int k = 0; k < 3; ++k) shift[k] = list[1 + k];
    return;
  }
  if (list[0] != RESTART_MARKER || list[1] != RESTART_VERSION)
    error->all(FLERR, "Fix {}: restart data of an unknown format ({} {}; this WETAGG reads "
               "formats 1 and {})", style, list[0], list[1], RESTART_VERSION);
  boosted = static_cast<int>(list[2]);
  for (int k = 0; k < 3; ++k) {
    shift[k] = list[3 + k];
    last[k] = list[6 + k];
  }
  last_step = static_cast<bigint>(list[9]);
}
