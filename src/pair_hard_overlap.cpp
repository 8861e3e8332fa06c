/* ----------------------------------------------------------------------
   WETAGG: pair_style hard/overlap.

   After the ballistic drift of a step every overlapping, approaching pair receives
   the binary normal impulse (src/core/hard_collision.h). Multiple contacts are
   resolved simultaneously: all impulses of a step are computed from the velocities
   the particles had during the drift and then added up, so the outcome does not
   depend on the order of the neighbor list, on newton or on the number of ranks.
   A pair still approaching afterwards is met again in the next step.
------------------------------------------------------------------------- */

#include "pair_hard_overlap.h"

#include "atom.h"
#include "binder_fixes.h"
#include "comm.h"
#include "core/binder_separation.h"
#include "core/hard_collision.h"
#include "core/restitution_table.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "update.h"
#include "utils.h"
#include "wetagg_compat.h"
#include "wetagg_output.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace LAMMPS_NS;

enum { NCOLL = 0, NFRESH, OVERLAP_SUM, NSWEEPS, NUNCONVERGED, NDEEP, DEEPEST, NEXTRA };

PairHardOverlap::PairHardOverlap(LAMMPS *lmp) :
    Pair(lmp), restitution(nullptr), drag_groupbits(0), rule(RULE_CONTACT), chains(false), max_sweeps(100), tolerance(1e-6), comm_mode(COMM_COUNTS),
    sweeps_done(0), unconverged_steps(0), cascades(0), last_solve_step(-1), activation(1e-9), separation(0.0), reach(0.0),
    whole_network(true), max_overlap(0.5), faults(lmp), list_choice(LIST_CONTACTS)
{
  // the most per atom: a ghost's owner, rank and index (see pack_forward_comm)
  comm_forward = 2;
  solver.set_warm_start(true);
  // (exact: the same phases to the bit, fewer pairs looked at between them)
  solver.set_skip_unmoved(true);
  single_enable = 0;
  restartinfo = 1;
  writedata = 1;    // 'Pair Coeffs' (I I e) or with 'write_data ... pair ij' 'PairIJ Coeffs'
  no_virial_fdotr_compute = 1;    // virial is tallied pair by pair from the impulses
  nextra = NEXTRA;    // compute pair: collisions, fresh contacts, overlap sum, sweeps, unconverged,
                      // steps with a deep overlap, deepest overlap
  pvector = new double[nextra];
  for (int k = 0; k < nextra; ++k) pvector[k] = 0.0;
}

PairHardOverlap::~PairHardOverlap()
{
  delete[] pvector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(restitution);
  }
}

void PairHardOverlap::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(restitution, n, n, "pair:restitution");
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      setflag[i][j] = 0;
      restitution[i][j] = 0.0;
    }
}

// A keyword whose value is one of two words: whether it is the first (an error if neither)
bool PairHardOverlap::first_of(const char *keyword, const char *value, const char *first,
                               const char *second)
{
  if (strcmp(value, first) == 0) return true;
  if (strcmp(value, second) == 0) return false;
  error->all(FLERR, "Pair style hard/overlap {} '{}' is not '{}' or '{}'", keyword, value, first,
             second);
  return false;
}

void PairHardOverlap::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    const bool known = strcmp(arg[iarg], "sweeps") == 0 || strcmp(arg[iarg], "rule") == 0 ||
        strcmp(arg[iarg], "tolerance") == 0 || strcmp(arg[iarg], "separate") == 0 ||
        strcmp(arg[iarg], "network") == 0 || strcmp(arg[iarg], "maxoverlap") == 0 ||
        strcmp(arg[iarg], "warm") == 0 || strcmp(arg[iarg], "chains") == 0 ||
        strcmp(arg[iarg], "reach") == 0 || strcmp(arg[iarg], "neighbors") == 0;
    if (!known)
      error->all(FLERR, "Unknown pair style hard/overlap keyword '{}' (expected rule, chains, "
                 "reach, sweeps, tolerance, separate, network, maxoverlap, warm or neighbors)",
                 arg[iarg]);
    if (iarg + 2 > narg)
      error->all(FLERR, "Pair style hard/overlap keyword '{}' needs a value", arg[iarg]);
    if (strcmp(arg[iarg], "sweeps") == 0) {
      max_sweeps = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (max_sweeps < 1)
        error->all(FLERR, "Pair style hard/overlap sweeps {} must be at least 1", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "rule") == 0) {
      rule = first_of(arg[iarg], arg[iarg + 1], "contact", "overlap") ? RULE_CONTACT : RULE_OVERLAP;
    } else if (strcmp(arg[iarg], "chains") == 0) {
      chains = first_of(arg[iarg], arg[iarg + 1], "yes", "no");
    } else if (strcmp(arg[iarg], "tolerance") == 0) {
      tolerance = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(tolerance > 0.0 && tolerance < 1.0))
        error->all(FLERR, "Pair style hard/overlap tolerance {} must lie in (0,1)", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "separate") == 0) {
      separation = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(separation >= 0.0 && separation <= 1.0))
        error->all(FLERR, "Pair style hard/overlap separate {} must lie in [0,1]", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "reach") == 0) {
      reach = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(reach >= 0.0 && reach <= 1.0))
        error->all(FLERR, "Pair style hard/overlap reach {} must lie in [0,1] (a fraction of the "
                   "contact distance)", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "network") == 0) {
      whole_network = first_of(arg[iarg], arg[iarg + 1], "whole", "layers");
    } else if (strcmp(arg[iarg], "neighbors") == 0) {
      if (strcmp(arg[iarg + 1], "contacts") == 0)
        list_choice = LIST_CONTACTS;
      else if (strcmp(arg[iarg + 1], "own") == 0)
        list_choice = LIST_OWN;
      else if (strcmp(arg[iarg + 1], "lammps") == 0)
        list_choice = LIST_LAMMPS;
      else
        error->all(FLERR, "Pair style hard/overlap neighbors '{}' is not 'contacts', 'own' or 'lammps'",
                   arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "warm") == 0) {
      solver.set_warm_start(first_of(arg[iarg], arg[iarg + 1], "yes", "no"));
    } else if (strcmp(arg[iarg], "maxoverlap") == 0) {
      const bool never = strcmp(arg[iarg + 1], "none") == 0;
      max_overlap = never ? 0.0 : utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!never && !(max_overlap > 0.0 && max_overlap <= 1.0))
        error->all(FLERR, "Pair style hard/overlap maxoverlap {} must lie in (0,1] or be 'none'",
                   arg[iarg + 1]);
    }
    iarg += 2;
  }
  if (chains && rule == RULE_OVERLAP)
    error->all(FLERR, "Pair style hard/overlap chains yes needs rule contact (rule overlap "
               "never moves particles, so no collision is brought about within a step)");
}

