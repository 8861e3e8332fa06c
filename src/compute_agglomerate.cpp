/* ----------------------------------------------------------------------
   WETAGG: compute agglomerate. The group's unwrapped centres are gathered on every rank
   (an agglomerate holds hundreds to thousands of particles) and measured by src/core/shape.
------------------------------------------------------------------------- */

#include "compute_agglomerate.h"

#include "atom.h"
#include "comm.h"
#include "core/shape.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "update.h"
#include "utils.h"
#include "wetagg_output.h"

#include <cstring>

using namespace LAMMPS_NS;

enum { MAJOR = 0, ELONGATION, ORIENTATION, XCM, YCM, ZCM, COUNT, G1, G2, G3, ASPECT, GORIENT, NVEC };

ComputeAgglomerate::ComputeAgglomerate(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), d0(0.0)
{
  vector_flag = 1;
  size_vector = NVEC;
  extvector = 0;
  vector = new double[NVEC];
  for (int k = 0; k < NVEC; ++k) vector[k] = 0.0;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (strcmp(arg[iarg], "d0") != 0)
      error->all(FLERR, "Unknown compute {} keyword '{}' (expected d0)", style, arg[iarg]);
    if (iarg + 2 > narg) error->all(FLERR, "Compute {} keyword d0 needs a value", style);
    d0 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!(d0 > 0.0)) error->all(FLERR, "Compute {} d0 {} must be positive", style, arg[iarg + 1]);
  }
}

ComputeAgglomerate::~ComputeAgglomerate()
{
  delete[] vector;
}

void ComputeAgglomerate::init()
{
  wetagg::keep_output_line_buffered(lmp);    // a log opened since the load too
  if (!atom->radius_flag)
    error->all(FLERR, "Compute {} needs per-atom diameters (atom_style sphere)", style);
}

// Without d0 the first run's setup measures it, so the message that reports it is logged
// before the thermo table starts rather than inside it
void ComputeAgglomerate::setup()
{
  if (d0 <= 0.0) compute_vector();
}

void ComputeAgglomerate::compute_vector()
{
  invoked_vector = update->ntimestep;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  std::vector<double> mine;    // x y z diameter per member
  double xu[3];
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    domain->unmap(atom->x[i], atom->image[i], xu);
    mine.insert(mine.end(), {xu[0], xu[1], xu[2], 2.0 * atom->radius[i]});
  }
  const int nprocs = comm->nprocs;
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; ++p) displs[p] = displs[p - 1] + counts[p - 1];
  const int total = displs[nprocs - 1] + counts[nprocs - 1];
  std::vector<double> gathered(total);
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, gathered.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, world);
  const int n = total / 4;
  if (n == 0) error->all(FLERR, "Compute {} group {} is empty", style, group->names[igroup]);

  points.resize(3 * static_cast<size_t>(n));
  diam.resize(n);
  double com[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      points[3 * i + k] = gathered[4 * i + k];
      com[k] += gathered[4 * i + k] / n;
    }
    diam[i] = gathered[4 * i + 3];
  }
  const int dim = domain->dimension;
  const wetagg::FarthestPair far = wetagg::farthest_pair(points, dim);
  // major axis: centre distance of the farthest pair plus their mean diameter, so a
  // single disk or a compact round agglomerate measures its own diameter
  double major = 0.0, orient = 0.0;
  if (far.a >= 0) {
    major = far.distance + 0.5 * (diam[far.a] + diam[far.b]);
    orient = wetagg::orientation_degrees(&points[3 * far.a], &points[3 * far.b]);
  } else {
    major = diam[0];
  }
  if (d0 <= 0.0) {
    d0 = major;
    if (comm->me == 0)
      utils::logmesg(lmp, "Compute {} {}: initial major axis d0 = {:.8g} (from step {})\n", style,
                     id, d0, update->ntimestep);
  }
  const wetagg::Gyration g = wetagg::gyration(points, dim);
  vector[MAJOR] = major;
  vector[ELONGATION] = major / d0;
  vector[ORIENTATION] = orient;
  for (int k = 0; k < 3; ++k) vector[XCM + k] = com[k];
  vector[COUNT] = n;
  for (int k = 0; k < 3; ++k) vector[G1 + k] = g.lengths[k];
  vector[ASPECT] = g.aspect;
  const double origin[3] = {0.0, 0.0, 0.0};
  vector[GORIENT] = wetagg::orientation_degrees(origin, g.axis);
}
