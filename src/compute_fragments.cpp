/* ----------------------------------------------------------------------
   WETAGG: compute fragments.

   Every invocation gathers on every rank (MPI_Allgatherv) the group's atoms (ID, mass,
   position unwrapped by its image flags, diameter) and the bridges that fix
   binder/bridges holds on them (pairs of IDs: each bridge is stored once, on the atom with
   the smaller ID, so no bridge is seen twice). The atoms are sorted by ID and the bridges
   mapped to them by binary search, dropping those to atoms outside the group; a
   union-find (src/core/fragments) labels the connected components, O((N + B) log N) in
   all. Every rank then holds the same sorted data and computes the same numbers, which do
   not depend on the number of ranks or on the atoms' order (sums are taken in ID order).

   A fragment's shape is measured at positions made contiguous along its bridges: its
   smallest ID keeps its image-flag unwrapped position (as compute agglomerate has it),
   and every other member is put at the periodic image nearest to the member it is bridged
   to on a spanning tree of the fragment (lees_edwards.h image_nearest, with the box
   matrix: sheared boxes included). With consistent image flags this changes nothing; it
   matters when a particle rejoined the agglomerate across a periodic boundary.
------------------------------------------------------------------------- */

#include "compute_fragments.h"

#include "atom.h"
#include "comm.h"
#include "core/fragments.h"
#include "core/shape.h"
#include "domain.h"
#include "error.h"
#include "fix_binder_bridges.h"
#include "group.h"
#include "lees_edwards.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"
#include "wetagg_output.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>

using namespace LAMMPS_NS;

namespace {
enum { NFRAG = 0, MASS_RATIO, SINGLES, BROKEN, NATOMS, ELONGATION, ORIENTATION, NVEC };
constexpr double BROKEN_BELOW = 0.9;    // the experiments' rule: broken if m_a/m_a0 < 0.9
constexpr int NDATA = 5;                // mass, x, y, z (unwrapped), diameter

// MPI_Allgatherv of 'mine' into 'all'; returns this rank's offset in 'all'
template <class T>
int allgather(const std::vector<T> &mine, std::vector<T> &all, MPI_Datatype type, MPI_Comm world,
              int nprocs, int me)
{
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; ++p) displs[p] = displs[p - 1] + counts[p - 1];
  all.resize(static_cast<size_t>(displs[nprocs - 1]) + counts[nprocs - 1]);
  MPI_Allgatherv(const_cast<T *>(mine.data()), count, type, all.data(), counts.data(),
                 displs.data(), type, world);
  return displs[me];
}
}    // namespace

ComputeFragments::ComputeFragments(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), bridges(nullptr), mass0(0.0), d0(0.0), nmax(0)
{
  if (narg < 4)
    error->all(FLERR, "Compute {} needs the ID of a fix binder/bridges: compute ID group {} "
               "BRIDGES-FIX-ID [mass0 M0] [d0 D0]", style, style);
  fix_id = arg[3];
  bridges = find_bridges_fix();
  if (!atom->tag_enable) error->all(FLERR, "Compute {} needs atom IDs", style);

  for (int iarg = 4; iarg < narg; iarg += 2) {
    const bool is_mass = strcmp(arg[iarg], "mass0") == 0, is_d0 = strcmp(arg[iarg], "d0") == 0;
    if (!is_mass && !is_d0)
      error->all(FLERR, "Unknown compute {} keyword '{}' (expected mass0 or d0)", style, arg[iarg]);
    if (iarg + 2 > narg) error->all(FLERR, "Compute {} keyword {} needs a value", style, arg[iarg]);
    const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!(value > 0.0))
      error->all(FLERR, "Compute {} {} {} must be positive", style, arg[iarg], arg[iarg + 1]);
    (is_mass ? mass0 : d0) = value;
  }

  vector_flag = 1;
  size_vector = NVEC;
  extvector = -1;
  extlist = new int[NVEC]{1, 0, 1, 0, 1, 0, 0};    // counts are extensive, ratios and shape not
  vector = new double[NVEC];
  for (int k = 0; k < NVEC; ++k) vector[k] = 0.0;
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputeFragments::~ComputeFragments()
{
  delete[] vector;
  delete[] extlist;
  extlist = nullptr;
  memory->destroy(vector_atom);
}