void PairHardOverlap::set_coeff(int ilo, int ihi, int jlo, int jhi, double e)
{
  int count = 0;
  for (int i = ilo; i <= ihi; ++i)
    for (int j = MAX(jlo, i); j <= jhi; ++j) {
      restitution[i][j] = restitution[j][i] = e;
      setflag[i][j] = 1;
      ++count;
    }
  if (count == 0) error->all(FLERR, "Pair coeff for hard/overlap selects no type pair");
}

void PairHardOverlap::coeff(int narg, char **arg)
{
  if (!allocated) allocate();
  const bool from_file = narg >= 3 && strcmp(arg[0], "*") == 0 && strcmp(arg[1], "*") == 0 &&
      !utils::is_double(arg[2]);
  if (from_file) {
    coeff_from_file(narg, arg);
    return;
  }
  if (narg != 3)
    error->all(FLERR, "Pair coeff hard/overlap expects 'I J e' or '* * FILE names...', got {} arguments",
               narg);
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double e = utils::numeric(FLERR, arg[2], false, lmp);
  if (!(e >= 0.0 && e <= 1.0))
    error->all(FLERR, "Pair coeff hard/overlap: restitution {} is outside [0,1]", arg[2]);
  set_coeff(ilo, ihi, jlo, jhi, e);
}

// Reads the file on rank 0 (through LAMMPS's potential search path) and shares it.
std::string PairHardOverlap::read_potential_text(const std::string &file)
{
  std::string text;
  int len = 0;
  if (comm->me == 0) {
    FILE *fp = utils::open_potential(file, lmp, nullptr);
    if (!fp) error->one(FLERR, "Cannot open hard/overlap restitution file {}", file);
    char buf[4096];
    size_t got;
    while ((got = fread(buf, 1, sizeof(buf), fp)) > 0) text.append(buf, got);
    fclose(fp);
    len = static_cast<int>(text.size());
  }
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  text.resize(len);
  MPI_Bcast(&text[0], len, MPI_CHAR, 0, world);
  return text;
}

void PairHardOverlap::coeff_from_file(int narg, char **arg)
{
  const int ntypes = atom->ntypes;
  if (narg != 3 + ntypes)
    error->all(FLERR, "Pair coeff hard/overlap with file {} needs one material name per atom type "
               "({}), got {}", arg[2], ntypes, narg - 3);
  // read outside the try: a missing file is an Error::one on rank 0, whose exception
  // (a std::exception too) must reach main() and abort, not be caught here and turned
  // into an Error::all that only rank 0 would enter (the others wait in the broadcast)
  const std::string text = read_potential_text(arg[2]);
  wetagg::RestitutionTable table;
  try {
    table = wetagg::RestitutionTable::parse(text);
  } catch (const std::exception &err) {
    error->all(FLERR, "Pair coeff hard/overlap: file {}: {}", arg[2], err.what());
  }
  for (int i = 1; i <= ntypes; ++i)
    for (int j = i; j <= ntypes; ++j) {
      const char *a = arg[2 + i], *b = arg[2 + j];
      if (!table.has(a, b))
        error->all(FLERR, "Pair coeff hard/overlap: file {} has no restitution for materials "
                   "'{}' and '{}' (types {} {})", arg[2], a, b, i, j);
      set_coeff(i, i, j, j, table.get(a, b));
    }
}

void PairHardOverlap::init_style()
{
  wetagg::keep_output_line_buffered(lmp);    // a log opened since the load too
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Pair style hard/overlap requires per-atom diameter and mass "
               "(atom_style sphere); atom style {} has none", atom->atom_style);
  if (!comm->ghost_velocity)
    error->all(FLERR, "Pair style hard/overlap requires ghost atoms to carry velocities: "
               "use 'comm_modify vel yes'");
  // the style's own neighbor list holds the pairs LAMMPS's would, unless LAMMPS's would
  // leave some out or cover only some types: exclusions, an include group, molecules
  // (special bonds), or this style as one of pair_style hybrid's
  // (the exclusion lists themselves: Neighbor::init, which sets its 'exclude' from them,
  // comes after this)
  const bool excluding = neighbor->nex_type || neighbor->nex_group || neighbor->nex_mol;
  own_list = list_choice != LIST_LAMMPS && force->pair == this && !excluding && !neighbor->includegroup &&
      atom->molecular == Atom::ATOMIC;
  own_pairs_build = -1;
  // neighbors contacts: each step's pairs within reach of contact come from cells at that
  // step's positions, unless something needs the list with its skin: chain rounds and the
  // separation look again after the step's moves, and fixes that read neighbors() ask for
  // it in their init (which comes after this)
  contact_pairs_only = own_list && list_choice == LIST_CONTACTS && !chains && separation == 0.0;
  if (!own_list) wetagg::compat::request_size_newtoff_list(neighbor, this, instance_me);

  // particles integrated by fix binder/stokes, or held by the bridges of fix
  // binder/bridges, do not fly free after a collision
  drag_groupbits = 0;
  for (int f = 0; f < modify->nfix; ++f)
    if (wetagg::is_binder_fix(modify->fix[f]))
      drag_groupbits |= modify->fix[f]->groupbit;

  if (separation > 0.0 && !drag_groupbits)
    error->all(FLERR, "Pair style hard/overlap separate {} acts on particles held by a fix "
               "binder/stokes, but there is none", separation);

  // keeps Lees-Edwards velocities right across box flips (see fix_flip_guard.h)
  if (domain->triclinic && modify->find_fix("WETAGG_FLIPGUARD") < 0)
    modify->add_fix("WETAGG_FLIPGUARD all WETAGG/FLIPGUARD");

  // the cutoff of each type pair is the largest contact distance present
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0);
  // a point particle (diameter 0) would pass through all others unseen, a massless one
  // make the impulses 0/0: refuse both for the types this style collides (under
  // pair_style hybrid, those it has coefficients for)
  std::vector<char> covered(ntypes + 1, 0);
  for (int t = 1; t <= ntypes; ++t)
    for (int u = 1; u <= ntypes; ++u)
      if (setflag[MIN(t, u)][MAX(t, u)]) covered[t] = 1;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (covered[atom->type[i]] && !(atom->radius[i] > 0.0 && atom->rmass[i] > 0.0))
      error->one(FLERR, "Pair style hard/overlap: atom {} (type {}) has diameter {} and mass {}; "
                 "colliding particles need both positive", atom->tag[i], atom->type[i],
                 2.0 * atom->radius[i], atom->rmass[i]);
    local[atom->type[i]] = MAX(local[atom->type[i]], atom->radius[i]);
  }
  maxrad.assign(ntypes + 1, 0.0);
  MPI_Allreduce(local.data(), maxrad.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);

  // reach: the pairs short of contact come from the neighbor list, which holds every pair
  // within the contact distance plus the skin when it is built
  double widest = 0.0;
  for (int t = 1; t <= ntypes; ++t) widest = MAX(widest, 2.0 * maxrad[t]);
  contact_reach = reach * widest;
  if (reach > 0.0 && reach * widest > neighbor->skin)
    error->all(FLERR, "Pair style hard/overlap reach {} needs a neighbor skin of at least {} (reach "
               "times the largest contact distance, {}); the skin is {}", reach, reach * widest,
               widest, neighbor->skin);
}

