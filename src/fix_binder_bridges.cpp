/* ----------------------------------------------------------------------
   WETAGG: fix binder/bridges.

   Every step, in post_force (after pair hard/overlap's collisions of the force phase, so
   that a collision's impulse is damped by the bridges before the next drift moves the
   particles with the end-of-step velocity):
     1. the ghosts' positions, velocities and spins are brought up to date (the pair style
        changed owned velocities only): the owners' changes since pre_force are forwarded
        and added, which leaves periodic and Lees-Edwards offsets as they were;
     2. bridges whose surface gap exceeds the rupture distance are removed, and pairs of
        group atoms closer than 'form' without a bridge get one (from a newton-off size
        neighbor list; the owner of the smaller ID adds it);
     3. the whole network takes one backward-Euler step (wetagg::BridgeNetwork, CG in
        bridge space, conserving linear and angular momentum to round-off), with this
        fix providing the reverse/forward communication and the global sums.
   A bridge is stored only on the atom with the smaller ID, with its last impulse (the
   CG warm start); the process owning that atom holds and solves it, finding the partner
   by atom->map() and domain->closest_image().
------------------------------------------------------------------------- */

#include "fix_binder_bridges.h"

#include "atom.h"
#include "comm.h"
#include "core/bridge_laws.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "group_frame.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_hard_overlap.h"
#include "update.h"
#include "utils.h"
#include "wetagg_compat.h"
#include "wetagg_output.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr int NVECTOR = 12;
constexpr int SYNC_WIDTH = 9;      // x, v, omega changes forwarded to the ghosts
constexpr int SOLVE_WIDTH = 6;     // the network solve's impulses / velocity changes
constexpr int NRESTART = 8;        // global restart values

// surface gap between atoms i and j (j the image to use), negative where they overlap
double surface_gap(const Atom *atom, int i, int j)
{
  double **x = atom->x;
  const double d[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
  return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - atom->radius[i] - atom->radius[j];
}

// moment of inertia over m R^2: a disc in 2D (as fix nve/sphere disc), a sphere in 3D
double inertia_factor(int dimension)
{
  return dimension == 2 ? 0.5 : 0.4;
}

// Calls visit(holder, other) once for each pair of the newton-off list that 'accept's and
// whose centres are closer than the sum of radii plus 'extra' (closer or equal with
// 'or_equal'): each pair with a ghost is also listed by the ghost's owner, so only the
// owner of the smaller ID visits it, as the holder (owned), with the other end as listed
template <class Accept, class Visit>
void each_pair_once(const Atom *atom, const wetagg::NeighborPairs &list, double extra, bool or_equal,
                    Accept accept, Visit visit)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  for (int ii = 0; ii < list.inum; ++ii) {
    const int i = list.ilist[ii];
    const int *jlist = list.firstneigh[i];
    for (int jj = 0; jj < list.numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      if (tag[i] == tag[j] || !accept(i, j)) continue;
      const double d[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
      const double reach = radius[i] + radius[j] + extra;
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (or_equal ? r2 > reach * reach : r2 >= reach * reach) continue;
      if (tag[i] < tag[j])
        visit(i, j);
      else if (j < nlocal)
        visit(j, i);
    }
  }
}
}    // namespace

