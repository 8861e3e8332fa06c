/* WETAGG: lists of items grouped by row ("compressed rows"), no LAMMPS types.

   Entries e = 0 .. count-1 each put one item in one row; the items of row r are then
   items[start[r]] .. items[start[r + 1] - 1], in the order of their entries. Used for a
   particle's pairs (contact solver), an owner's ghost images and a forest's neighbours. */

#ifndef WETAGG_CORE_COMPRESSED_ROWS_H
#define WETAGG_CORE_COMPRESSED_ROWS_H

#include <vector>

namespace wetagg {

// row_of(e): the row of entry e (-1: the entry puts nothing anywhere); item_of(e): its item
template <class RowOf, class ItemOf>
void compress_rows(int rows, int count, RowOf row_of, ItemOf item_of, std::vector<int> &start,
                   std::vector<int> &items)
{
  start.assign(static_cast<std::size_t>(rows) + 1, 0);
  for (int e = 0; e < count; ++e) {
    const int r = row_of(e);
    if (r >= 0) ++start[r + 1];
  }
  for (int r = 0; r < rows; ++r) start[r + 1] += start[r];
  items.resize(start[rows]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int e = 0; e < count; ++e) {
    const int r = row_of(e);
    if (r >= 0) items[fill[r]++] = item_of(e);
  }
}

}    // namespace wetagg

#endif