// Says in the log where the pairs come from, once for each change (fixes' init, after this
// style's, may ask for the list with its skin)
void PairHardOverlap::setup()
{
  const int source = contact_pairs_only ? LIST_CONTACTS : own_list ? LIST_OWN : LIST_LAMMPS;
  if (source == logged_source) return;
  logged_source = source;
  if (comm->me != 0) return;
  if (source == LIST_CONTACTS)
    utils::logmesg(lmp, "Pair hard/overlap: each step's pairs come from cells, within contact{} "
                   "(neighbors contacts)\n", reach > 0.0 ? " and reach" : "");
  else if (source == LIST_OWN)
    utils::logmesg(lmp, "Pair hard/overlap: pairs from the style's own neighbor list, made at each "
                   "neighbor build{}\n", list_choice == LIST_CONTACTS ? " (neighbors contacts: "
                   "chains, separate or a fix reads the list)" : "");
  else
    utils::logmesg(lmp, "Pair hard/overlap: pairs from LAMMPS's neighbor list{}\n",
                   list_choice == LIST_LAMMPS ? "" : " (exclusions, an include group, molecules or "
                   "pair_style hybrid)");
}

// The pairs the step's collisions come from: those within reach of contact at this step's
// positions (neighbors contacts), else the neighbor list with its skin
wetagg::NeighborPairs PairHardOverlap::step_pairs()
{
  if (!contact_pairs_only) return neighbors();
  // (every pair within the contact distance plus the reach, the same in the same order as
  // the list with a skin yields them: each particle's neighbors come in ascending index)
  contact_pairs.build(atom->x, atom->radius, atom->nlocal, atom->nlocal + atom->nghost, contact_reach);
  return wetagg::NeighborPairs::of(contact_pairs);
}

void PairHardOverlap::want_neighbors()
{
  contact_pairs_only = false;
}

wetagg::NeighborPairs PairHardOverlap::neighbors()
{
  if (!own_list) return wetagg::NeighborPairs::of(list);
  // (every neighbor build counts one call, the setup's too; atoms change places only then)
  if (own_pairs_build != neighbor->ncalls) {
    own_pairs.build(atom->x, atom->radius, atom->nlocal, atom->nlocal + atom->nghost, neighbor->skin);
    own_pairs_build = neighbor->ncalls;
  }
  return wetagg::NeighborPairs::of(own_pairs);
}

double PairHardOverlap::init_one(int i, int j)
{
  if (!setflag[i][j])
    error->all(FLERR, "Pair hard/overlap: restitution for atom types {} and {} is not set "
               "(there is no mixing rule)", i, j);
  restitution[j][i] = restitution[i][j];
  return maxrad[i] + maxrad[j];
}

// Fills c for the pair (i, j) from positions and velocities; whether the two overlap.
static bool overlapping(int i, int j, double **x, double **v, const double *radius, wetagg::PairContact &c)
{
  c.contact = radius[i] + radius[j];
  for (int k = 0; k < 3; ++k) c.delta[k] = x[i][k] - x[j][k];
  c.rsq = c.delta[0] * c.delta[0] + c.delta[1] * c.delta[1] + c.delta[2] * c.delta[2];
  if (c.rsq >= c.contact * c.contact || c.rsq == 0.0) return false;
  for (int k = 0; k < 3; ++k) c.dv[k] = v[i][k] - v[j][k];
  return true;
}

