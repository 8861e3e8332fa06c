/* WETAGG: marks on items that are all cleared at once by starting a new stamp, no LAMMPS
   types. Marking is a store and clearing costs nothing, which suits marks made afresh
   for each phase or exchange of a step over thousands of atoms of which a few dozen are
   marked. */

#ifndef WETAGG_CORE_STAMP_MARKS_H
#define WETAGG_CORE_STAMP_MARKS_H

#include <algorithm>
#include <vector>

namespace wetagg {

class StampMarks {
 public:
  // a new set of marks over items 0 .. n-1 (and any item marked before), none marked
  void begin(int n)
  {
    if (static_cast<int>(marks_.size()) < n) marks_.resize(n, 0);
    if (++stamp_ == 0) {    // (after 2^32 sets: start the marks again)
      std::fill(marks_.begin(), marks_.end(), 0u);
      stamp_ = 1;
    }
  }
  void mark(int i) { marks_[i] = stamp_; }
  bool marked(int i) const { return marks_[i] == stamp_; }

 private:
  std::vector<unsigned> marks_;
  unsigned stamp_ = 0;
};

}    // namespace wetagg

#endif