FixBinderBridges *ComputeFragments::find_bridges_fix()
{
  const int ifix = modify->find_fix(fix_id);
  if (ifix < 0)
    error->all(FLERR, "Compute {}: no fix with ID '{}' (expected the ID of a fix binder/bridges)",
               style, fix_id);
  Fix *fix = modify->fix[ifix];
  if (strcmp(fix->style, "binder/bridges") != 0)
    error->all(FLERR, "Compute {}: fix {} is of style '{}', not binder/bridges", style, fix_id,
               fix->style);
  return static_cast<FixBinderBridges *>(fix);
}

void ComputeFragments::init()
{
  wetagg::keep_output_line_buffered(lmp);    // a log opened since the load too
  bridges = find_bridges_fix();              // the fix may have been replaced since
  if (!atom->radius_flag)
    error->all(FLERR, "Compute {} needs per-atom diameters (atom_style sphere)", style);
  // a dynamic group is only filled at setup: gather() checks it then
  if (!group->dynamic[igroup] && group->count(igroup) == 0)
    error->all(FLERR, "Compute {} group {} is empty", style, group->names[igroup]);
}

// Without mass0 or d0 the first run's setup measures them (before fix binder/bridges makes
// its initial bridges, which they do not depend on), so the message that reports them is
// logged before the thermo table starts
void ComputeFragments::setup()
{
  if (mass0 > 0.0 && d0 > 0.0) return;
  gather();
  set_reference();
}

/* ----------------------------------------------------------------------
   The group's atoms and their bridges, gathered on every rank and sorted by ID.
------------------------------------------------------------------------- */

void ComputeFragments::gather()
{
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  std::vector<tagint> my_ids, my_pairs;
  std::vector<double> my_data;
  double x[3];
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    my_ids.push_back(tag[i]);
    domain->unmap(atom->x[i], atom->image[i], x);
    my_data.insert(my_data.end(), {wetagg::atom_mass(atom, i), x[0], x[1], x[2], 2.0 * atom->radius[i]});
    const int nb = bridges->bridge_count(i);
    const tagint *partners = bridges->bridge_partners(i);
    for (int k = 0; k < nb; ++k) my_pairs.insert(my_pairs.end(), {tag[i], partners[k]});
  }
  const int nprocs = comm->nprocs, me = comm->me;
  std::vector<tagint> all_ids, all_pairs;
  std::vector<double> all_data;
  const int offset = allgather(my_ids, all_ids, MPI_LMP_TAGINT, world, nprocs, me);
  allgather(my_data, all_data, MPI_DOUBLE, world, nprocs, me);
  allgather(my_pairs, all_pairs, MPI_LMP_TAGINT, world, nprocs, me);

  const size_t n = all_ids.size();
  if (n == 0) error->all(FLERR, "Compute {} group {} is empty", style, group->names[igroup]);
  std::vector<size_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::sort(perm.begin(), perm.end(), [&](size_t a, size_t b) { return all_ids[a] < all_ids[b]; });
  ids.resize(n);
  mass.resize(n);
  diam.resize(n);
  xu.resize(3 * n);
  std::vector<int> sorted_of(n);
  for (size_t s = 0; s < n; ++s) {
    const size_t g = perm[s];
    sorted_of[g] = static_cast<int>(s);
    ids[s] = all_ids[g];
    mass[s] = all_data[NDATA * g];
    for (int k = 0; k < 3; ++k) xu[3 * s + k] = all_data[NDATA * g + 1 + k];
    diam[s] = all_data[NDATA * g + 4];
  }
  local_index.resize(my_ids.size());
  for (size_t k = 0; k < my_ids.size(); ++k) local_index[k] = sorted_of[offset + k];
  pairs.assign(all_pairs.begin(), all_pairs.end());
}

// m_a0 = the group's mass (summed in ID order: the same on any number of ranks) and d0 =
// its major axis as compute agglomerate measures it (image-flag unwrapped centres)
void ComputeFragments::set_reference()
{
  const bool need_mass = !(mass0 > 0.0), need_d0 = !(d0 > 0.0);
  if (!need_mass && !need_d0) return;
  if (need_mass) {
    mass0 = 0.0;
    for (double m : mass) mass0 += m;
    if (!(mass0 > 0.0))
      error->all(FLERR, "Compute {}: group {} has total mass {}; give 'mass0'", style,
                 group->names[igroup], mass0);
  }
  if (need_d0) {
    const wetagg::FarthestPair far = wetagg::farthest_pair(xu, domain->dimension);
    d0 = far.a >= 0 ? far.distance + 0.5 * (diam[far.a] + diam[far.b]) : diam[0];
    if (!(d0 > 0.0))
      error->all(FLERR, "Compute {}: group {} has major axis {}; give 'd0'", style,
                 group->names[igroup], d0);
  }
  if (comm->me == 0)
    utils::logmesg(lmp, "Compute {} {}: initial agglomerate mass m_a0 = {:.10g}{}, major axis d0 = "
                   "{:.8g}{} (step {}, {} atoms)\n", style, id, mass0, need_mass ? "" : " (given)",
                   d0, need_d0 ? "" : " (given)", update->ntimestep, ids.size());
}