void PairHardOverlap::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (already_solved()) return;

  double **x = atom->x;
  double **v = atom->v;
  const double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double dt = update->dt;

  last_step = wetagg::OverlapStats();
  solver.clear();
  faults.begin_step();
  faults.check_atoms("hard/overlap");

  const wetagg::NeighborPairs pairs = step_pairs();
  const int inum = pairs.inum;
  const int *ilist = pairs.ilist;
  const int *numneigh = pairs.numneigh;
  int **firstneigh = pairs.firstneigh;

  // 1. every pair that overlaps after the drift and approaches
  wetagg::PairContact c;
  for (int ii = 0; ii < inum; ++ii) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!overlapping(i, j, x, v, radius, c)) {
        if (reach > 0.0) add_near(i, j, c, v, dt);
        continue;
      }
      const double r = sqrt(c.rsq);
      faults.note_overlap((c.contact - r) / c.contact, atom->tag[i], atom->tag[j], x[i]);
      const wetagg::ContactTiming timing = wetagg::contact_timing(c, dt, r);
      if (!add_pair(i, j, c, r, timing)) continue;
      // a pair with a ghost is seen on two ranks (or from both periodic images): each
      // sighting counts one half
      last_step.add_collision(timing.fresh, (c.contact - r) / c.contact, j < nlocal ? 1.0 : 0.5);
    }
  }

  double fastest = 0.0;
  if (chains) pressed.assign(nlocal, 0);
  bool converged = solve_step(nlocal, nall, fastest);
  apply_solution(nlocal);
  // chains yes: collisions that the corrections of fresh collisions brought about later in
  // the same step (a disk bounced off one partner runs into another), in further rounds
  for (int round = 0; chains && round < MAX_CHAIN_ROUNDS; ++round) {
    if (!next_chain_round(nlocal, fastest)) break;
    double round_fastest = 0.0;
    converged = solve_step(nlocal, nall, round_fastest) && converged;
    fastest = MAX(fastest, round_fastest);
    apply_solution(nlocal);
  }
  if (!converged) ++unconverged_steps;    // once per step, whichever of its rounds missed
  faults.end_step("hard/overlap", max_overlap, converged, fastest, sweeps_done);

  if (separation > 0.0) separate_binder_pairs(nlocal);

  pvector[NCOLL] = last_step.collisions;
  pvector[NFRESH] = last_step.fresh;
  pvector[OVERLAP_SUM] = last_step.overlap_sum;
  // summed over ranks by compute pair, so only rank 0 reports the (global) counts
  pvector[NSWEEPS] = comm->me == 0 ? sweeps_done : 0.0;
  report_run_counts();
  pvector[DEEPEST] = comm->me == 0 ? faults.last_deepest : 0.0;
  last_solve_step = update->ntimestep;
}

// Adds an overlapping pair to the solver: as a collision if it approaches, else as a pair
// that the step's collisions may push into approach.
bool PairHardOverlap::add_pair(int i, int j, const wetagg::PairContact &c, double r,
                               const wetagg::ContactTiming &timing)
{
  // rule contact: a fresh collision acts with the normal and centre distance of the
  // moment of contact; rule overlap (Hopkins & Louge as published): at the overlap
  // a binder-held particle is not in free flight, so its collision acts at the
  // current positions (which also keeps the angular momentum of such pairs exact)
  const bool free_flight = !(drag_groupbits & (atom->mask[i] | atom->mask[j]));
  if (rule == RULE_CONTACT && timing.fresh && free_flight)
    return solver.add(i, j, timing.normal, c.contact, timing.since, c.dv, atom->rmass[i], atom->rmass[j],
                      restitution[atom->type[i]][atom->type[j]]);
  return add_at_overlap(i, j, c, r, true);
}

// reach: a pair short of contact by less than reach x its contact distance is a candidate
// that collides, later in the step, once the step's collisions push it into approaching
// fast enough to close its gap in the next drift (and faster than it approached before
// them, so that a pair flying in freely still meets its partner as a fresh collision of a
// later step). In continuous time such a push reaches it within the step; in a fixed step it
// would arrive only a step later, so a push travels through a dense region one gap per
// step. Pairs of two binder-held particles are left out: the binder's own contacts (fix
// binder/bridges speculative) or the network answer theirs.
void PairHardOverlap::add_near(int i, int j, const wetagg::PairContact &c, double **v, double dt)
{
  // c: as overlapping() left it for a pair that does not overlap (contact, delta, rsq)
  if ((drag_groupbits & atom->mask[i]) && (drag_groupbits & atom->mask[j])) return;
  // most neighbors lie beyond the reach: skip them before the square root (the margin keeps
  // every pair the exact test below would take)
  const double limit = c.contact * (1.0 + reach);
  if (c.rsq > limit * limit * (1.0 + 1e-9)) return;
  const double r = sqrt(c.rsq);
  if (!(r >= c.contact && r < limit)) return;
  const double n[3] = {c.delta[0] / r, c.delta[1] / r, c.delta[2] / r};
  const double g = (v[i][0] - v[j][0]) * n[0] + (v[i][1] - v[j][1]) * n[1] + (v[i][2] - v[j][2]) * n[2];
  solver.add_candidate(i, j, n, r, atom->rmass[i], atom->rmass[j], restitution[atom->type[i]][atom->type[j]],
                       false, MAX((r - c.contact) / dt, -g));
}

// The pair at its overlapped positions: a collision if 'collide' and it approaches, else a
// candidate.
bool PairHardOverlap::add_at_overlap(int i, int j, const wetagg::PairContact &c, double r, bool collide)
{
  const double *rmass = atom->rmass;
  const double e = restitution[atom->type[i]][atom->type[j]];
  const double n[3] = {c.delta[0] / r, c.delta[1] / r, c.delta[2] / r};
  const bool network = whole_network && e == 0.0 && (drag_groupbits & atom->mask[i]) &&
      (drag_groupbits & atom->mask[j]);
  const bool added = collide && solver.add(i, j, n, r, 0.0, c.dv, rmass[i], rmass[j], e, network);
  if (!added) solver.add_candidate(i, j, n, r, rmass[i], rmass[j], e, network);
  return added;
}