FixBinderBridges::FixBinderBridges(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), law(LAW_CONSTANT), tau(0.0), viscosity(0.0), hmin(0.0), tangential(true),
    contacts(false), centripetal(false), speculative(false), forces(false), rupture(-1.0), form(0.0), tolerance(1e-8), max_iterations(1000), nbridge(nullptr),
    partner(nullptr), impulse(nullptr), list(nullptr), pair_lists(nullptr), exchange(this), comm_data(nullptr), comm_width(0),
    nbridges(0.0), ruptures(0.0), formations(0.0), dissipated(0.0), rotations(0.0), omega_z(0.0),
    last_iterations(0),
    last_residual(0.0), last_held(0), last_solve_step(-1), initialised(0), unconverged_steps(0.0), unsettled_steps(0.0),
    rmax(0.0),
    release_bits(0), captured(0.0)
{
  vector_flag = 1;
  size_vector = NVECTOR;
  global_freq = 1;
  extvector = -1;
  extlist = new int[NVECTOR]{1, 1, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0};
  restart_global = 1;
  restart_peratom = 1;
  comm_forward = SYNC_WIDTH;
  comm_reverse = SOLVE_WIDTH;
  maxexchange = 1 + 4 * MAXBRIDGE;

  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "Fix {} needs per-atom spin (atom_style sphere): atom style {} has no "
               "radius, per-atom mass and omega", style, atom->atom_style);
  if (!atom->tag_enable)
    error->all(FLERR, "Fix {} needs atom IDs (bridges are stored by partner ID)", style);
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Fix {} needs an atom map to find bridge partners by ID: add "
               "'atom_modify map array' before the simulation box is defined", style);
  // LAMMPS refuses a dynamic group only after init(), whose empty-group check would
  // otherwise report the not yet filled group as empty
  if (group->dynamic[igroup])
    error->all(FLERR, "Fix {} group {} is dynamic: bridges hold a fixed set of atoms", style,
               group->names[igroup]);

  // law first: "law constant tau T" or "law lubrication viscosity MU hmin H"
  if (narg < 5 || strcmp(arg[3], "law") != 0)
    error->all(FLERR, "Fix {} needs 'law constant tau T' or 'law lubrication viscosity MU hmin H' "
               "after the group, got '{}'", style, narg > 3 ? arg[3] : "");
  if (strcmp(arg[4], "constant") == 0)
    law = LAW_CONSTANT;
  else if (strcmp(arg[4], "lubrication") == 0)
    law = LAW_LUBRICATION;
  else
    error->all(FLERR, "Unknown fix {} law '{}' (expected constant or lubrication)", style, arg[4]);

  bool have_tau = false, have_mu = false, have_hmin = false;
  for (int iarg = 5; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    if (strcmp(key, "capture") == 0) {
      iarg += wetagg::parse_capture(lmp, style, narg, arg, iarg, capture) - 2;
      continue;
    }
    // the keywords that take yes or no, and the flag each sets
    const std::pair<const char *, bool *> switches[] = {{"tangential", &tangential}, {"contacts", &contacts},
                                                         {"centripetal", &centripetal},
                                                         {"speculative", &speculative}, {"forces", &forces}};
    bool *flag = nullptr;
    for (const auto &[name, target] : switches)
      if (strcmp(key, name) == 0) flag = target;
    const bool known = flag || strcmp(key, "tau") == 0 || strcmp(key, "viscosity") == 0 ||
        strcmp(key, "hmin") == 0 || strcmp(key, "rupture") == 0 ||
        strcmp(key, "form") == 0 || strcmp(key, "tolerance") == 0 || strcmp(key, "iterations") == 0;
    if (!known)
      error->all(FLERR, "Unknown fix {} keyword '{}' (expected tau, viscosity, hmin, tangential, "
                 "contacts, centripetal, speculative, forces, rupture, form, capture, tolerance or iterations)", style, key);
    if (iarg + 2 > narg) error->all(FLERR, "Fix {} keyword '{}' needs a value", style, key);
    const char *val = arg[iarg + 1];
    if (flag) {
      if (strcmp(val, "yes") != 0 && strcmp(val, "no") != 0)
        error->all(FLERR, "Fix {} {} '{}' is not 'yes' or 'no'", style, key, val);
      *flag = strcmp(val, "yes") == 0;
    } else if (strcmp(key, "rupture") == 0) {
      if (strcmp(val, "none") == 0) {
        rupture = -1.0;
      } else {
        rupture = utils::numeric(FLERR, val, false, lmp);
        if (!(rupture >= 0.0))
          error->all(FLERR, "Fix {} rupture {} must be a gap >= 0 or 'none'", style, val);
      }
    } else if (strcmp(key, "iterations") == 0) {
      max_iterations = utils::inumeric(FLERR, val, false, lmp);
      if (max_iterations < 1)
        error->all(FLERR, "Fix {} iterations {} must be at least 1", style, val);
    } else {
      const double value = utils::numeric(FLERR, val, false, lmp);
      if (strcmp(key, "tau") == 0) {
        if (!(value > 0.0)) error->all(FLERR, "Fix {} tau {} must be positive", style, val);
        tau = value;
        have_tau = true;
      } else if (strcmp(key, "viscosity") == 0) {
        if (!(value > 0.0)) error->all(FLERR, "Fix {} viscosity {} must be positive", style, val);
        viscosity = value;
        have_mu = true;
      } else if (strcmp(key, "hmin") == 0) {
        if (!(value > 0.0)) error->all(FLERR, "Fix {} hmin {} must be positive", style, val);
        hmin = value;
        have_hmin = true;
      } else if (strcmp(key, "form") == 0) {
        if (!(value >= 0.0)) error->all(FLERR, "Fix {} form {} must be >= 0", style, val);
        form = value;
      } else if (strcmp(key, "tolerance") == 0) {
        if (!(value > 0.0 && value < 1.0))
          error->all(FLERR, "Fix {} tolerance {} must lie in (0,1)", style, val);
        tolerance = value;
      }
    }
  }
  if (law == LAW_CONSTANT) {
    if (!have_tau) error->all(FLERR, "Fix {} law constant needs 'tau T'", style);
    if (have_mu || have_hmin)
      error->all(FLERR, "Fix {} law constant takes tau, not viscosity or hmin", style);
  } else {
    if (!have_mu || !have_hmin)
      error->all(FLERR, "Fix {} law lubrication needs 'viscosity MU' and 'hmin H'", style);
    if (have_tau) error->all(FLERR, "Fix {} law lubrication takes viscosity and hmin, not tau", style);
  }
  if (rupture >= 0.0 && form > rupture)
    error->all(FLERR, "Fix {} form {} exceeds rupture {}: new bridges would break at once", style,
               form, rupture);

  network = wetagg::BridgeNetwork(domain->dimension);
  network.set_centripetal(centripetal);

  // the bridges' impulses are forces over the step: their virial enters compute pressure
  // and compute stress/atom, as a pair style's does ('fix_modify ID virial no' leaves it out)
  virial_global_flag = virial_peratom_flag = 1;
  thermo_virial = 1;

  // with form > 0 the neighbor list must hold every pair of the group within 'form' of
  // contact: the fix asks for a rebuild before atoms have moved far enough to miss one
  // (so does a capture: the captured atoms' masks and types must reach the ghosts)
  if (form > 0.0 || capture.on()) {
    force_reneighbor = 1;
    next_reneighbor = -1;
  }

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; ++i) nbridge[i] = 0;
}

FixBinderBridges::~FixBinderBridges()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(nbridge);
  memory->destroy(partner);
  memory->destroy(impulse);
  delete[] extlist;
  extlist = nullptr;
}

int FixBinderBridges::setmask()
{
  return POST_NEIGHBOR | PRE_FORCE | POST_FORCE;
}

