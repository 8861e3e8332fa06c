/* WETAGG: the pair style's neighbor list, built from cells, no LAMMPS types.

   The same pairs as LAMMPS's half list with radius-sized cutoffs and newton off: for each
   owned particle i (index below nowned) every particle j with |x_i - x_j| <= r_i + r_j +
   skin, once for two owned particles (under the lower index) and under the owned one for
   an owned particle and a ghost (a rank or periodic image that owns the ghost holds the
   pair too). Two ghosts are never paired.

   Why not LAMMPS's own build: in a sheared flow it runs every step (doc/performance.md,
   "Neighbor lists in shear"), and its bins of half the cutoff, chained through a linked
   list, made it half of the granular phase's time. Here the cells are at least the largest
   cutoff wide (3 x 3 of them in the plane, 27 in space), and the particles are copied in
   cell order into packed arrays, so a particle's candidates sit side by side in memory.

   Each particle's neighbors are listed in ascending index: the order does not depend on
   the cells, so neither do the sums over pairs that follow from it (the same skin and
   ghosts give the same list, bit for bit, whatever the box's shape or the cell size). */

#ifndef WETAGG_CORE_SIZE_NEIGHBORS_H
#define WETAGG_CORE_SIZE_NEIGHBORS_H

#include <vector>

namespace wetagg {

class SizeNeighborList {
 public:
  // x: positions (3 per particle, x[p][0..2]), radius per particle, for nall particles of
  // which the first nowned are owned.
  void build(const double *const *x, const double *radius, int nowned, int nall, double skin);

  int owned() const { return static_cast<int>(start_.size()); }
  int count(int i) const { return numneigh_[i]; }
  const int *neighbors(int i) const { return neighbors_.data() + start_[i]; }
  // LAMMPS-shaped views of the same list: ilist (0 .. owned-1), numneigh, firstneigh
  int *ilist() { return ilist_.data(); }
  int *numneigh() { return numneigh_.data(); }
  int **firstneigh() { return firstneigh_.data(); }
  // how many cells the last build used (per dimension), for tests
  const int *cells() const { return cells_; }

 private:
  std::vector<int> start_, neighbors_;    // where each owned particle's neighbors begin
  std::vector<int> ilist_, numneigh_;
  std::vector<int *> firstneigh_;
  // the particles in cell order: their indices, cell of each particle, first slot of each
  // cell (the cells framed by empty ones, see build), cell of each slot
  std::vector<int> order_, cell_of_, cell_start_, slot_cell_;
  std::vector<double> packed_;    // x, y, z, radius per slot
  std::vector<int> pairs_;        // the pairs found, lower index first
  std::vector<int> upper_start_, by_upper_;    // the same in ascending order of the upper end
  int cells_[3] = {1, 1, 1};
};

}    // namespace wetagg

#endif
