// Unit tests of the contact solver's relaxation weights (ContactSolver::set_weights): the
// bound must keep diag(1/(w mu)) - A positive semi-definite (A the Delassus operator of the
// phase), or the projected iterations can diverge; it should be as tight as that allows.
#include "core/contact_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using wetagg::Contact;
using wetagg::ContactSolver;

namespace {

// Largest eigenvalue of D^1/2 A D^1/2, D = diag(w mu), by power iteration on the dense
// operator: A_kl = sum over shared particles p of +-(n_k . n_l)/m_p.
double largest_scaled_eigenvalue(const std::vector<Contact> &cs, const std::vector<double> &inv)
{
  const std::size_t n = cs.size();
  std::vector<double> a(n * n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = 0; l < n; ++l) {
      const double cosine = cs[k].n[0] * cs[l].n[0] + cs[k].n[1] * cs[l].n[1] + cs[k].n[2] * cs[l].n[2];
      double sum = 0.0;
      // +1 where both pairs hold the particle on the same side (i or j), -1 otherwise
      if (cs[k].i == cs[l].i) sum += inv[cs[k].i];
      if (cs[k].j == cs[l].j) sum += inv[cs[k].j];
      if (cs[k].i == cs[l].j) sum -= inv[cs[k].i];
      if (cs[k].j == cs[l].i) sum -= inv[cs[k].j];
      const double dk = std::sqrt(cs[k].weight * cs[k].mu), dl = std::sqrt(cs[l].weight * cs[l].mu);
      a[k * n + l] = dk * sum * cosine * dl;
    }
  std::vector<double> x(n, 1.0), y(n);
  for (std::size_t q = 0; q < n; ++q) x[q] += 0.01 * static_cast<double>(q % 7);
  double lambda = 0.0;
  for (int it = 0; it < 5000; ++it) {
    double norm = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      y[k] = 0.0;
      for (std::size_t l = 0; l < n; ++l) y[k] += a[k * n + l] * x[l];
      norm += y[k] * y[k];
    }
    norm = std::sqrt(norm);
    lambda = norm;    // x has unit length after the first iteration
    for (std::size_t k = 0; k < n; ++k) x[k] = y[k] / norm;
  }
  return lambda;
}

// n particles of mixed masses in a box of edge 'box' (3D or, with flat, 2D), every pair
// closer than 1 added with a random approach (add) or as a candidate
void random_cluster(ContactSolver &solver, std::vector<double> &inv, int n, double box, bool flat,
                    unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(3 * n), m(n);
  inv.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) x[3 * i + k] = (flat && k == 2) ? 0.0 : box * u(gen);
    m[i] = 0.2 + 4.0 * u(gen);
    inv[i] = 1.0 / m[i];
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double d[3], rsq = 0.0;
      for (int k = 0; k < 3; ++k) {
        d[k] = x[3 * i + k] - x[3 * j + k];
        rsq += d[k] * d[k];
      }
      if (rsq >= 1.0) continue;
      const double r = std::sqrt(rsq), nrm[3] = {d[0] / r, d[1] / r, d[2] / r};
      const double vrel[3] = {-nrm[0], -nrm[1], -nrm[2]};    // approaching at unit speed
      solver.add(i, j, nrm, r, 0.0, vrel, m[i], m[j], 0.5 * u(gen));
    }
}

}    // namespace