/* ----------------------------------------------------------------------
   Fragments of the gathered data: fills 'fragment' and, if out is given, the vector.
------------------------------------------------------------------------- */

void ComputeFragments::analyse(double *out)
{
  const int n = static_cast<int>(ids.size());
  wetagg::Fragments f;
  try {
    f = wetagg::find_fragments(n, wetagg::edges_by_id(ids, pairs));
  } catch (const std::exception &err) {
    error->all(FLERR, "Compute {}: {}", style, err.what());
  }
  fragment.resize(n);
  for (int i = 0; i < n; ++i) fragment[i] = ids[f.label[i]];
  if (!out) return;

  // per fragment (indexed by its smallest member): mass, summed in ID order
  std::vector<double> fmass(n, 0.0);
  for (int i = 0; i < n; ++i) fmass[f.label[i]] += mass[i];
  int nfrag = 0, singles = 0, best = -1;
  for (int i = 0; i < n; ++i) {
    if (f.label[i] != i) continue;
    if (f.size[i] == 1) {
      ++singles;
      continue;
    }
    ++nfrag;
    if (best < 0 || fmass[i] > fmass[best]) best = i;    // ties: the smaller ID stays
  }

  double ratio = 0.0, natoms = 0.0, elongation = 0.0, orientation = 0.0;
  if (best >= 0) {
    // contiguous positions along the spanning tree, from the fragment's smallest ID
    std::vector<double> p(xu);
    for (int a : f.order) {
      if (f.label[a] != best) continue;
      const int b = f.parent[a];
      if (b < 0) continue;
      double moved[3];
      domain->unmap(&p[3 * a], wetagg::image_nearest(domain, &p[3 * a], &p[3 * b]), moved);
      for (int k = 0; k < 3; ++k) p[3 * a + k] = moved[k];
    }
    std::vector<double> points;
    std::vector<double> d;
    for (int i = 0; i < n; ++i)
      if (f.label[i] == best) {
        points.insert(points.end(), {p[3 * i], p[3 * i + 1], p[3 * i + 2]});
        d.push_back(diam[i]);
      }
    const int dim = domain->dimension;
    const wetagg::FarthestPair far = wetagg::farthest_pair(points, dim);
    const double major = far.distance + 0.5 * (d[far.a] + d[far.b]);    // 2 members at least
    const wetagg::Gyration g = wetagg::gyration(points, dim);
    const double origin[3] = {0.0, 0.0, 0.0};
    ratio = fmass[best] / mass0;
    natoms = f.size[best];
    elongation = major / d0;
    orientation = wetagg::orientation_degrees(origin, g.axis);
  }
  out[NFRAG] = nfrag;
  out[MASS_RATIO] = ratio;
  out[SINGLES] = singles;
  out[BROKEN] = ratio < BROKEN_BELOW ? 1.0 : 0.0;
  out[NATOMS] = natoms;
  out[ELONGATION] = elongation;
  out[ORIENTATION] = orientation;
}

void ComputeFragments::compute_vector()
{
  invoked_vector = update->ntimestep;
  gather();
  set_reference();    // invoked before the first run: measured now
  analyse(vector);
}

void ComputeFragments::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(vector_atom);
    nmax = atom->nmax;
    memory->create(vector_atom, nmax, "fragments:vector_atom");
  }
  gather();
  analyse(nullptr);
  const int *mask = atom->mask;
  size_t k = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    vector_atom[i] = (mask[i] & groupbit) ? static_cast<double>(fragment[local_index[k++]]) : 0.0;
}

double ComputeFragments::memory_usage()
{
  const double per_atom = sizeof(std::int64_t) * 2 + sizeof(double) * 5 + sizeof(int);
  return per_atom * ids.size() + sizeof(std::int64_t) * pairs.capacity() + sizeof(double) * nmax;
}