void FixBinderBridges::init()
{
  wetagg::keep_output_line_buffered(lmp);    // a log opened since the load too
  if (!comm->ghost_velocity)
    error->all(FLERR, "Fix {} needs ghost atoms to carry velocities and spins: use "
               "'comm_modify vel yes'", style);
  if (group->count(igroup) == 0)
    error->all(FLERR, "Fix {} group {} is empty", style, group->names[igroup]);
  // a rigid body's integrator sets its atoms' velocities from the body's motion, which
  // would silently undo the bridges' impulses (fix rigid is in the RIGID package)
  // forces yes takes dt f/m into the solve and out again for velocity Verlet to add back;
  // fix binder/stokes integrates its group with its own drag step instead
  for (int f = 0; f < modify->nfix; ++f) {
    const Fix *other = modify->fix[f];
    const bool stokes = forces && strcmp(other->style, "binder/stokes") == 0;
    if (!other->rigid_flag && !stokes) continue;
    const int both = wetagg::atoms_in_both(lmp, groupbit, other->groupbit);
    if (both && stokes)
      error->all(FLERR, "Fix {} forces yes: fix {} (binder/stokes) integrates {} atoms of group {}; "
                 "forces yes needs a velocity-Verlet integrator such as fix nve/sphere", style,
                 other->id, both, group->names[igroup]);
    if (both)
      error->all(FLERR, "Fix {}: fix {} ({}) integrates {} atoms of group {} as rigid bodies; "
                 "bridged atoms must move freely (fix nve/sphere or fix binder/stokes)", style,
                 other->id, other->style, both, group->names[igroup]);
  }
  if (capture.on() && !force->pair_match("hard/overlap", 1))
    error->all(FLERR, "Fix {} capture needs pair_style hard/overlap (a contact is an overlap "
               "left by its collisions)", style);
  // a captured atom leaves the integrators that move none of the group (the dry phase's)
  release_bits = 0;
  for (int f = 0; f < modify->nfix && capture.on(); ++f) {
    const Fix *other = modify->fix[f];
    if (other == this || !other->time_integrate) continue;
    if (!wetagg::atoms_in_both(lmp, groupbit, other->groupbit)) release_bits |= other->groupbit;
  }
  if (neighbor->skin < form)
    error->all(FLERR, "Fix {} form {} exceeds the neighbor skin {}: pairs at that gap are not "
               "all in the neighbor list (raise the skin with 'neighbor')", style, form,
               neighbor->skin);
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i)
    if ((mask[i] & groupbit) && !(atom->radius[i] > 0.0 && atom->rmass[i] > 0.0))
      error->one(FLERR, "Fix {}: atom {} has diameter {} and mass {}; bridged atoms need both "
                 "positive", style, atom->tag[i], 2.0 * atom->radius[i], atom->rmass[i]);
  // pair_style hard/overlap's own list holds the pairs a list requested here would: share
  // it where the style makes one (its init comes first), else ask LAMMPS for a list
  list = nullptr;
  pair_lists = dynamic_cast<PairHardOverlap *>(force->pair);
  if (pair_lists && !pair_lists->makes_own_list()) pair_lists = nullptr;
  if (pair_lists) pair_lists->want_neighbors();
  if (!pair_lists) wetagg::compat::request_size_newtoff_list(neighbor, this, instance_me);
}

void FixBinderBridges::init_list(int, NeighList *ptr)
{
  list = ptr;
}

wetagg::NeighborPairs FixBinderBridges::pairs()
{
  if (pair_lists) return pair_lists->neighbors();
  return list ? wetagg::NeighborPairs::of(list) : wetagg::NeighborPairs();
}

/* ----------------------------------------------------------------------
   Neighbor-list reach for formation at a gap 'form' > 0. The size list holds the pairs
   closer than R_i + R_j + skin at its build; a pair missing from it has since closed its
   gap by at most the two atoms' displacements. So when the largest displacement since the
   build, plus the coming step's drift |v| dt, could let two atoms close (skin - form), the
   fix has the list rebuilt on the next step (next_reneighbor), and every pair within
   'form' is in the list when formation looks at it. With form = 0 (contact) LAMMPS's own
   half-skin trigger is enough.
------------------------------------------------------------------------- */

void FixBinderBridges::setup_post_neighbor()
{
  post_neighbor();
}

void FixBinderBridges::post_neighbor()
{
  if (!(form > 0.0)) return;
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  xbuild.resize(3 * static_cast<size_t>(nlocal));
  for (int i = 0; i < nlocal; ++i)
    for (int k = 0; k < 3; ++k) xbuild[3 * i + k] = x[i][k];
}

void FixBinderBridges::check_list_reach()
{
  if (!(form > 0.0)) return;
  double **x = atom->x, **v = atom->v;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  if (xbuild.size() != 3 * static_cast<size_t>(nlocal)) {
    next_reneighbor = update->ntimestep + 1;
    return;
  }
  double local = 0.0;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double d[3] = {x[i][0] - xbuild[3 * i], x[i][1] - xbuild[3 * i + 1], x[i][2] - xbuild[3 * i + 2]};
    const double moved = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) +
        std::sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]) * dt;
    local = std::max(local, moved);
  }
  double most = 0.0;
  MPI_Allreduce(&local, &most, 1, MPI_DOUBLE, MPI_MAX, world);
  if (2.0 * most > neighbor->skin - form) next_reneighbor = update->ntimestep + 1;
}

/* ---------------------------------------------------------------------- */

