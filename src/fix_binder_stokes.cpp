/* ----------------------------------------------------------------------
   WETAGG: fix binder/stokes.

   Each step, before the collisions: the group's rigid-body motion (centre-of-mass
   velocity V and angular velocity omega, from its linear and angular momentum; enhanced
   masses) is split off every member's velocity, U = U_A + U_R, and the rest relaxes
   exactly over the step, dU_R/dt = -U_R/tau (stiff: dt/tau ~ 40 in the paper's case, so
   explicit or end-of-step-velocity schemes would erase the Stokes-number dependence):
       U_R -> U_R e^{-dt/tau},   x -> x_cm + V dt + Rot(omega dt)(x - x_cm) + U_R tau (1 - e^{-dt/tau})
       U   -> V + omega x Rot(omega dt)(x - x_cm) + U_R e^{-dt/tau}
   The rigid part is moved by an exact rotation (a straight step along omega x r would
   inflate the agglomerate by (omega dt)^2/2 per step). Since U_R carries no momentum and no
   angular momentum, both are conserved to round-off. Positions and velocities are taken
   unwrapped across periodic and Lees-Edwards boundaries.
------------------------------------------------------------------------- */

#include "fix_binder_stokes.h"

#include "atom.h"
#include "comm.h"
#include "core/rigid_frame.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "group_frame.h"
#include "lees_edwards.h"
#include "modify.h"
#include "pair_hard_overlap.h"
#include "update.h"
#include "utils.h"
#include "wetagg_output.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixBinderStokes::FixBinderStokes(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), tau(0.0), viscosity(0.0), beta(1.0), dissipated(0.0), rotations(0.0),
    omega_z(0.0), group_mass(0.0), release_bits(0),
    captured(0.0), centre{0.0, 0.0, 0.0}
{
  time_integrate = 1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extscalar = 1;
  extvector = 0;
  restart_global = 1;
  dynamic_group_allow = 1;

  bool beta_given = false;
  for (int iarg = 3; iarg < narg;) {
    if (strcmp(arg[iarg], "capture") == 0) {
      iarg += wetagg::parse_capture(lmp, style, narg, arg, iarg, capture);
      continue;
    }
    if (iarg + 2 > narg) error->all(FLERR, "Fix {} keyword '{}' needs a value", style, arg[iarg]);
    const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (strcmp(arg[iarg], "tau") == 0) {
      if (!(value > 0.0)) error->all(FLERR, "Fix {} tau {} must be positive", style, arg[iarg + 1]);
      tau = value;
    } else if (strcmp(arg[iarg], "viscosity") == 0) {
      if (!(value > 0.0))
        error->all(FLERR, "Fix {} viscosity {} must be positive", style, arg[iarg + 1]);
      viscosity = value;
    } else if (strcmp(arg[iarg], "beta") == 0) {
      if (!(value >= 1.0))
        error->all(FLERR, "Fix {} beta {} must be at least 1 (binder only adds mass)", style,
                   arg[iarg + 1]);
      beta = value;
      beta_given = true;
    } else {
      error->all(FLERR, "Unknown fix {} keyword '{}' (expected tau, viscosity, beta or capture)",
                 style, arg[iarg]);
    }
    iarg += 2;
  }
  if ((tau > 0.0) == (viscosity > 0.0))
    error->all(FLERR, "Fix {} needs exactly one of 'tau T' or 'viscosity MU'", style);
  if (beta_given && tau > 0.0)
    error->all(FLERR, "Fix {} beta only enters tau from the viscosity; with 'tau' give the "
               "enhanced masses with 'set ... mass' and drop beta", style);
  if (capture.on()) {
    // captured atoms must reach the ghosts (mask, type) before the next collisions
    force_reneighbor = 1;
    next_reneighbor = -1;
  }
}

int FixBinderStokes::setmask()
{
  return capture.on() ? (INITIAL_INTEGRATE | END_OF_STEP) : INITIAL_INTEGRATE;
}