// chains yes, between two rounds of a step: a particle that a fresh collision of the round
// moved on from contact may now overlap a partner it met after that bounce. Every such
// pair that approaches (beyond the activation threshold) collides in the next round, timed
// within the window since the particle's bounce; every other overlapping pair is a
// candidate, as in the first round. Ghosts get the owners' new positions, velocities and
// windows first. Returns whether any rank added a collision.
bool PairHardOverlap::next_chain_round(int nlocal, double fastest)
{
  const int nall = nlocal + atom->nghost;
  chain_window.assign(nall, 0.0);
  for (const auto &ct : solver.contacts())
    if (ct.impulse > 0.0 && ct.since <= 0.0) {
      if (ct.i < nlocal) pressed[ct.i] = 1;
      if (ct.j < nlocal) pressed[ct.j] = 1;
    }
  for (const auto &ct : solver.contacts()) {
    if (ct.impulse <= 0.0 || ct.since <= 0.0) continue;
    for (const int end : {ct.i, ct.j})
      if (end < nlocal && !pressed[end] && inv_mass[end] > 0.0)
        chain_window[end] = MAX(chain_window[end], ct.since);
  }
  comm->forward_comm();
  comm_mode = COMM_WINDOW;
  wetagg::compat::forward_comm(comm, this);

  double **x = atom->x;
  double **v = atom->v;
  const double *radius = atom->radius;
  const double threshold = MAX(activation, tolerance) * fastest;
  solver.clear();
  int added_local = 0;
  wetagg::PairContact c;
  const wetagg::NeighborPairs pairs = neighbors();
  for (int ii = 0; ii < pairs.inum; ++ii) {
    const int i = pairs.ilist[ii];
    const int *jlist = pairs.firstneigh[i];
    for (int jj = 0; jj < pairs.numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!overlapping(i, j, x, v, radius, c)) continue;
      const double r = sqrt(c.rsq);
      const double window = MAX(chain_window[i], chain_window[j]);
      const double gn = (c.delta[0] * c.dv[0] + c.delta[1] * c.dv[1] + c.delta[2] * c.dv[2]) / r;
      if (window <= 0.0 || gn >= -threshold) {
        add_at_overlap(i, j, c, r, false);    // not brought about by this round
        continue;
      }
      if (!add_pair(i, j, c, r, wetagg::contact_timing(c, window, r))) continue;
      ++added_local;
      last_step.add_collision(true, (c.contact - r) / c.contact, j < nlocal ? 1.0 : 0.5);
    }
  }
  int added = 0;
  MPI_Allreduce(&added_local, &added, 1, MPI_INT, MPI_MAX, world);
  return added != 0;
}

// Steps 2 and 3 of compute(): solves the pairs added to the solver, phase after phase, into
// the velocity increments dv; fastest is the step's largest approach speed.
bool PairHardOverlap::solve_step(int nlocal, int nall, double &fastest)
{
  double **v = atom->v;
  const double *rmass = atom->rmass;
  // 2. solve; then overlapping pairs that those collisions pushed into approach collide
  // in turn (later in the same step), and so on until none is left: an impact on an
  // agglomerate travels through its contacts before the next drift
  inv_mass.resize(nall);
  for (int i = 0; i < nall; ++i) inv_mass[i] = 1.0 / rmass[i];
  dv.assign(3 * static_cast<size_t>(nall), 0.0);
  // the step's fastest approach sets the tolerance and the activation threshold; the largest
  // velocity component sets their floor: a relative velocity is computed from velocities
  // of that size, so a miss within its rounding cannot be resolved and counts as met
  double largest_local[2] = {solver.largest_approach(), 0.0}, largest[2] = {0.0, 0.0};
  for (int i = 0; i < nall; ++i)
    for (int k = 0; k < 3; ++k) largest_local[1] = MAX(largest_local[1], fabs(v[i][k]));
  MPI_Allreduce(largest_local, largest, 2, MPI_DOUBLE, MPI_MAX, world);
  fastest = largest[0];
  const double rounding = ROUNDOFF * largest[1];
  const double accept = MAX(tolerance * fastest, rounding);
  const double threshold = MAX(MAX(activation, tolerance) * fastest, rounding);
  sweeps_done = 0;
  bool converged = true;
  // flags of the phase about to be solved, or'ed over ranks (ContactSolver::phase_flags);
  // the first phase is followed by an exchange in any case
  const int first_flags = solver.phase_flags(nlocal) | wetagg::ContactSolver::PHASE_SHARED;
  int flags = 0;
  MPI_Allreduce(&first_flags, &flags, 1, MPI_INT, MPI_BOR, world);
  shared.assign(nlocal, 0);
  direct_images = comm->nprocs == 1;
  find_owners(nlocal, nall);
  list_phase_atoms(nlocal);
  bool cut_short = false;
  while (true) {
    converged = solve_contacts(nlocal, nall, accept, flags & wetagg::ContactSolver::PHASE_GHOSTS);
    // nothing collided, nothing was pushed; and a pair counts as pushed into approach only
    // beyond what the solver tolerance leaves
    if (fastest <= 0.0) break;
    if (sweeps_done >= max_sweeps) {
      // the budget ran out as this phase converged: the step is complete only if the phase
      // pushed no pair into approach (else the cascade was cut short, and the step is
      // reported as unconverged, naming the pair left approaching fastest)
      cut_short = converged && !cascade_complete(threshold, flags);
      converged = converged && !cut_short;
      break;
    }
    if (flags & wetagg::ContactSolver::PHASE_SHARED) exchange(COMM_INCREMENTS);
    int pushed = 0;
    if (whole_network) {
      const int pushed_local = solver.network_pushed(v, dv.data(), threshold) ? 1 : 0;
      MPI_Allreduce(&pushed_local, &pushed, 1, MPI_INT, MPI_MAX, world);
    }
    // one reduction: whether any rank added a pair, and the new phase's flags
    const int added_local = solver.activate(v, dv.data(), threshold, pushed != 0);
    const int next_local = (added_local > 0 ? PHASE_ADDED : 0) | solver.phase_flags(nlocal, shared.data());
    MPI_Allreduce(&next_local, &flags, 1, MPI_INT, MPI_BOR, world);
    if (!(flags & PHASE_ADDED)) break;
    solver.begin_phase();
    // (a phase with neither a ghost nor an atom that has images exchanges nothing; a ghost
    // sets PHASE_SHARED too)
    if (flags & wetagg::ContactSolver::PHASE_SHARED)
      list_phase_atoms(nlocal);
    else
      phase_ghosts.clear(), phase_imaged.clear(), phase_sent.clear();
    warm_start(nlocal, flags);
    ++cascades;
  }
  if (!converged && !cut_short) {
    double miss = 0.0;
    const int k = solver.worst_contact(v, dv.data(), miss);
    if (k >= 0)
      faults.note_unconverged(miss, atom->tag[solver.contacts()[k].i], atom->tag[solver.contacts()[k].j]);
  }
  return converged;
}

