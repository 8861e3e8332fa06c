#include "fix_flip_guard.h"

#include "atom.h"
#include "atom_vec.h"
#include "binder_fixes.h"
#include "comm.h"
#include "domain.h"
#include "group.h"
#include "lees_edwards.h"
#include "modify.h"
#include "output.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

FixFlipGuard::FixFlipGuard(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), flip_due(false), last_dt(0.0)
{
  force_reneighbor = 1;
  next_reneighbor = -1;
  nevery = 1;
  restart_global = 1;
}

int FixFlipGuard::setmask()
{
  return POST_INTEGRATE | END_OF_STEP | PRE_EXCHANGE;
}

// After a flip, fix deform's pre_exchange (before this one: this fix is made after it, at the
// pair style's init) migrates the atoms that left their rank's new domain with LAMMPS's
// Irregular, which appends what a rank receives in the order the messages arrive: on 3 or
// more ranks a rank can receive from two, and that order, and with it the rounding of every
// sum over atoms, then changes from run to run. Putting the owned atoms in an order that
// depends on nothing else makes it the same every time: by cells of a fixed grid over the
// box (neighbours stay near each other in memory, as LAMMPS's own sort keeps them), and by
// ID within a cell. (On 1 and 2 ranks the order never depended on timing; it is left alone.)
void FixFlipGuard::pre_exchange()
{
  if (comm->nprocs < 3 || !(flip_due || balancing_now())) return;
  put_in_fixed_order();
}

// Whether a fix balance may have migrated atoms on this step (with Irregular too): it
// rebalances on multiples of its nevery, in its pre_exchange, which comes before this one.
bool FixFlipGuard::balancing_now() const
{
  for (int f = 0; f < modify->nfix; ++f) {
    const Fix *fix = modify->fix[f];
    if (strcmp(fix->style, "balance") == 0 && fix->nevery > 0 && update->ntimestep % fix->nevery == 0)
      return true;
  }
  return false;
}

void FixFlipGuard::put_in_fixed_order()
{
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  double **x = atom->x;
  constexpr long long CELLS = 256;    // per box edge, in fractional coordinates
  std::vector<long long> cell(nlocal);
  double lamda[3];
  for (int i = 0; i < nlocal; ++i) {
    domain->x2lamda(x[i], lamda);
    long long c = 0;
    for (int k = 2; k >= 0; --k) {
      const long long along = static_cast<long long>(std::floor(lamda[k] * CELLS));
      c = c * CELLS + std::min(std::max(along, 0LL), CELLS - 1);
    }
    cell[i] = c;
  }
  std::vector<int> order(nlocal);    // order[k]: the atom that goes to place k
  for (int i = 0; i < nlocal; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return cell[a] != cell[b] ? cell[a] < cell[b] : tag[a] < tag[b]; });
  // each cycle of the permutation: park its first atom in the spare place at nlocal, move
  // the others along the cycle, put the parked one in the last hole
  if (nlocal == atom->nmax) atom->avec->grow(0);
  std::vector<char> placed(nlocal, 0);
  for (int start = 0; start < nlocal; ++start) {
    if (placed[start]) continue;
    placed[start] = 1;
    if (order[start] == start) continue;
    atom->avec->copy(start, nlocal, 0);
    int hole = start;
    while (order[hole] != start) {
      atom->avec->copy(order[hole], hole, 0);
      hole = order[hole];
      placed[hole] = 1;
    }
    atom->avec->copy(nlocal, hole, 0);
  }
}

// In the setup, before its periodic remap and neighbor build, so that both see the moved
// atoms. The lag is that of the last step taken: a run of 0 steps (fix deform then reports
// no rate) changes nothing and leaves last_dt alone; a run on a box that does not deform
// leaves no lag (last_dt 0, so the next sheared run starts without a correction).
void FixFlipGuard::setup_pre_exchange()
{
  // whatever migrated atoms since the last run (balance, read_restart, a fix balance's
  // setup, before this), on 3 or more ranks (see pre_exchange)
  if (comm->nprocs >= 3) put_in_fixed_order();
  if (update->nsteps == 0) return;
  const double dt = update->dt;
  const bool sheared = sheared_box();
  if (sheared && last_dt > 0.0 && dt != last_dt) follow_image_lag(dt - last_dt);
  last_dt = sheared ? dt : 0.0;
}

// A deforming triclinic box whose crossings change velocities ('remap v'), at fix deform's
// rate of this run (set at its init; none in a run of no steps)
bool FixFlipGuard::sheared_box() const
{
  const double *r = domain->h_rate;
  return domain->triclinic && domain->deform_vremap &&
      (r[0] != 0.0 || r[1] != 0.0 || r[2] != 0.0 || r[3] != 0.0 || r[4] != 0.0 || r[5] != 0.0);
}