void FixBinderBridges::setup_pre_force(int vflag)
{
  pre_force(vflag);
}

void FixBinderBridges::setup(int vflag)
{
  v_init(vflag);
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) local = std::max(local, atom->radius[i]);
  MPI_Allreduce(&local, &rmax, 1, MPI_DOUBLE, MPI_MAX, world);

  // formation looks for contacts on a size-based list, whose reach (R_i + R_j + skin) is
  // cut off at the pair style's cutoff plus skin: without a pair style it finds nothing
  const double reach = 2.0 * rmax + neighbor->skin;
  if (neighbor->cutneighmax < reach * (1.0 - 1e-12))
    error->all(FLERR, "Fix {}: neighbor list cutoff {} is below the largest diameter plus skin {}: "
               "bridges could not form (use a pair style that covers contact, e.g. pair_style "
               "hard/overlap)", style, neighbor->cutneighmax, reach);

  // the partner of a bridge up to its rupture length must be a ghost here: it was within
  // the ghost cutoff at the last neighbor-list build, since which either end may have
  // moved up to half the skin
  if (rupture >= 0.0) {
    const double need = 2.0 * rmax + rupture + neighbor->skin;
    const double cut = comm->get_comm_cutoff();
    if (cut < need)
      error->all(FLERR, "Fix {}: ghost cutoff {} is too small for bridges up to the rupture "
                 "distance: need largest diameter {} + rupture {} + skin {} = {} (use "
                 "'comm_modify cutoff {}')", style, cut, 2.0 * rmax, rupture, neighbor->skin,
                 need, need);
  }
  bridge_step(true);
}

// x, v and omega of the owned atoms before the force phase (the ghosts agree with them)
void FixBinderBridges::pre_force(int)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const int nlocal = atom->nlocal;
  snapshot.resize(static_cast<size_t>(SYNC_WIDTH) * nlocal);
  for (int i = 0; i < nlocal; ++i) {
    double *s = &snapshot[static_cast<size_t>(SYNC_WIDTH) * i];
    for (int k = 0; k < 3; ++k) {
      s[k] = x[i][k];
      s[3 + k] = v[i][k];
      s[6 + k] = omega[i][k];
    }
  }
}

void FixBinderBridges::post_force(int vflag)
{
  v_init(vflag);
  bridge_step(false);
  count_rotation();
}

// The group's turns, as fix binder/stokes counts them: its rigid-body angular velocity
// (from its angular momentum and inertia, unwrapped positions and Lees-Edwards-continuous
// velocities) after the step, integrated over the step.
void FixBinderBridges::count_rotation()
{
  wetagg::RigidFrame frame;
  wetagg::group_rigid_frame(atom, domain, groupbit, world, frame);
  omega_z = frame.omega()[2];
  rotations += omega_z * update->dt / (2.0 * M_PI);
}

/* ----------------------------------------------------------------------
   The ghosts' x, v and omega are those of the step's forward communication; the pair
   style has since changed the owned velocities (and, with 'separate', positions). The
   owners' changes are forwarded and added: differences do not depend on periodic or
   Lees-Edwards image offsets, so the ghosts end up current with their offsets intact.
------------------------------------------------------------------------- */

void FixBinderBridges::sync_ghosts()
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  if (snapshot.size() != static_cast<size_t>(SYNC_WIDTH) * nlocal)
    error->one(FLERR, "Fix {}: atom count changed between pre_force and post_force", style);
  delta.assign(static_cast<size_t>(SYNC_WIDTH) * nall, 0.0);
  for (int i = 0; i < nlocal; ++i) {
    const double *s = &snapshot[static_cast<size_t>(SYNC_WIDTH) * i];
    double *d = &delta[static_cast<size_t>(SYNC_WIDTH) * i];
    for (int k = 0; k < 3; ++k) {
      d[k] = x[i][k] - s[k];
      d[3 + k] = v[i][k] - s[3 + k];
      d[6 + k] = omega[i][k] - s[6 + k];
    }
  }
  forward(delta, SYNC_WIDTH);
  for (int i = nlocal; i < nall; ++i) {
    const double *d = &delta[static_cast<size_t>(SYNC_WIDTH) * i];
    for (int k = 0; k < 3; ++k) {
      x[i][k] += d[k];
      v[i][k] += d[3 + k];
      omega[i][k] += d[6 + k];
    }
  }
}

/* ----------------------------------------------------------------------
   Capture (binder_capture.h), after the step's collisions and before formation: an atom
   outside the group overlapping at least N members joins the group, keeps its velocity,
   spin and mass, and takes the image nearest the group's centre. Its ghosts are given
   the new mask and type at once, so that the owners of both ends of each of its contacts
   agree and the bridges to the members it touches form in this step (the bridges, not
   the collisions, then hold it); the next step's neighbor build carries them as usual.
------------------------------------------------------------------------- */

void FixBinderBridges::capture_dry_atoms()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  wetagg::count_wet_contacts(lmp, pairs(), groupbit, touching);
  int local = 0, total = 0;
  for (int i = 0; i < nlocal; ++i)
    if (touching[i] >= capture.contacts) ++local;
  MPI_Allreduce(&local, &total, 1, MPI_INT, MPI_SUM, world);
  if (!total) return;
  double centre[3];
  group->xcm(igroup, group->mass(igroup), centre);
  wetagg::wet_atoms(lmp, touching, capture, groupbit, release_bits, centre);
  std::vector<double> wetted(nall, 0.0);
  for (int i = 0; i < nlocal; ++i) wetted[i] = touching[i] >= capture.contacts ? 1.0 : 0.0;
  forward(wetted, 1);
  int *mask = atom->mask, *type = atom->type;
  for (int i = nlocal; i < nall; ++i)
    if (wetted[i] > 0.0) {
      mask[i] = (mask[i] & ~release_bits) | groupbit;
      type[i] = capture.type;
    }
  captured += total;
  next_reneighbor = update->ntimestep + 1;
}