// After a phase that converged as the step's budget of sweeps ran out: whether it left no
// pair pushed into approach beyond the threshold on any rank (else the pair approaching
// fastest is noted for the warning). flags: the phase's, or'ed over ranks.
bool PairHardOverlap::cascade_complete(double threshold, int flags)
{
  if (flags & wetagg::ContactSolver::PHASE_SHARED) exchange(COMM_INCREMENTS);
  int i = -1, j = -1;
  double speed = 0.0;
  const int left_local = solver.left_pushed(atom->v, dv.data(), threshold, i, j, speed) ? 1 : 0;
  int left = 0;
  MPI_Allreduce(&left_local, &left, 1, MPI_INT, MPI_MAX, world);
  if (left_local) faults.note_unconverged(speed, atom->tag[i], atom->tag[j], true);
  return left == 0;
}

// Adds the solved increments to the owned atoms' velocities and, for rule contact, moves the
// particles of fresh collisions on from contact (step 4); tallies the collisional stress
// (step 5) of the contacts solved.
void PairHardOverlap::apply_solution(int nlocal)
{
  double **x = atom->x;
  double **v = atom->v;
  const int nall = nlocal + atom->nghost;
  const double dt = update->dt;
  for (int i = 0; i < nlocal; ++i)
    for (int k = 0; k < 3; ++k) v[i][k] += dv[3 * i + k];

  // 4. rule contact: since a fresh collision happened at contact, the particles have
  // been moving apart with their new velocities for the rest of the step
  // (particles held by a binder are not in free flight: their integrator moves them)
  if (rule == RULE_CONTACT) {
    dx.assign(3 * static_cast<size_t>(nlocal), 0.0);
    if (drag_groupbits) {
      const int *mask = atom->mask;
      for (int i = 0; i < nall; ++i)
        if (mask[i] & drag_groupbits) inv_mass[i] = 0.0;
    }
    // chains: a particle pressed in an earlier round of the step stays where it is
    for (int i = 0; i < nlocal && chains; ++i)
      if (pressed[i]) inv_mass[i] = 0.0;
    solver.displacements(dx.data(), inv_mass.data(), nlocal);
    for (int i = 0; i < nlocal; ++i)
      for (int k = 0; k < 3; ++k) x[i][k] += dx[3 * i + k];
  }

  // 5. collisional stress: each impulse spread over the step acts as a force P n / dt
  // between centres 'arm' apart
  if (evflag)
    for (const auto &ct : solver.contacts()) {
      if (ct.impulse <= 0.0) continue;
      ev_tally(ct.i, ct.j, nlocal, 0, 0.0, 0.0, ct.impulse / (ct.arm * dt), ct.arm * ct.n[0],
               ct.arm * ct.n[1], ct.arm * ct.n[2]);
    }
}

// The setup pass of a run that starts at the step of the last solve (the next run in the
// same process, or the first after read_restart of a file written then) has nothing to do:
// that solve left the configuration as the next drift needs it. Solving again would act
// on the pairs the tolerance left slightly approaching, which an uninterrupted run meets
// only after the drift, so a split run would part from the uninterrupted one. The values
// of compute pair are then those of an empty step (with the counts kept since the style
// was defined), as the setup pass has always reported; there is no collisional stress at
// that instant.
bool PairHardOverlap::already_solved()
{
  if (!update->setupflag || last_solve_step != update->ntimestep) return false;
  last_step = wetagg::OverlapStats();
  solver.clear();
  for (int k = 0; k < nextra; ++k) pvector[k] = 0.0;
  report_run_counts();
  return true;
}

// The counts kept since the style was defined (compute pair elements 5 and 6): global, so
// only rank 0 reports them (compute pair sums its vector over the ranks).
void PairHardOverlap::report_run_counts()
{
  const bool me0 = comm->me == 0;
  pvector[NUNCONVERGED] = me0 ? static_cast<double>(unconverged_steps) : 0.0;
  pvector[NDEEP] = me0 ? static_cast<double>(faults.deep_steps) : 0.0;
}

// With 'warm yes': the new phase starts from its pairs' impulses of the phase before,
// scaled to fit this phase's push (ContactSolver::warm_start); dvy is the scratch for the
// direction's increments, which go to the ghosts only where a pair of the phase has one.
// flags: the phase's flags or'ed over ranks (ContactSolver::phase_flags).
void PairHardOverlap::warm_start(int nlocal, int flags)
{
  if (!(flags & wetagg::ContactSolver::WARM_ANY)) return;    // also: warm no
  dvy.resize(dv.size());
  solver.warm_direction(inv_mass.data(), dvy.data(), nlocal);
  const bool ghosts = flags & wetagg::ContactSolver::PHASE_GHOSTS;
  if (ghosts) exchange(COMM_DIRECTION);
  double local[2] = {0.0, 0.0}, terms[2] = {0.0, 0.0};
  solver.warm_terms(atom->v, dv.data(), dvy.data(), nlocal, local);
  MPI_Allreduce(local, terms, 2, MPI_DOUBLE, MPI_SUM, world);
  solver.warm_apply(wetagg::ContactSolver::warm_scale(terms), inv_mass.data(), dv.data(), nlocal);
  if (ghosts) exchange(COMM_INCREMENTS);
}