// The images lag by H_rate dt (H_rate: the box matrix's rate, Voigt order in h_rate);
// after a change of dt by 'change' they sit H_rate change further back, and an atom at
// fractional position s moves by -H_rate change (s - 1/2): two positions one box vector
// apart move by exactly the change of that vector's lag. That map is a small shear of the
// whole flow; particles held by a binder move as a body instead (the map at their group's
// centre of mass, plus the change of lag of the image each one sits in), so that the
// correction does not deform an agglomerate.
void FixFlipGuard::follow_image_lag(double change)
{
  // the binder groups' unwrapped centres of mass
  std::vector<int> bodies;
  for (int f = 0; f < modify->nfix; ++f)
    if (wetagg::is_binder_fix(modify->fix[f]) &&
        std::find(bodies.begin(), bodies.end(), modify->fix[f]->igroup) == bodies.end())
      bodies.push_back(modify->fix[f]->igroup);
  std::vector<double> centre(3 * bodies.size(), 0.0);
  for (size_t b = 0; b < bodies.size(); ++b) {
    const double mass = group->mass(bodies[b]);
    if (mass > 0.0) group->xcm(bodies[b], mass, &centre[3 * b]);
  }

  const double *r = domain->h_rate;
  const int *mask = atom->mask;
  const imageint *image = atom->image;
  double **x = atom->x;
  double s[3], u[3], offset[3];
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & domain->deform_groupbit)) continue;
    domain->x2lamda(x[i], s);
    for (size_t b = 0; b < bodies.size(); ++b) {
      if (!(mask[i] & group->bitmask[bodies[b]])) continue;
      // the fractional offset from the body's centre is not mapped
      domain->unmap(x[i], image[i], u);
      const double d[3] = {u[0] - centre[3 * b], u[1] - centre[3 * b + 1], u[2] - centre[3 * b + 2]};
      wetagg::fractional_displacement(domain, d, offset);
      for (int k = 0; k < 3; ++k) s[k] -= offset[k];
      break;
    }
    for (int k = 0; k < 3; ++k) s[k] -= 0.5;
    if (domain->dimension == 2) s[2] = 0.0;
    x[i][0] -= change * (r[0] * s[0] + r[5] * s[1] + r[4] * s[2]);
    x[i][1] -= change * (r[1] * s[1] + r[3] * s[2]);
    x[i][2] -= change * r[2] * s[2];
  }
}

void FixFlipGuard::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double data[1] = {last_dt};
  const int size = sizeof(data);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(data, sizeof(double), 1, fp);
}

void FixFlipGuard::restart(char *buf)
{
  last_dt = reinterpret_cast<double *>(buf)[0];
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

// A restart file written on this step (LAMMPS writes it after end_of_step) holds the atoms
// outside the box with their coordinates wrapped in the file but neither their image flags
// nor their velocities changed (WriteRestart's remap for fix deform), so an atom across
// the sheared boundary would come back with the wrong image and a velocity off by the full
// shear velocity. On such a step they are put back in here as at the end of a run (this
// fix's end_of_step follows fix deform's and that of a fix recenter/shear defined before
// the pair style's first run; one defined later calls put_in_for_restart after its own
// move), and the lists are rebuilt on the next step, where the moved atoms' ghosts change.
void FixFlipGuard::end_of_step()
{
  flip_due = tilt_past_half();
  put_in_for_restart();
}

void FixFlipGuard::put_in_for_restart()
{
  if (output->restart_flag && output->next_restart == update->ntimestep && sheared_box()) {
    put_back_in(0, update->dt);
    next_reneighbor = update->ntimestep + 1;
  }
}

// moves atom i by one box vector along dim (0 = x, 1 = y, 2 = z) with the Lees-Edwards
// velocity change, exactly as the periodic remap of a rebuild does; with 'lag' > 0 by the
// box vector as it was that long before (the vector less lag times its rate)
void FixFlipGuard::cross(int i, int dim, int direction, double lag)
{
  double *x = atom->x[i], *v = atom->v[i];
  const double *h = domain->h, *h_rate = domain->h_rate;
  // box vectors a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz); their rates likewise
  const double vec[3][3] = {{h[0], 0.0, 0.0}, {h[5], h[1], 0.0}, {h[4], h[3], h[2]}};
  const double rate[3][3] = {{h_rate[0], 0.0, 0.0}, {h_rate[5], h_rate[1], 0.0}, {h_rate[4], h_rate[3], h_rate[2]}};
  for (int k = 0; k < 3; ++k) {
    x[k] += direction * (vec[dim][k] - lag * rate[dim][k]);
    v[k] += direction * rate[dim][k];
  }
  imageint &image = atom->image[i];
  const int shift = dim == 0 ? 0 : dim == 1 ? IMGBITS : IMG2BITS;
  imageint idim = (image >> shift) & IMGMASK;
  const imageint others = image ^ (idim << shift);
  idim = (idim - direction) & IMGMASK;    // moved up one box: image count down
  image = others | (idim << shift);
}

// Each atom of the deformed group that lies outside the box, moved back in across the
// periodic boundaries of the dimensions from 'lowest' up, z first (crossing in z also
// shifts y, and crossing in y x), with the images' lag (see cross)
void FixFlipGuard::put_back_in(int lowest, double lag)
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  const bool periodic[3] = {domain->xperiodic != 0, domain->yperiodic != 0,
                            domain->dimension == 3 && domain->zperiodic};
  double lamda[3];
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & domain->deform_groupbit)) continue;
    for (int dim = 2; dim >= lowest; --dim) {
      if (!periodic[dim]) continue;
      domain->x2lamda(x[i], lamda);
      if (lamda[dim] < 0.0)
        cross(i, dim, 1, lag);
      else if (lamda[dim] >= 1.0)
        cross(i, dim, -1, lag);
    }
  }
}

void FixFlipGuard::post_integrate()
{
  if (!flip_due) return;
  // (the box is still that of the step before, as in the rebuild's remap: no lag)
  put_back_in(1, 0.0);
  // a flip rebuilds the lists on this step anyway; make sure of it (on every rank: the
  // decision to rebuild must be the same everywhere, and flip_due is)
  next_reneighbor = update->ntimestep;
}

// The box is now that of the run's last step, a step ahead of the images the atoms have
// been meeting: the atoms outside it cross with that step's lag (see the header). Not after
// a run of no steps (fix deform then reports no rate, and nothing moved) or a minimization.
void FixFlipGuard::post_run()
{
  if (update->whichflag != 1 || update->nsteps == 0 || !sheared_box()) return;
  put_back_in(0, update->dt);
}