int FixBinderBridges::find_bridge(int holder, tagint other) const
{
  for (int k = 0; k < nbridge[holder]; ++k)
    if (partner[holder][k] == other) return k;
  return -1;
}

// the last bridge of atom i takes the place of the one in 'slot'
void FixBinderBridges::remove_bridge(int i, int slot)
{
  const int last = --nbridge[i];
  if (slot != last) {
    partner[i][slot] = partner[i][last];
    for (int k = 0; k < 3; ++k) impulse[i][3 * slot + k] = impulse[i][3 * last + k];
  }
}

/* ----------------------------------------------------------------------
   Rupture, then formation, from the current positions (after the step's drift). Fills
   'held' with this process's bridges and their partners' closest images.
------------------------------------------------------------------------- */

void FixBinderBridges::update_topology(int &nrupt, int &nform)
{
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  held.clear();

  for (int i = 0; i < nlocal; ++i) {
    if (!nbridge[i]) continue;
    if (!(mask[i] & groupbit)) {
      nbridge[i] = 0;    // left the group between runs: its bridges go (not a rupture)
      continue;
    }
    for (int k = 0; k < nbridge[i];) {
      const tagint tj = partner[i][k];
      int j = atom->map(tj);
      if (j < 0 || j >= nall || tag[j] != tj)
        error->one(FLERR, "Fix {}: partner atom {} of a bridge of atom {} is neither owned nor a "
                   "ghost on this process on step {} (deleted, or farther than the ghost cutoff: "
                   "raise 'comm_modify cutoff')", style, tj, tag[i], update->ntimestep);
      j = domain->closest_image(i, j);
      if (!(mask[j] & groupbit)) {
        remove_bridge(i, k);    // partner left the group
        continue;
      }
      const double gap = surface_gap(atom, i, j);
      if (rupture >= 0.0 && gap > rupture) {
        remove_bridge(i, k);
        ++nrupt;
        continue;
      }
      held.push_back({tag[i], tj, i, j, k});
      ++k;
    }
  }

  // formation: group pairs within 'form' of contact without a bridge
  {
    auto both_wet = [&](int i, int j) { return (mask[i] & groupbit) && (mask[j] & groupbit); };
    each_pair_once(atom, pairs(), form, true, both_wet, [&](int holder, int other) {
      if (find_bridge(holder, tag[other]) >= 0) return;
      if (nbridge[holder] >= MAXBRIDGE)
        error->one(FLERR, "Fix {}: atom {} would hold more than {} bridges (to atoms with larger "
                   "IDs) on step {}", style, tag[holder], MAXBRIDGE, update->ntimestep);
      const int slot = nbridge[holder]++;
      partner[holder][slot] = tag[other];
      for (int k = 0; k < 3; ++k) impulse[holder][3 * slot + k] = 0.0;
      held.push_back({tag[holder], tag[other], holder, domain->closest_image(holder, other), slot});
      ++nform;
    });
  }

  // a fixed order (by IDs) makes the solve independent of the local atom order, so a
  // restarted run repeats the uninterrupted one
  std::sort(held.begin(), held.end(), [](const Held &a, const Held &b) {
    return a.ti < b.ti || (a.ti == b.ti && a.tj < b.tj);
  });
}

// The contacts without a bridge, each taken once (by the owner of the smaller ID, as
// formation does). contacts yes: the pairs of a group atom and an atom outside the group
// that overlap now; the solve must not leave them approaching either. speculative yes: the
// pairs of two group atoms without a bridge within the list's reach, which the next drift
// may bring together but not overlap (their bridged pairs are contacts as well, bridge_step)
void FixBinderBridges::find_touches()
{
  touches.clear();
  if (!(contacts || speculative)) return;
  const wetagg::NeighborPairs list = pairs();
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  auto one_wet = [&](int i, int j) {
    return static_cast<bool>(mask[i] & groupbit) != static_cast<bool>(mask[j] & groupbit);
  };
  auto both_wet = [&](int i, int j) { return (mask[i] & groupbit) && (mask[j] & groupbit); };
  auto keep = [&](int holder, int other) {
    touches.push_back({tag[holder], tag[other], holder, domain->closest_image(holder, other)});
  };
  if (contacts) each_pair_once(atom, list, 0.0, false, one_wet, keep);
  if (speculative)
    each_pair_once(atom, list, neighbor->skin, false, both_wet, [&](int holder, int other) {
      if (find_bridge(holder, tag[other]) < 0) keep(holder, other);
    });
  std::sort(touches.begin(), touches.end(), [](const Touch &a, const Touch &b) {
    return a.ti < b.ti || (a.ti == b.ti && a.tj < b.tj);
  });
}

// the approach speed that closes a gap in one step, 0 for an overlap
double FixBinderBridges::closing_speed(double gap) const
{
  return gap > 0.0 ? gap / update->dt : 0.0;
}

/* ---------------------------------------------------------------------- */