void FixBinderStokes::init()
{
  wetagg::keep_output_line_buffered(lmp);    // a log opened since the load too
  if (viscosity > 0.0 && !atom->radius_flag)
    error->all(FLERR, "Fix {} viscosity needs per-atom diameters (atom_style sphere)", style);
  // a dynamic group is only filled at setup: initial_integrate checks it then
  if (!group->dynamic[igroup] && group->count(igroup) == 0)
    error->all(FLERR, "Fix {} group {} is empty", style, group->names[igroup]);
  // zero masses or (with viscosity) diameters would give the frame or tau a 0/0
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    if (!(wetagg::atom_mass(atom, i) > 0.0))
      error->one(FLERR, "Fix {}: atom {} of group {} has mass {}; it must be positive", style,
                 atom->tag[i], group->names[igroup], wetagg::atom_mass(atom, i));
    if (viscosity > 0.0 && !(atom->radius[i] > 0.0))
      error->one(FLERR, "Fix {}: atom {} of group {} has diameter {}; viscosity needs positive "
                 "diameters", style, atom->tag[i], group->names[igroup], 2.0 * atom->radius[i]);
  }
  contact_list = nullptr;
  if (capture.on()) {
    contact_list = static_cast<PairHardOverlap *>(force->pair_match("hard/overlap", 1));
    if (!contact_list)
      error->all(FLERR, "Fix {} capture needs pair_style hard/overlap (its contact list)", style);
    contact_list->want_neighbors();    // read at the end of the step, after the step's moves
  }

  // the fix moves its atoms itself: no other integrator may move them too
  release_bits = 0;
  for (int f = 0; f < modify->nfix; ++f) {
    Fix *other = modify->fix[f];
    if (other == this || !other->time_integrate) continue;
    // (one on group all would also move the members: an error below)
    if (capture.on()) release_bits |= other->groupbit;
    const int both = wetagg::atoms_in_both(lmp, groupbit, other->groupbit);
    if (both)
      error->all(FLERR, "Fix {} integrates group {} itself, but fix {} ({}) also moves {} of its "
                 "atoms: apply that fix to a group without them (e.g. group rest subtract all {})",
                 style, group->names[igroup], other->id, other->style, both, group->names[igroup]);
  }
}

void FixBinderStokes::setup(int)
{
  group_mass = group->mass(igroup);
}

void FixBinderStokes::reset_dt() {}

double FixBinderStokes::relaxation_time(int i) const
{
  if (tau > 0.0) return tau;
  // Stokes: tau = m_bare / (3 pi mu d); the masses include the binder's beta
  const double m = wetagg::atom_mass(atom, i);
  return (m / beta) / (3.0 * M_PI * viscosity * 2.0 * atom->radius[i]);
}

void FixBinderStokes::initial_integrate(int)
{
  double **x = atom->x, **v = atom->v;
  const int *mask = atom->mask;
  const imageint *image = atom->image;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const int dim = domain->dimension;

  // 1. rigid-body frame of the whole group, from unwrapped positions and velocities
  wetagg::RigidFrame frame;
  wetagg::group_rigid_frame(atom, domain, groupbit, world, frame);
  // the mass is summed over all ranks: every rank takes this branch or none
  if (!(frame.mass() > 0.0))
    error->all(FLERR, "Fix {} group {} became empty on step {}: there is no agglomerate left "
               "to hold (atoms lost or a dynamic group)", style, group->names[igroup],
               update->ntimestep);
  double xu[3], off[3];
  const double *w = frame.omega(), *V = frame.velocity(), *c = frame.com();
  for (int k = 0; k < 3; ++k) centre[k] = c[k];

  // rotation by |omega| dt about omega (Rodrigues), the exact rigid motion of a step
  const double wn = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  double rot[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (wn > 0.0) {
    const double th = wn * dt, ax[3] = {w[0] / wn, w[1] / wn, w[2] / wn};
    const double cs = std::cos(th), sn = std::sin(th), cc = 1.0 - cs;
    rot[0][0] = cs + ax[0] * ax[0] * cc;
    rot[0][1] = ax[0] * ax[1] * cc - ax[2] * sn;
    rot[0][2] = ax[0] * ax[2] * cc + ax[1] * sn;
    rot[1][0] = ax[1] * ax[0] * cc + ax[2] * sn;
    rot[1][1] = cs + ax[1] * ax[1] * cc;
    rot[1][2] = ax[1] * ax[2] * cc - ax[0] * sn;
    rot[2][0] = ax[2] * ax[0] * cc - ax[1] * sn;
    rot[2][1] = ax[2] * ax[1] * cc + ax[0] * sn;
    rot[2][2] = cs + ax[2] * ax[2] * cc;
  }

  // 2. every member: exact relaxation of the rest, exact rigid motion of the frame
  double lost = 0.0;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const wetagg::StokesStep step = wetagg::StokesStep::make(dt, relaxation_time(i));
    domain->unmap(x[i], image[i], xu);
    wetagg::image_velocity_offset(domain, image[i], off);
    double ua[3], ur[3], r[3], rr[3];
    frame.velocity_at(xu, ua);
    for (int k = 0; k < 3; ++k) {
      ur[k] = v[i][k] + off[k] - ua[k];
      r[k] = xu[k] - c[k];
    }
    for (int k = 0; k < 3; ++k) rr[k] = rot[k][0] * r[0] + rot[k][1] * r[1] + rot[k][2] * r[2];
    const double m = wetagg::atom_mass(atom, i);
    const double ur2 = ur[0] * ur[0] + ur[1] * ur[1] + ur[2] * ur[2];
    lost += 0.5 * m * ur2 * (1.0 - step.decay * step.decay);
    const double wr[3] = {w[1] * rr[2] - w[2] * rr[1], w[2] * rr[0] - w[0] * rr[2],
                          w[0] * rr[1] - w[1] * rr[0]};
    for (int k = 0; k < 3; ++k) {
      const double xnew = c[k] + V[k] * dt + rr[k] + step.reach * ur[k];
      x[i][k] += xnew - xu[k];
      v[i][k] = V[k] + wr[k] + step.decay * ur[k] - off[k];
    }
    if (dim == 2) v[i][2] = 0.0;
  }
  dissipated += lost;
  omega_z = w[2];
  rotations += w[2] * dt / (2.0 * M_PI);
}

