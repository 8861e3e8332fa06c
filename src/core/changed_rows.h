/* WETAGG: a forward communication's message of per-atom rows that carries only the rows
   that changed, no LAMMPS types.

   A phase of the contact solver changes the rows (velocity increments, coupling sums) of
   its own particles only, a few dozen of the hundreds of atoms a rank sends to its
   neighbours at each exchange. The message holds a count and then, for each changed
   atom, its place in the send list and its row: the receiver keeps the other ghosts' rows,
   which still equal their owners'. Where that would be longer than every row, the message
   holds them all (count -1). Either way it holds at most 1 + n * width numbers, so a
   style that declares width + 1 numbers per atom (LAMMPS's comm_forward) gives every
   receive buffer room for it. */

#ifndef WETAGG_CORE_CHANGED_ROWS_H
#define WETAGG_CORE_CHANGED_ROWS_H

#include <algorithm>

namespace wetagg {

// Packs the rows (width numbers per atom, at rows + width * atom) of the n atoms in
// list; changed(atom) says which rows the receiver lacks. Returns how many numbers it wrote
// (none for no atoms).
template <class Changed>
int pack_changed_rows(int n, const int *list, const double *rows, int width, Changed changed, double *buf)
{
  if (n <= 0) return 0;    // no message (comm_style tiled sends it all the same, to a 0-size receive)
  const int all = 1 + n * width;
  int m = 1, count = 0;
  for (int k = 0; k < n; ++k) {
    const int atom = list[k];
    if (!changed(atom)) continue;
    if (m + 1 + width > all) {    // longer than every row: send them all
      count = -1;
      break;
    }
    buf[m++] = static_cast<double>(k);
    std::copy_n(rows + static_cast<long>(width) * atom, width, buf + m);
    m += width;
    ++count;
  }
  buf[0] = static_cast<double>(count);
  if (count >= 0) return m;
  for (int k = 0; k < n; ++k)
    std::copy_n(rows + static_cast<long>(width) * list[k], width, buf + 1 + k * width);
  return all;
}

// Unpacks a message of pack_changed_rows for the n atoms first .. first + n - 1 (a swap of
// no atoms reads nothing: its buffer holds no message): store(atom, row) for each row it
// holds.
template <class Store> void unpack_changed_rows(int n, int first, const double *buf, int width, Store store)
{
  if (n <= 0) return;
  const int count = static_cast<int>(buf[0]);
  if (count < 0) {
    for (int k = 0; k < n; ++k) store(first + k, buf + 1 + k * width);
    return;
  }
  const double *p = buf + 1;
  for (int c = 0; c < count; ++c, p += 1 + width) store(first + static_cast<int>(p[0]), p + 1);
}

}    // namespace wetagg

#endif
