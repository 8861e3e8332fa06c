/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: fix hard/overlap/stats, running statistics of pair hard/overlap and the
   time step that holds the mean overlap at detection at a set point.
   See doc/fix_hard_overlap_stats.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(hard/overlap/stats,FixHardOverlapStats);
// clang-format on
#else

#ifndef LMP_FIX_HARD_OVERLAP_STATS_H
#define LMP_FIX_HARD_OVERLAP_STATS_H

#include "core/overlap_stats.h"
#include "fix.h"

namespace LAMMPS_NS {

class FixHardOverlapStats : public Fix {
 public:
  FixHardOverlapStats(class LAMMPS *, int, char **);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  double target;                 // set point of the mean overlap, 0 if none
  double growth;                 // largest factor by which the suggested dt may grow
  class PairHardOverlap *pair;
  bigint nsteps;                 // steps accumulated since the start of the run
  wetagg::OverlapStats local;    // this rank's sums since the start of the run
  wetagg::OverlapStats total;    // reduced over ranks
  bigint reduced_at;             // step at which 'total' was reduced
  bigint nsteps_reduced;

  // sums of the run that a restart file written during that run holds, taken up again by
  // the first run after read_restart if it starts at the step they were written at
  bool resume;
  bigint resume_step, resume_nsteps;
  wetagg::OverlapStats resume_local;
};

}    // namespace LAMMPS_NS

#endif
#endif