// forces yes: the velocity (and spin) the step's forces and torques on the owned group atoms
// will have added by the next drift, sign +1 before the solve, -1 after it. The velocity-Verlet
// integrator adds dt f/m in all between this step's forces and the next drift (half in
// final_integrate, half in the next initial_integrate), half of it after the setup's
// forces. Taken into the solve, the bridges damp the relative motion the forces cause
// before the drift moves it; taken out again, the integrator adds it back. (A fix defined
// after this one adds its forces after the solve, outside it.)
void FixBinderBridges::force_kick(double sign, bool at_setup)
{
  double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal, dims = domain->dimension;
  const double inertia = inertia_factor(dims);
  const double h = sign * (at_setup ? 0.5 : 1.0) * update->dt;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double dv = h / rmass[i];
    for (int k = 0; k < dims; ++k) v[i][k] += dv * f[i][k];
    if (!torque || !(radius[i] > 0.0)) continue;
    const double dw = h / (inertia * rmass[i] * radius[i] * radius[i]);
    if (dims == 2)
      omega[i][2] += dw * torque[i][2];
    else
      for (int k = 0; k < 3; ++k) omega[i][k] += dw * torque[i][k];
  }
}

void FixBinderBridges::bridge_step(bool at_setup)
{
  // a continued run (or a restart) starts with the velocities of a step that was solved
  // already: solving again would damp twice
  const bool solve = !at_setup || update->ntimestep != last_solve_step;
  // (before the ghosts are brought up to date: they take the kick from their owners)
  if (forces && solve) force_kick(1.0, at_setup);
  sync_ghosts();
  if (capture.on() && !at_setup) capture_dry_atoms();
  int nrupt = 0, nform = 0;
  update_topology(nrupt, nform);
  find_touches();

  double **x = atom->x;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;

  double local_diss = 0.0;
  if (solve) {
    network.clear();
    for (const Held &h : held) {
      const int i = h.i, j = h.j;
      const double gap = surface_gap(atom, i, j);
      wetagg::BridgeCoefficients c = law == LAW_CONSTANT
          ? wetagg::constant_bridge_law(rmass[i], rmass[j], tau)
          : wetagg::lubrication_bridge_law(radius[i], radius[j], gap, viscosity, hmin);
      if (!tangential) c.ct = 0.0;
      // an overlapping pair is in contact: the solve may not leave it approaching (the
      // collisions of this step left it so), else the next drift moves it deeper; with
      // speculative contacts every bridged pair may close at most its gap in the next drift
      const bool contact = (contacts && gap < 0.0) || speculative;
      try {
        network.add(i, j, x[i], x[j], radius[i], radius[j], c.cn, c.ct, &impulse[i][3 * h.slot],
                    contact, speculative ? closing_speed(gap) : 0.0);
      } catch (const std::exception &err) {
        error->one(FLERR, "Fix {}: bridge of atoms {} and {} on step {}: {}", style, h.ti, h.tj,
                   update->ntimestep, err.what());
      }
    }
    // (a wet-dry pair of contacts yes is an overlap: approach 0)
    for (const Touch &t : touches)
      network.add(t.i, t.j, x[t.i], x[t.j], radius[t.i], radius[t.j], 0.0, 0.0, nullptr, true,
                  closing_speed(surface_gap(atom, t.i, t.j)));
    const double inertia = inertia_factor(domain->dimension);
    inv_mass.resize(nall);
    inv_inertia.resize(nall);
    for (int i = 0; i < nall; ++i) {
      inv_mass[i] = 1.0 / rmass[i];
      inv_inertia[i] = radius[i] > 0.0 ? 1.0 / (inertia * rmass[i] * radius[i] * radius[i]) : 0.0;
    }
    double *v = nall ? atom->v[0] : nullptr, *w = nall ? atom->omega[0] : nullptr;
    wetagg::BridgeNetwork::Result res;
    try {
      res = network.solve(nlocal, nall, inv_mass.data(), inv_inertia.data(), v, w, update->dt,
                          tolerance, max_iterations, exchange);
    } catch (const std::exception &err) {
      error->one(FLERR, "Fix {}: bridge solve on step {}: {}", style, update->ntimestep, err.what());
    }
    // (the ghosts keep the kick: they are refreshed by the next forward communication)
    if (forces) force_kick(-1.0, at_setup);
    const auto &solved = network.bridges();
    for (size_t b = 0; b < held.size(); ++b)
      for (int k = 0; k < 3; ++k) impulse[held[b].i][3 * held[b].slot + k] = solved[b].lambda[k];
    touch_impulse.resize(3 * touches.size());
    for (size_t t = 0; t < touches.size(); ++t)
      for (int k = 0; k < 3; ++k) touch_impulse[3 * t + k] = solved[held.size() + t].lambda[k];
    local_diss = network.dissipation();
    // (LAMMPS 2021's Fix::v_setup leaves vflag_either unset: test the two flags)
    if (vflag_global || vflag_atom) tally_virial();
    last_iterations = res.iterations;
    last_residual = res.residual;
    last_held = res.held;
    // (the solve's outcome is global: every rank counts alike)
    if (!res.settled) {
      unsettled_steps += 1.0;
      if (unsettled_warnings.take() && comm->me == 0)
        error->warning(FLERR, "Fix {}: the held contacts still changed after 20 active-set passes "
                       "on step {} ({} held){}", style, update->ntimestep, res.held,
                       unsettled_warnings.tail("the fix's output 12"));
    }
    last_solve_step = update->ntimestep;
    // CG stopped on its own criterion unless it used up its iterations; the true residual
    // it reports can then still exceed the tolerance by the round-off of the velocity
    // update, once relative velocities are some 1e-13 of the velocities themselves
    if (!res.converged && res.exhausted) {
      unconverged_steps += 1.0;
      if (unconverged_warnings.take() && comm->me == 0)
        error->warning(FLERR, "Fix {}: bridge solve did not converge on step {}: relative residual "
                       "{:.3g} after {} iterations (tolerance {:.3g}){}", style, update->ntimestep,
                       res.residual, res.iterations, tolerance, unconverged_warnings.tail("the fix's output 11"));
    }
  }

  double mine[4] = {static_cast<double>(held.size()), static_cast<double>(nrupt),
                    static_cast<double>(nform), local_diss};
  double all[4];
  MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_SUM, world);
  nbridges = all[0];
  ruptures += all[1];
  if (initialised) formations += all[2];    // the initial bridges are not formations
  initialised = 1;
  dissipated += all[3];
  check_list_reach();
}

