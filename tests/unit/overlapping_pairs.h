// Test helper: the pair style's detection on one rank, for unit tests of the contact solver.
#ifndef WETAGG_TESTS_OVERLAPPING_PAIRS_H
#define WETAGG_TESTS_OVERLAPPING_PAIRS_H

#include "core/contact_solver.h"

#include <cmath>
#include <vector>

// Every pair of the n disks closer than 'contact' (centres x, velocities v, 3 per disk;
// masses m), with the normal of the current positions: a contact if it approaches, a
// candidate otherwise. e = 0 between binder-held ('wet') disks, e_dry otherwise; the
// binder-held pairs are network pairs when whole_network is set.
inline void add_overlapping_pairs(wetagg::ContactSolver &solver, int n, const double *x,
                                  const double *v, const std::vector<double> &m,
                                  const std::vector<bool> &wet, double contact, double e_dry,
                                  bool whole_network)
{
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double d[3], rsq = 0.0, dvel[3];
      for (int k = 0; k < 3; ++k) {
        d[k] = x[3 * i + k] - x[3 * j + k];
        dvel[k] = v[3 * i + k] - v[3 * j + k];
        rsq += d[k] * d[k];
      }
      if (rsq >= contact * contact) continue;
      const double r = std::sqrt(rsq), nrm[3] = {d[0] / r, d[1] / r, d[2] / r};
      const bool binder = wet[i] && wet[j], network = whole_network && binder;
      const double e = binder ? 0.0 : e_dry;
      if (!solver.add(i, j, nrm, r, 0.0, dvel, m[i], m[j], e, network))
        solver.add_candidate(i, j, nrm, r, m[i], m[j], e, network);
    }
}

#endif