// One solve: coupling sums (shared with ghosts) set the relaxation; a first Jacobi sweep
// gives isolated pairs their exact outcome; coupled pairs are then solved by accelerated
// projected gradient until every target is met to 'accept' (a velocity) or the step's
// budget of sweeps is spent. The increments of the impulses (dv) go to the ghosts every
// iteration; the residual is checked every fourth.
bool PairHardOverlap::solve_contacts(int nlocal, int nall, double accept, bool phase_ghosts)
{
  double **v = atom->v;
  solver.coupling(nall, counts);
  // a ghost's sums come from its owner; where no pair of the phase has a ghost on any rank
  // (an agglomerate's network inside one domain), nobody reads them
  if (phase_ghosts) exchange(COMM_COUNTS);
  // one reduction: whether any pair is coupled to another (else the sweep below is exact),
  // and whether a coupled pair has a ghost on some rank: the iterations read the
  // increments of the coupled pairs' particles only, so where none is a ghost (an
  // agglomerate inside one rank's domain, away from periodic images) the exchanges between
  // iterations carry nothing anyone reads
  const int coupled_local[2] = {solver.set_weights(counts, inv_mass.data()) ? 1 : 0,
                                solver.coupled_ghosts(nlocal) ? 1 : 0};
  int coupled[2] = {0, 0};
  MPI_Allreduce(coupled_local, coupled, 2, MPI_INT, MPI_MAX, world);
  const int multi = coupled[0], ghosts = coupled[1];
  solver.sweep(v, dv.data(), inv_mass.data(), nlocal);
  ++sweeps_done;
  if (!multi) return true;

  // (while the iterations run they work on the solver's copies of their particles' rows:
  // the owned ones go to dv before an exchange sends them, and the ghosts' come back after
  // it; before and after the iterations both calls do nothing). With 'sum', the exchange
  // carries it (see sums_travel).
  auto exchange_ghosts = [&](double *sum = nullptr) {
    if (!ghosts) return;
    solver.apgd_publish();
    exchange(COMM_INCREMENTS, sum);
    solver.apgd_collect();
  };
  exchange_ghosts();
  double worst = 0.0, local = solver.residual(v, dv.data());
  MPI_Allreduce(&local, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  if (worst <= accept) return true;
  // (an exchange reads only the owned rows that ghosts copy, marked in 'shared')
  solver.apgd_begin(v, dv.data(), nlocal, nall, inv_mass.data(), ghosts ? shared.data() : nullptr);
  bool met = false;
  while (sweeps_done < max_sweeps && !met) {
    const double part = solver.apgd_gradient_step();
    // the ghosts' new increments, for the extrapolation (each rank extrapolates its ghosts'
    // rows as their owners do) and for the residual; one exchange per iteration, which
    // carries the restart sum where it reaches every rank
    double restart = part;
    const bool carried = ghosts && sums_travel;
    exchange_ghosts(carried ? &restart : nullptr);
    if (!carried) MPI_Allreduce(&part, &restart, 1, MPI_DOUBLE, MPI_SUM, world);
    solver.apgd_advance(restart);
    ++sweeps_done;
    if (sweeps_done % 4 == 0 || sweeps_done >= max_sweeps) {
      local = solver.residual(v, dv.data());
      MPI_Allreduce(&local, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
      met = worst <= accept;
    }
  }
  solver.apgd_end();    // (dv as the iterations left it)
  return met;
}

// Each ghost's owner (its rank and index there), from one forward communication that sends
// them (a ghost filled from an earlier ghost passes that one's owner on); on several ranks
// the owners then learn who holds their atoms. 'shared': the owned atoms that ghosts copy.
void PairHardOverlap::find_owners(int nlocal, int nall)
{
  direct.owners.begin(comm->me, nlocal, nall - nlocal);
  comm_mode = COMM_OWNERS;
  wetagg::compat::forward_comm(comm, this);
  direct.owners.finish();
  if (!direct_images) direct.connect(world);
  for (int i = 0; i < nlocal; ++i) shared[i] = direct.owners.copied(i) ? 1 : 0;
  // (a global decision: every rank must exchange at the same points)
  const int complete_local = !direct_images && direct.complete() ? 1 : 0;
  int complete = 0;
  MPI_Allreduce(&complete_local, &complete, 1, MPI_INT, MPI_MIN, world);
  sums_travel = complete != 0;
}

// The atoms of the phase about to be solved, marked in 'listed' (the rows an exchange on
// several ranks sends: no other owned atom's change in the phase); on one rank also the
// lists of its ghosts and of its owned atoms with images.
void PairHardOverlap::list_phase_atoms(int nlocal)
{
  listed.begin(nlocal + atom->nghost);
  phase_ghosts.clear();
  phase_imaged.clear();
  phase_sent.clear();
  const auto &entries = solver.contacts();
  for (std::size_t k = solver.phase_begin(); k < entries.size(); ++k)
    for (const int p : {entries[k].i, entries[k].j}) {
      if (listed.marked(p)) continue;
      listed.mark(p);
      if (!direct_images) {
        if (p < nlocal && direct.owners.copied(p)) phase_sent.push_back(p);
        continue;
      }
      if (p >= nlocal)
        phase_ghosts.push_back(p);
      else if (direct.owners.has_images(p))
        phase_imaged.push_back(p);
    }
}

// The solver's exchanges of per-atom rows from owners to ghosts. On one rank: the phase's
// ghosts' rows from their owners (all that the phase reads of ghosts), and for increments
// also every image of the phase's atoms (the only owners whose increments changed). On
// several ranks: the rows of the phase's owned atoms that ghosts copy, straight to the ranks
// holding those ghosts (ghost_exchange.h). Either way a ghost whose increments change is
// marked as moved: its pairs here may have been pushed.
void PairHardOverlap::exchange(decltype(comm_mode) mode, double *sum)
{
  comm_mode = mode;
  double *rows = exchanged_rows();
  const int width = exchanged_width();
  auto take = [&](int g, const double *row) {
    double *dst = rows + static_cast<std::size_t>(width) * g;
    if (mode == COMM_INCREMENTS && (dst[0] != row[0] || dst[1] != row[1] || dst[2] != row[2]))
      solver.mark_moved(g);
    std::copy_n(row, width, dst);
  };
  if (!direct_images) return direct.exchange(world, rows, width, phase_sent, take, sum);
  auto row_of = [&](int p) { return rows + static_cast<std::size_t>(width) * p; };
  for (const int g : phase_ghosts) take(g, row_of(direct.owners.owner_index(g)));
  if (mode != COMM_INCREMENTS) return;
  for (const int p : phase_imaged)
    for (const int *g = direct.owners.images_begin(p); g != direct.owners.images_end(p); ++g) take(*g, row_of(p));
}

// Optional: moves overlapping pairs of binder-held particles apart by a fraction of their
// overlap (core/binder_separation.h). All shifts come from the positions after the step's
// collisions and are applied together (order-independent). A pair with a ghost is in the
// lists of both owners, each of which moves only its own particle.
void PairHardOverlap::separate_binder_pairs(int nlocal)
{
  double **x = atom->x;
  const int *mask = atom->mask;
  const double *radius = atom->radius, *rmass = atom->rmass;
  dx.assign(3 * static_cast<size_t>(nlocal), 0.0);
  const wetagg::NeighborPairs pairs = neighbors();
  for (int ii = 0; ii < pairs.inum; ++ii) {
    const int i = pairs.ilist[ii];
    if (!(mask[i] & drag_groupbits)) continue;
    const int *jlist = pairs.firstneigh[i];
    for (int jj = 0; jj < pairs.numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & drag_groupbits)) continue;
      const double delta[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      wetagg::separate_pair(delta, radius[i] + radius[j], rmass[i], rmass[j], separation,
                            &dx[3 * i], j < nlocal ? &dx[3 * j] : nullptr);
    }
  }
  for (int i = 0; i < nlocal; ++i)
    for (int k = 0; k < 3; ++k) x[i][k] += dx[3 * i + k];
}

// LAMMPS's forward communication carries, for the solver, what each ghost needs to know
// once per step: which rank's atom it copies (COMM_OWNERS); the rows themselves go through
// PairHardOverlap::exchange. Chains send each atom's bounce window (COMM_WINDOW). Neither
// changes under periodic or Lees-Edwards shifts.
int PairHardOverlap::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  if (comm_mode == COMM_OWNERS) {
    for (int ii = 0; ii < n; ++ii) {
      int rank = 0, index = 0;
      direct.owners.owner_of(list[ii], rank, index);
      buf[2 * ii] = rank;
      buf[2 * ii + 1] = index;
    }
    return 2 * n;
  }
  for (int ii = 0; ii < n; ++ii) buf[ii] = chain_window[list[ii]];
  return n;
}