// A bridge's impulse lambda on j (-lambda on i) spread over the step is a pair force
// lambda/dt between centres d = x_j - x_i apart: virial components d_a lambda_b / dt, as
// a pair style tallies r_ij F_i (the tangential part makes xy differ from yx; like the
// pair styles, the xy, xz, yz entries take d_x l_y, d_x l_z, d_y l_z). Per atom, half to
// each end; a ghost end's half is added into its owner.
void FixBinderBridges::tally_virial()
{
  double **x = atom->x;
  const int nall = atom->nlocal + atom->nghost;
  const double inv_dt = 1.0 / update->dt;
  if (vflag_atom) atom_virial.assign(6 * static_cast<size_t>(nall), 0.0);
  const size_t nheld = held.size();
  for (size_t b = 0; b < nheld + touches.size(); ++b) {
    const int i = b < nheld ? held[b].i : touches[b - nheld].i;
    const int j = b < nheld ? held[b].j : touches[b - nheld].j;
    const double *l = b < nheld ? &impulse[i][3 * held[b].slot] : &touch_impulse[3 * (b - nheld)];
    const double d[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
    const double w[6] = {d[0] * l[0] * inv_dt, d[1] * l[1] * inv_dt, d[2] * l[2] * inv_dt,
                         d[0] * l[1] * inv_dt, d[0] * l[2] * inv_dt, d[1] * l[2] * inv_dt};
    if (vflag_global)
      for (int k = 0; k < 6; ++k) virial[k] += w[k];
    if (vflag_atom)
      for (int k = 0; k < 6; ++k) {
        atom_virial[6 * static_cast<size_t>(i) + k] += 0.5 * w[k];
        atom_virial[6 * static_cast<size_t>(j) + k] += 0.5 * w[k];
      }
  }
  if (!vflag_atom) return;
  reverse_add(atom_virial, 6);
  for (int i = 0; i < atom->nlocal; ++i)
    for (int k = 0; k < 6; ++k) vatom[i][k] += atom_virial[6 * static_cast<size_t>(i) + k];
}

/* ---------------------------------------------------------------------- */

double FixBinderBridges::compute_vector(int n)
{
  switch (n) {
    case 0: return nbridges;
    case 1: return ruptures;
    case 2: return formations;
    case 3: return dissipated;
    case 4: return last_iterations;
    case 5: return last_residual;
    case 6: return rotations;
    case 7: return omega_z;
    case 8: return captured;
    case 9: return last_held;
    case 10: return unconverged_steps;
    case 11: return unsettled_steps;
    default: return 0.0;
  }
}

double FixBinderBridges::memory_usage()
{
  const double nmax = atom->nmax;
  double bytes = nmax * (sizeof(int) + MAXBRIDGE * (sizeof(tagint) + 3 * sizeof(double)));
  bytes += (snapshot.capacity() + delta.capacity() + inv_mass.capacity() + inv_inertia.capacity()) *
      sizeof(double);
  bytes += held.capacity() * sizeof(Held);
  return bytes;
}

/* ----------------------------------------------------------------------
   per-atom topology: grows, moves and migrates with the atoms
------------------------------------------------------------------------- */

void FixBinderBridges::grow_arrays(int nmax)
{
  memory->grow(nbridge, nmax, "binder/bridges:nbridge");
  memory->grow(partner, nmax, MAXBRIDGE, "binder/bridges:partner");
  memory->grow(impulse, nmax, 3 * MAXBRIDGE, "binder/bridges:impulse");
}

void FixBinderBridges::copy_arrays(int i, int j, int)
{
  nbridge[j] = nbridge[i];
  for (int k = 0; k < nbridge[i]; ++k) partner[j][k] = partner[i][k];
  for (int k = 0; k < 3 * nbridge[i]; ++k) impulse[j][k] = impulse[i][k];
}

void FixBinderBridges::set_arrays(int i)
{
  nbridge[i] = 0;
}

int FixBinderBridges::pack_exchange(int i, double *buf)
{
  int m = 0;
  buf[m++] = nbridge[i];
  for (int k = 0; k < nbridge[i]; ++k) {
    buf[m++] = ubuf(partner[i][k]).d;
    for (int c = 0; c < 3; ++c) buf[m++] = impulse[i][3 * k + c];
  }
  return m;
}

int FixBinderBridges::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  nbridge[nlocal] = static_cast<int>(buf[m++]);
  for (int k = 0; k < nbridge[nlocal]; ++k) {
    partner[nlocal][k] = static_cast<tagint>(ubuf(buf[m++]).i);
    for (int c = 0; c < 3; ++c) impulse[nlocal][3 * k + c] = buf[m++];
  }
  return m;
}