TEST(ContactWeights, BoundHoldsOnRandomClusters)
{
  for (const bool flat : {true, false})
    for (unsigned seed = 1; seed <= 4; ++seed) {
      ContactSolver solver;
      std::vector<double> inv, sums;
      const int n = 60;
      random_cluster(solver, inv, n, flat ? 5.0 : 2.8, flat, seed);
      solver.coupling(n, sums);
      ASSERT_TRUE(solver.set_weights(sums, inv.data()));
      const std::vector<Contact> &cs = solver.contacts();
      ASSERT_GT(cs.size(), 60u);
      const double lambda = largest_scaled_eigenvalue(cs, inv);
      EXPECT_LE(lambda, 1.0 + 1e-12) << (flat ? "2D" : "3D") << " seed " << seed;
      // the cosine-blind bound (the solver's before session 13) is never tighter
      std::vector<double> plain(n, 0.0);
      for (const Contact &c : cs) {
        plain[c.i] += std::sqrt(c.mu);
        plain[c.j] += std::sqrt(c.mu);
      }
      for (const Contact &c : cs) {
        const double a = std::sqrt(c.mu);
        const double blind = 1.0 / (1.0 + a * ((plain[c.i] - a) * inv[c.i] + (plain[c.j] - a) * inv[c.j]));
        EXPECT_GE(c.weight, blind * (1.0 - 1e-14));
      }
    }
}

TEST(ContactWeights, SquareLatticeInteriorPair)
{
  // 5 x 5 equal disks (m = 1) touching on a square lattice, every neighbour pair approaching:
  // an interior particle has 4 pairs, two along the pair's normal (its own and the
  // collinear one) and two perpendicular, which do not couple to it. Bound per end:
  // sqrt((S - a)(n.T n - a)) = sqrt(3a * a) = sqrt(3) a with a = sqrt(1/2), so
  // 1/w = 1 + 2 a sqrt(3) a = 1 + sqrt(3) (the cosine-blind bound: 1 + 3).
  ContactSolver solver;
  const int side = 5, n = side * side;
  std::vector<double> inv(n, 1.0), sums;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const int dx = j % side - i % side, dy = j / side - i / side;
      if (std::abs(dx) + std::abs(dy) != 1) continue;
      const double nrm[3] = {-static_cast<double>(dx), -static_cast<double>(dy), 0.0};
      const double vrel[3] = {-nrm[0], -nrm[1], 0.0};
      ASSERT_TRUE(solver.add(i, j, nrm, 1.0, 0.0, vrel, 1.0, 1.0, 0.0));
    }
  solver.coupling(n, sums);
  solver.set_weights(sums, inv.data());
  // the pair between particles 6 and 7 (row 1, columns 1 and 2): both interior
  int found = 0;
  for (const Contact &c : solver.contacts())
    if (c.i == 6 && c.j == 7) {
      EXPECT_NEAR(c.weight, 1.0 / (1.0 + std::sqrt(3.0)), 1e-14);
      ++found;
    }
  EXPECT_EQ(found, 1);
  EXPECT_LE(largest_scaled_eigenvalue(solver.contacts(), inv), 1.0 + 1e-12);
}

TEST(ContactWeights, SumsOfEarlierPhasesDoNotLeakIn)
{
  // coupling() writes only the rows of the phase's particles: a stale row elsewhere (a
  // vector reused from an earlier phase) must not change the weights
  ContactSolver solver;
  std::vector<double> inv(4, 1.0);
  const double nrm[3] = {1.0, 0.0, 0.0}, vrel[3] = {-1.0, 0.0, 0.0};
  ASSERT_TRUE(solver.add(0, 1, nrm, 1.0, 0.0, vrel, 1.0, 1.0, 0.5));
  ASSERT_TRUE(solver.add(1, 2, nrm, 1.0, 0.0, vrel, 1.0, 1.0, 0.5));
  std::vector<double> fresh, stale(ContactSolver::COUPLING_SUMS * 4, 7.0);
  solver.coupling(4, fresh);
  solver.coupling(4, stale);
  solver.set_weights(fresh, inv.data());
  const double w0 = solver.contacts()[0].weight, w1 = solver.contacts()[1].weight;
  solver.set_weights(stale, inv.data());
  EXPECT_EQ(solver.contacts()[0].weight, w0);
  EXPECT_EQ(solver.contacts()[1].weight, w1);
  // a collinear chain couples fully: 1/w = 1 + a * a = 1.5 at both pairs (m = 1, mu = 1/2)
  EXPECT_NEAR(w0, 1.0 / 1.5, 1e-15);
}
