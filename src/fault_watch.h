/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: numerical faults of a hard-particle step, reported by atom and step.

   pair hard/overlap calls it every step. Non-finite positions or velocities and lost
   atoms are errors (what follows them is garbage); a pair overlapping beyond a set
   fraction of its contact distance, and a step whose contact solve ran out of sweeps, are
   warnings (the run may recover, and the counts stay in compute pair's outputs). Each
   warning names the atoms and the step; after 10 warnings of a kind since the pair style was
   defined the rest are suppressed (warning_limit.h; steps with a deep overlap and
   unconverged steps stay counted in compute pair's outputs).
------------------------------------------------------------------------- */

#ifndef WETAGG_FAULT_WATCH_H
#define WETAGG_FAULT_WATCH_H

#include "lmptype.h"
#include "pointers.h"
#include "warning_limit.h"

namespace LAMMPS_NS {

class FaultWatch : protected Pointers {
 public:
  explicit FaultWatch(LAMMPS *lmp) : Pointers(lmp) {}

  // Errors (on every rank) if an owned atom has a non-finite position or velocity, or if
  // atoms were lost while LAMMPS is told to care (thermo_modify lost error or warn).
  void check_atoms(const char *style);

  // During the step: the deepest overlap of any pair seen here (a fraction of its contact
  // distance) and, for an unconverged solve, the worst pair's violation.
  void begin_step()
  {
    deepest = -1.0;
    worst = -1.0;
  }
  void note_overlap(double fraction, tagint a, tagint b, const double *where)
  {
    if (fraction > deepest) {
      deepest = fraction;
      deep_pair[0] = a;
      deep_pair[1] = b;
      for (int k = 0; k < 3; ++k) deep_at[k] = where[k];
    }
  }
  // cut: the phase met its targets as the budget ran out, but left this pair approaching
  // (violation: its approach speed), so the step's cascade of phases was cut short
  void note_unconverged(double violation, tagint a, tagint b, bool cut = false)
  {
    if (violation <= worst) return;
    worst = violation;
    worst_pair[0] = a;
    worst_pair[1] = b;
    worst_pair[2] = cut ? 1 : 0;
  }
  // Collective: warns (rank 0) about an overlap beyond max_overlap and an unconverged solve
  // (reference: the step's fastest approach speed, for the relative size of the miss).
  void end_step(const char *style, double max_overlap, bool converged, double fastest, int sweeps);

  // Steps so far (kept across runs and in restart files by the pair style) in which some
  // pair overlapped beyond max_overlap, and the deepest overlap of the last step (global,
  // 0 if none): warnings stop after WarningLimit::LIMIT, these keep counting.
  bigint deep_steps = 0;
  double last_deepest = 0.0;

 private:
  // the rank with the largest value shares it with its 'count' IDs (two atoms, and for a
  // solve whether it was cut short) and, if 'at' is given, a position: 3 values
  void largest(double mine, const tagint *pair, int count, double &value, tagint *ids, double *at = nullptr) const;
  double deepest = -1.0, worst = -1.0;
  tagint deep_pair[2] = {0, 0}, worst_pair[3] = {0, 0, 0};
  double deep_at[3] = {0.0, 0.0, 0.0};
  wetagg::WarningLimit overlap_warnings, solve_warnings;
};

}    // namespace LAMMPS_NS

#endif