int FixBinderBridges::pack_restart(int i, double *buf)
{
  // buf[0]: this fix's number of values, as every fix's restart data begins
  int m = 1;
  buf[m++] = nbridge[i];
  for (int k = 0; k < nbridge[i]; ++k) {
    buf[m++] = ubuf(partner[i][k]).d;
    for (int c = 0; c < 3; ++c) buf[m++] = impulse[i][3 * k + c];
  }
  buf[0] = m;
  return m;
}

void FixBinderBridges::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; ++i) m += static_cast<int>(extra[nlocal][m]);
  ++m;
  nbridge[nlocal] = static_cast<int>(extra[nlocal][m++]);
  for (int k = 0; k < nbridge[nlocal]; ++k) {
    partner[nlocal][k] = static_cast<tagint>(ubuf(extra[nlocal][m++]).i);
    for (int c = 0; c < 3; ++c) impulse[nlocal][3 * k + c] = extra[nlocal][m++];
  }
}

int FixBinderBridges::size_restart(int nlocal)
{
  return 2 + 4 * nbridge[nlocal];
}

int FixBinderBridges::maxsize_restart()
{
  return 2 + 4 * MAXBRIDGE;
}

// Global restart data, format 4 (doubles): RESTART_MARKER, version, the NRESTART values of
// format 1 (ruptures, formations, dissipated, iterations, residual, last solve step,
// initialised, rotations), omega_z of the last step, atoms captured (format 2 ends before
// it: none captured), the steps unconverged and unsettled (format 3 ends before them:
// none counted). Format 1 began with the ruptures (>= 0), never with the marker.
static constexpr double RESTART_MARKER = -5.0e7;
static constexpr int RESTART_VERSION = 4;

void FixBinderBridges::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    const double state[NRESTART + 6] = {RESTART_MARKER, RESTART_VERSION, ruptures, formations,
                                        dissipated, static_cast<double>(last_iterations),
                                        last_residual, static_cast<double>(last_solve_step),
                                        static_cast<double>(initialised), rotations, omega_z,
                                        captured, unconverged_steps, unsettled_steps};
    const int size = sizeof(state);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(state, sizeof(double), NRESTART + 6, fp);
  }
}

void FixBinderBridges::restart(char *buf)
{
  auto state = reinterpret_cast<double *>(buf);
  if (state[0] < 0.0) {
    const double version = state[1];
    if (state[0] != RESTART_MARKER || !(version == 2 || version == 3 || version == RESTART_VERSION))
      error->all(FLERR, "Fix {}: restart data of an unknown format ({} {}; this WETAGG reads "
                 "formats 1 to {})", style, state[0], version, RESTART_VERSION);
    omega_z = state[2 + NRESTART];
    captured = version >= 3 ? state[3 + NRESTART] : 0.0;
    unconverged_steps = version >= 4 ? state[4 + NRESTART] : 0.0;
    unsettled_steps = version >= 4 ? state[5 + NRESTART] : 0.0;
    state += 2;
  }
  ruptures = state[0];
  formations = state[1];
  dissipated = state[2];
  last_iterations = static_cast<int>(state[3]);
  last_residual = state[4];
  last_solve_step = static_cast<bigint>(state[5]);
  initialised = static_cast<int>(state[6]);
  rotations = state[7];
}

/* ----------------------------------------------------------------------
   communication: comm_data holds comm_width values per atom (owned and ghost). Forward
   copies owners' rows to their ghosts with no periodic or Lees-Edwards offset (the rows are
   changes, never absolute velocities); reverse adds ghosts' rows into their owners.
------------------------------------------------------------------------- */

int FixBinderBridges::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  int m = 0;
  for (int ii = 0; ii < n; ++ii) {
    const double *row = comm_data + static_cast<size_t>(comm_width) * list_[ii];
    for (int k = 0; k < comm_width; ++k) buf[m++] = row[k];
  }
  return m;
}

void FixBinderBridges::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    double *row = comm_data + static_cast<size_t>(comm_width) * i;
    for (int k = 0; k < comm_width; ++k) row[k] = buf[m++];
  }
}

int FixBinderBridges::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    const double *row = comm_data + static_cast<size_t>(comm_width) * i;
    for (int k = 0; k < comm_width; ++k) buf[m++] = row[k];
  }
  return m;
}

void FixBinderBridges::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int ii = 0; ii < n; ++ii) {
    double *row = comm_data + static_cast<size_t>(comm_width) * list_[ii];
    for (int k = 0; k < comm_width; ++k) row[k] += buf[m++];
  }
}

void FixBinderBridges::reverse_add(std::vector<double> &data, int width)
{
  if (width > comm_reverse)
    error->one(FLERR, "Fix {}: reverse communication of {} values (at most {})", style, width,
               comm_reverse);
  comm_data = data.data();
  comm_width = width;
  wetagg::compat::reverse_comm(comm, this, width);
}

void FixBinderBridges::forward(std::vector<double> &data, int width)
{
  if (width > comm_forward)
    error->one(FLERR, "Fix {}: forward communication of {} values (at most {})", style, width,
               comm_forward);
  comm_data = data.data();
  comm_width = width;
  wetagg::compat::forward_comm(comm, this, width);
}

double FixBinderBridges::sum(double local)
{
  double all = 0.0;
  MPI_Allreduce(&local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixBinderBridges::max(double local)
{
  double all = 0.0;
  MPI_Allreduce(&local, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return all;
}
