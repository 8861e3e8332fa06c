#include "contact_solver.h"

#include <algorithm>
#include <cmath>

namespace wetagg {

bool ContactSolver::add(int i, int j, const double *n, double arm, double since,
                        const double *v_rel, double mi, double mj, double e)
{
  Contact c;
  c.i = i;
  c.j = j;
  c.arm = arm;
  c.since = since;
  for (int k = 0; k < 3; ++k) c.n[k] = n[k];
  c.g0 = v_rel[0] * c.n[0] + v_rel[1] * c.n[1] + v_rel[2] * c.n[2];
  if (c.g0 >= 0.0) return false;
  c.mu = mi * mj / (mi + mj);
  c.target = -e * c.g0;
  c.weight = 1.0;
  c.impulse = 0.0;
  contacts_.push_back(c);
  return true;
}

void ContactSolver::coupling(int n, std::vector<double> &sums) const
{
  sums.assign(n, 0.0);
  for (const Contact &c : contacts_) {
    const double root = std::sqrt(c.mu);
    if (c.i < n) sums[c.i] += root;
    if (c.j < n) sums[c.j] += root;
  }
}

bool ContactSolver::set_weights(const std::vector<double> &sums, const double *inv_mass)
{
  // D - A diagonally dominant for the diagonal D = diag(1/w): the preconditioned
  // (Richardson) iteration contracts for every mass ratio and contact geometry
  bool multi = false;
  for (Contact &c : contacts_) {
    const double root = std::sqrt(c.mu);
    const double others_i = std::max(0.0, sums[c.i] - root), others_j = std::max(0.0, sums[c.j] - root);
    const double bound = 1.0 + root * (others_i * inv_mass[c.i] + others_j * inv_mass[c.j]);
    c.weight = 1.0 / bound;
    if (others_i > 1e-12 * root || others_j > 1e-12 * root) multi = true;
  }
  return multi;
}

double ContactSolver::normal_velocity(const Contact &c, const double *const *v, const double *dv) const
{
  double g = 0.0;
  for (int k = 0; k < 3; ++k)
    g += (v[c.i][k] + dv[3 * c.i + k] - v[c.j][k] - dv[3 * c.j + k]) * c.n[k];
  return g;
}

double ContactSolver::violation(const Contact &c, double g) const
{
  // target met exactly while pushing, or exceeded without a push
  const double miss = c.impulse > 0.0 ? std::fabs(g - c.target) : std::max(0.0, c.target - g);
  return miss / -c.g0;
}

double ContactSolver::sweep(const double *const *v, double *dv, const double *inv_mass, int nowned)
{
  // all corrections from the same velocities, applied afterwards (Jacobi)
  static thread_local std::vector<double> change;
  change.resize(contacts_.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    Contact &c = contacts_[k];
    const double g = normal_velocity(c, v, dv);
    worst = std::max(worst, violation(c, g));
    const double updated = std::max(0.0, c.impulse + c.weight * c.mu * (c.target - g));
    change[k] = updated - c.impulse;
    c.impulse = updated;
  }
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const Contact &c = contacts_[k];
    if (change[k] == 0.0) continue;
    for (int d = 0; d < 3; ++d) {
      const double p = change[k] * c.n[d];
      if (c.i < nowned) dv[3 * c.i + d] += p * inv_mass[c.i];
      if (c.j < nowned) dv[3 * c.j + d] -= p * inv_mass[c.j];
    }
  }
  return worst;
}

double ContactSolver::residual(const double *const *v, const double *dv) const
{
  double worst = 0.0;
  for (const Contact &c : contacts_) worst = std::max(worst, violation(c, normal_velocity(c, v, dv)));
  return worst;
}

void ContactSolver::displacements(double *dx, const double *inv_mass, int nowned) const
{
  for (const Contact &c : contacts_) {
    if (c.since <= 0.0 || c.impulse <= 0.0) continue;
    for (int d = 0; d < 3; ++d) {
      const double p = c.impulse * c.n[d] * c.since;
      if (c.i < nowned) dx[3 * c.i + d] += p * inv_mass[c.i];
      if (c.j < nowned) dx[3 * c.j + d] -= p * inv_mass[c.j];
    }
  }
}

}    // namespace wetagg
