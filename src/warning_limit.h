/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: a cap on the warnings of one kind that a style gives, over all its runs.

   At most LIMIT warnings of a kind since the style was defined, not per run: the decks run
   a long simulation as many short runs (a strain unit each), and a warning per run would
   soon reach LAMMPS's own limit of 100, after which LAMMPS prints no warning of any kind.
   The steps beyond the cap stay counted in the style's outputs, which the last warning names.
------------------------------------------------------------------------- */

#ifndef WETAGG_WARNING_LIMIT_H
#define WETAGG_WARNING_LIMIT_H

#include <string>

namespace wetagg {

class WarningLimit {
 public:
  static constexpr int LIMIT = 10;
  // whether one more warning of this kind is given, counting it (call it on every rank
  // alike: a warning may need collective calls to gather what it names)
  bool take()
  {
    if (given_ >= LIMIT) return false;
    ++given_;
    return true;
  }
  // the end of the warning just taken: on the last one, where the rest are counted
  std::string tail(const char *counted_in) const
  {
    return given_ == LIMIT ? std::string("; further such warnings, in this run and later ones, are only "
                                         "counted (") + counted_in + ")"
                           : std::string();
  }

 private:
  int given_ = 0;
};

}    // namespace wetagg

#endif