void PairHardOverlap::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; ++k) {
    if (comm_mode == COMM_OWNERS)
      direct.owners.set_owner(first + k, static_cast<int>(buf[2 * k]), static_cast<int>(buf[2 * k + 1]));
    else
      chain_window[first + k] = buf[k];
  }
}

// The rows an exchange of the solver's carries (counts, increments or those of the warm
// start's direction), and how many numbers each has.
double *PairHardOverlap::exchanged_rows()
{
  if (comm_mode == COMM_COUNTS) return counts.data();
  return comm_mode == COMM_DIRECTION ? dvy.data() : dv.data();
}

int PairHardOverlap::exchanged_width() const
{
  return comm_mode == COMM_COUNTS ? wetagg::ContactSolver::COUPLING_SUMS : 3;
}

/* ----------------------------------------------------------------------
   Restart data (written by rank 0). Format 2 begins with a negative marker, which a file
   of format 1 (no marker: it began with setflag[1][1], 0 or 1) cannot hold:
     int RESTART_MARKER, int version, bigint unconverged_steps, cascades, last_solve_step,
     (format 3:) bigint steps with a deep overlap, then for each I <= J: int setflag,
     double e if set. Formats 1 and 2 are still read (the deep-overlap count starts at 0).
   The settings of pair_style are not stored (give pair_style again to change them).
------------------------------------------------------------------------- */

static constexpr int RESTART_MARKER = -20210929;
static constexpr int RESTART_VERSION = 3;

void PairHardOverlap::write_restart(FILE *fp)
{
  const int head[2] = {RESTART_MARKER, RESTART_VERSION};
  fwrite(head, sizeof(int), 2, fp);
  const bigint counters[4] = {unconverged_steps, cascades, last_solve_step, faults.deep_steps};
  fwrite(counters, sizeof(bigint), 4, fp);
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(&restitution[i][j], sizeof(double), 1, fp);
    }
}

void PairHardOverlap::read_restart(FILE *fp)
{
  allocate();
  const int me = comm->me;
  int first = 0, version = 1;
  if (me == 0) utils::sfread(FLERR, &first, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&first, 1, MPI_INT, 0, world);
  if (first == RESTART_MARKER) {
    if (me == 0) utils::sfread(FLERR, &version, sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&version, 1, MPI_INT, 0, world);
    if (version != 2 && version != RESTART_VERSION)
      error->all(FLERR, "Pair style hard/overlap: restart data of format {} (this WETAGG reads "
                 "formats 1 to {}): the file was written by another WETAGG version", version,
                 RESTART_VERSION);
    const int ncounters = version == 2 ? 3 : 4;
    bigint counters[4] = {0, 0, -1, 0};
    if (me == 0) utils::sfread(FLERR, counters, sizeof(bigint), ncounters, fp, nullptr, error);
    MPI_Bcast(counters, 4, MPI_LMP_BIGINT, 0, world);
    unconverged_steps = counters[0];
    cascades = counters[1];
    last_solve_step = counters[2];
    faults.deep_steps = counters[3];
  } else if (first != 0 && first != 1) {
    error->all(FLERR, "Pair style hard/overlap: restart data begins with {}, neither a format "
               "marker nor a setflag: not a hard/overlap restart", first);
  }
  // format 1 (no counters): the count of unconverged steps starts from zero, and the
  // first run's setup solves once more, as it did when the file was written
  report_run_counts();
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) {
      if (first == RESTART_MARKER || i > 1 || j > 1) {
        if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
        MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      } else {
        setflag[i][j] = first;    // format 1: the word already read
      }
      if (!setflag[i][j]) continue;
      if (me == 0) utils::sfread(FLERR, &restitution[i][j], sizeof(double), 1, fp, nullptr, error);
      MPI_Bcast(&restitution[i][j], 1, MPI_DOUBLE, 0, world);
      restitution[j][i] = restitution[i][j];
    }
}

// Data files: as pair_coeff takes them (I J e); there is no mixing rule, so with several
// types only 'write_data ... pair ij' keeps the cross coefficients
void PairHardOverlap::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; ++i) fmt::print(fp, "{} {:.17g}\n", i, restitution[i][i]);
}

void PairHardOverlap::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) fmt::print(fp, "{} {} {:.17g}\n", i, j, restitution[i][j]);
}

void *PairHardOverlap::extract(const char *name, int &dim)
{
  if (strcmp(name, "e") == 0) {
    dim = 2;
    return (void *) restitution;
  }
  return nullptr;
}
