#include "size_neighbors.h"

#include <algorithm>
#include <cmath>

namespace wetagg {

namespace {
// cells a little wider than the largest cutoff, so that rounding in the cell index can
// never put a pair within the cutoff two cells apart
constexpr double CELL_MARGIN = 1e-10;
// at most this many cells per particle (plus a floor): a particle far from the others
// (the bounding box is of all particles) makes the cells wider, not more numerous
constexpr long long CELLS_PER_PARTICLE = 2;
constexpr long long MIN_CELLS = 64;
}    // namespace

void SizeNeighborList::build(const double *const *x, const double *radius, int nowned, int nall,
                             double skin)
{
  // the bounding box of the finite positions (a non-finite one, which the pair style
  // reports as an error, lands in a corner cell and pairs with nothing). First plainly: a
  // NaN never wins a comparison, so only an infinity (or no particle) leaves the box
  // unbounded, and then the careful pass below skips the particles that are not finite.
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, rmax = 0.0;
  for (int p = 0; p < nall; ++p) {
    rmax = radius[p] > rmax ? radius[p] : rmax;
    for (int d = 0; d < 3; ++d) {
      const double at = x[p][d];
      lo[d] = at < lo[d] ? at : lo[d];
      hi[d] = at > hi[d] ? at : hi[d];
    }
  }
  if (!(std::isfinite(lo[0]) && std::isfinite(lo[1]) && std::isfinite(lo[2]) && std::isfinite(hi[0]) &&
        std::isfinite(hi[1]) && std::isfinite(hi[2]))) {
    bool first = true;
    for (int d = 0; d < 3; ++d) lo[d] = hi[d] = 0.0;
    for (int p = 0; p < nall; ++p) {
      if (!(std::isfinite(x[p][0]) && std::isfinite(x[p][1]) && std::isfinite(x[p][2]))) continue;
      for (int d = 0; d < 3; ++d) {
        lo[d] = first ? x[p][d] : std::min(lo[d], x[p][d]);
        hi[d] = first ? x[p][d] : std::max(hi[d], x[p][d]);
      }
      first = false;
    }
  }
  const double reach = (2.0 * rmax + skin) * (1.0 + CELL_MARGIN);
  const double most = static_cast<double>(std::max(MIN_CELLS, CELLS_PER_PARTICLE * nall));
  double width = reach > 0.0 && std::isfinite(reach) ? reach : 1.0;
  double extent[3];
  for (int d = 0; d < 3; ++d) {
    extent[d] = hi[d] - lo[d];    // (finite or +inf)
    if (extent[d] / most > width) width = extent[d] / most;    // at most 'most' cells along d
  }
  double total = 0.0;
  while (true) {
    total = 1.0;
    for (int d = 0; d < 3; ++d) {
      const double along = std::isfinite(extent[d]) ? std::floor(extent[d] / width) : 1.0;
      cells_[d] = static_cast<int>(std::max(1.0, along));
      total *= cells_[d];
    }
    if (total <= most) break;
    width *= 2.0;
  }
  double scale[3];
  for (int d = 0; d < 3; ++d) scale[d] = extent[d] > 0.0 && std::isfinite(extent[d]) ? cells_[d] / extent[d] : 0.0;
  // (written so that NaN lands in cell 0)
  auto cell_index = [&](int d, double v) {
    const double t = (v - lo[d]) * scale[d];
    return t >= 0.0 ? (t < cells_[d] ? static_cast<int>(t) : cells_[d] - 1) : 0;
  };

  // The cells are framed by empty ones (a column each side along x, a row each side along y
  // and, in space, a layer above), so that every cell of a particle's stencil exists and the
  // pair loop below needs no test at the edges.
  const bool layers = cells_[2] > 1;
  const int row = cells_[0] + 2, layer = row * (cells_[1] + 2);
  const int ncells = layer * (cells_[2] + (layers ? 1 : 0));

  // the particles in cell order (ascending index within a cell), packed with their radii
  cell_of_.resize(nall);
  cell_start_.assign(ncells + 1, 0);
  for (int p = 0; p < nall; ++p) {
    // (a single layer of cells, as in the plane, needs no index along z)
    const int z = layers ? cell_index(2, x[p][2]) : 0;
    const int c = z * layer + (cell_index(1, x[p][1]) + 1) * row + cell_index(0, x[p][0]) + 1;
    cell_of_[p] = c;
    ++cell_start_[c + 1];
  }
  for (int c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(nall);
  slot_cell_.resize(nall);
  packed_.resize(4 * static_cast<std::size_t>(nall));
  {
    std::vector<int> &fill = start_;    // (scratch until the list is made)
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (int p = 0; p < nall; ++p) {
      const int s = fill[cell_of_[p]]++;
      order_[s] = p;
      slot_cell_[s] = cell_of_[p];
      double *q = &packed_[4 * static_cast<std::size_t>(s)];
      q[0] = x[p][0];
      q[1] = x[p][1];
      q[2] = x[p][2];
      q[3] = radius[p];
    }
  }

  // Each pair is looked at once, from the particle (owned or ghost) that comes first in cell
  // order: the rest of its own cell and the cells ahead of it (+x in its row, the row +y
  // and, in space, the layer +z), and kept if one of the two is owned, under the lower
  // index (so under the owned one of an owned particle and a ghost). A candidate is written
  // and kept or overwritten by the next without a branch on the outcome: which candidates
  // pair is close to random, and mispredicted branches were most of the time of a
  // branching loop. The rows of three cells ahead begin at these offsets from the cell:
  const int ahead[4] = {row - 1, layer - row - 1, layer - 1, layer + row - 1};
  const int rows_ahead = layers ? 4 : 1;
  int kept = 0;
  for (int s0 = 0; s0 < nall; ++s0) {
    const int c = slot_cell_[s0];
    // the slots to test, as ranges: the rest of this cell and the cell +x (consecutive), then
    // each row ahead
    int ranges[5][2];
    ranges[0][0] = s0 + 1;
    ranges[0][1] = cell_start_[c + 2];
    int width = ranges[0][1] - ranges[0][0];
    for (int r = 0; r < rows_ahead; ++r) {
      ranges[r + 1][0] = cell_start_[c + ahead[r]];
      ranges[r + 1][1] = cell_start_[c + ahead[r] + 3];
      width += ranges[r + 1][1] - ranges[r + 1][0];
    }
    // room for every candidate (2 numbers each), doubling
    const std::size_t need = 2 * (static_cast<std::size_t>(kept) + static_cast<std::size_t>(width));
    if (pairs_.size() < need) pairs_.resize(std::max(need, 2 * pairs_.size()));
    int *out = pairs_.data();
    const int a = order_[s0];
    const double *qa = &packed_[4 * static_cast<std::size_t>(s0)];
    const double xa = qa[0], ya = qa[1], za = qa[2], ra = qa[3];
    for (int r = 0; r <= rows_ahead; ++r)
      for (int s = ranges[r][0]; s < ranges[r][1]; ++s) {
        const int b = order_[s];
        const double *q = &packed_[4 * static_cast<std::size_t>(s)];
        const double dx = xa - q[0], dy = ya - q[1], dz = za - q[2], cut = (ra + q[3]) + skin;
        const int lo = std::min(a, b);
        out[2 * kept] = lo;
        out[2 * kept + 1] = a + b - lo;
        kept += (lo < nowned) & (dx * dx + dy * dy + dz * dz <= cut * cut);
      }
  }

  // the pairs under their lower index, each list in ascending index of the other end: the
  // pairs in ascending order of their upper end first (a counting sort, which has no
  // branches to mispredict, as sorting each short list had), then each put under its
  // lower end in that order
  numneigh_.assign(nowned, 0);
  upper_start_.assign(static_cast<std::size_t>(nall) + 1, 0);
  for (int k = 0; k < kept; ++k) {
    ++numneigh_[pairs_[2 * k]];
    ++upper_start_[pairs_[2 * k + 1] + 1];
  }
  for (int p = 0; p < nall; ++p) upper_start_[p + 1] += upper_start_[p];
  // (both ends, so that the scatter below is one loop: a loop over each upper end's few
  // pairs mispredicted its exit every time, a seventh of the build)
  by_upper_.resize(2 * static_cast<std::size_t>(std::max(kept, 1)));
  for (int k = 0; k < kept; ++k) {
    const int at = upper_start_[pairs_[2 * k + 1]]++;
    by_upper_[2 * at] = pairs_[2 * k];
    by_upper_[2 * at + 1] = pairs_[2 * k + 1];
  }
  start_.resize(nowned);
  for (int i = 0, at = 0; i < nowned; ++i) {
    start_[i] = at;
    at += numneigh_[i];
  }
  neighbors_.resize(std::max(kept, 1));
  std::vector<int> &fill = cell_of_;    // (no longer needed)
  fill.assign(start_.begin(), start_.end());
  for (int k = 0; k < kept; ++k) neighbors_[fill[by_upper_[2 * k]]++] = by_upper_[2 * k + 1];

  ilist_.resize(nowned);
  firstneigh_.resize(nowned);
  for (int i = 0; i < nowned; ++i) {
    ilist_[i] = i;
    firstneigh_[i] = neighbors_.data() + start_[i];
  }
}

}    // namespace wetagg