double FixBinderStokes::compute_scalar()
{
  double all = 0.0;
  MPI_Allreduce(&dissipated, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixBinderStokes::compute_vector(int n)
{
  switch (n) {
    case 0: return compute_scalar();
    case 1: return rotations;
    case 2: return omega_z;
    case 3: return group_mass;
    case 4: return captured;
    default: return 0.0;
  }
}

/* ----------------------------------------------------------------------
   Restart data, format 2 (doubles): RESTART_MARKER, version, ranks, rotations, captured,
   omega_z, then each rank's dissipated energy, so that a restart on as many ranks sums it
   exactly as the uninterrupted run does (on another rank count rank 0 takes the total).
   Format 1 was {dissipated total, rotations, captured}: its first value is >= 0, the
   marker is negative.
------------------------------------------------------------------------- */

static constexpr double RESTART_MARKER = -7.0e7;
static constexpr int RESTART_VERSION = 2;
static constexpr int RESTART_HEAD = 6;

void FixBinderStokes::write_restart(FILE *fp)
{
  const int nprocs = comm->nprocs;
  std::vector<double> list(RESTART_HEAD + static_cast<size_t>(nprocs));
  MPI_Gather(&dissipated, 1, MPI_DOUBLE, list.data() + RESTART_HEAD, 1, MPI_DOUBLE, 0, world);
  if (comm->me != 0) return;
  list[0] = RESTART_MARKER;
  list[1] = RESTART_VERSION;
  list[2] = nprocs;
  list[3] = rotations;
  list[4] = captured;
  list[5] = omega_z;
  const int size = static_cast<int>(list.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixBinderStokes::restart(char *buf)
{
  const auto list = reinterpret_cast<double *>(buf);
  if (list[0] >= 0.0) {
    // format 1: the total on rank 0; omega_z of the last step was not stored
    dissipated = comm->me == 0 ? list[0] : 0.0;
    rotations = list[1];
    captured = list[2];
    return;
  }
  if (list[0] != RESTART_MARKER || list[1] != RESTART_VERSION)
    error->all(FLERR, "Fix {}: restart data of an unknown format ({} {}; this WETAGG reads "
               "formats 1 and {})", style, list[0], list[1], RESTART_VERSION);
  const int written_on = static_cast<int>(list[2]);
  rotations = list[3];
  captured = list[4];
  omega_z = list[5];
  const double *per_rank = list + RESTART_HEAD;
  if (written_on == comm->nprocs) {
    dissipated = per_rank[comm->me];
  } else {
    dissipated = 0.0;
    if (comm->me == 0)
      for (int p = 0; p < written_on; ++p) dissipated += per_rank[p];
  }
}

/* ----------------------------------------------------------------------
   Capture (binder_capture.h): after the step's collisions, over the pair style's
   newton-off list. The captured atom keeps its velocity and mass (momentum is conserved;
   the drag then removes its motion relative to the frame); its image is chosen near the
   frame's centre of this step.
------------------------------------------------------------------------- */

void FixBinderStokes::end_of_step()
{
  const int now = capture_dry_atoms();
  int total = 0;
  MPI_Allreduce(&now, &total, 1, MPI_INT, MPI_SUM, world);
  if (!total) return;
  captured += total;
  group_mass = group->mass(igroup);
  next_reneighbor = update->ntimestep + 1;
}

int FixBinderStokes::capture_dry_atoms()
{
  // (init() found the style, alone or under pair_style hybrid)
  wetagg::count_wet_contacts(lmp, contact_list->neighbors(), groupbit, touching);
  return wetagg::wet_atoms(lmp, touching, capture, groupbit, release_bits, centre);
}
