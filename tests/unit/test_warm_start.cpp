// Unit tests of the warm start of the contact solver's phases (ContactSolver::warm_start):
// a start changes how many iterations a phase needs, not the answer it converges to. The
// state is recorded from the Table 2 case (tests/unit/data/record_agglomerate_state.sh):
// a 373-disk agglomerate (binder-held, e = 0 between its disks) and the granular disks
// around it, solved after one drift as the pair style solves a step on one rank.
#include "core/contact_solver.h"
#include "overlapping_pairs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using wetagg::ContactSolver;

namespace {

struct State {
  double dp = 0.0, dt = 0.0;
  std::vector<double> m, x, v;    // 3 per disk for x and v
  std::vector<bool> wet;          // held by the binder
  int n() const { return static_cast<int>(m.size()); }
};

State read_state(const std::string &path)
{
  State s;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return s;
  std::istringstream head(line.substr(1));
  head >> s.dp >> s.dt;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    int wet;
    double m, x, y, vx, vy;
    if (!(row >> wet >> m >> x >> y >> vx >> vy)) continue;
    s.wet.push_back(wet == 1);
    s.m.push_back(m);
    s.x.insert(s.x.end(), {x, y, 0.0});
    s.v.insert(s.v.end(), {vx, vy, 0.0});
  }
  return s;
}

struct Result {
  std::vector<double> v;
  double fastest = 0.0;
  int phases = 0, iterations = 0;
  bool converged = true;
};

// The pair style's procedure on one rank without ghosts (PairHardOverlap::compute and
// solve_contacts): the pairs that overlap after a drift of dt, current-position normals,
// e = 0 between binder-held disks (the whole network answers a push), 0.5 otherwise; each
// phase a Jacobi sweep, then accelerated projected gradient with the residual checked every
// 4 iterations until every target is met to tol * fastest; pairs pushed beyond that
// collide again in a new phase, which 'warm' starts from the impulses of the one before.
Result resolve(const State &s, double tol, bool warm, bool skip_unmoved = false)
{
  std::vector<double> x(s.x);
  for (int q = 0; q < 3 * s.n(); ++q) x[q] += s.v[q] * s.dt;
  ContactSolver solver;
  solver.set_warm_start(warm);
  solver.set_skip_unmoved(skip_unmoved);
  add_overlapping_pairs(solver, s.n(), x.data(), s.v.data(), s.m, s.wet, s.dp, 0.5, true);
  const int n = s.n();
  std::vector<double> sums, dv(3 * n, 0.0), inv(n);
  for (int i = 0; i < n; ++i) inv[i] = 1.0 / s.m[i];
  std::vector<const double *> vp(n);
  for (int i = 0; i < n; ++i) vp[i] = &s.v[3 * i];
  Result out;
  out.fastest = solver.largest_approach();
  const double accept = tol * out.fastest;
  const int budget = 1000000;
  while (true) {
    solver.coupling(n, sums);
    const bool multi = solver.set_weights(sums, inv.data());
    solver.sweep(vp.data(), dv.data(), inv.data(), n);
    ++out.iterations;
    if (multi && solver.residual(vp.data(), dv.data()) > accept) {
      solver.apgd_begin(vp.data(), dv.data(), n, n, inv.data());
      bool met = false;
      while (!met && out.iterations < budget) {
        const double restart = solver.apgd_gradient_step();
        solver.apgd_advance(restart);
        ++out.iterations;
        if (out.iterations % 4 == 0) met = solver.residual(vp.data(), dv.data()) <= accept;
      }
      solver.apgd_end();
      out.converged = out.converged && met;
    }
    ++out.phases;
    const bool pushed = solver.network_pushed(vp.data(), dv.data(), accept);
    if (!solver.activate(vp.data(), dv.data(), accept, pushed)) break;
    solver.begin_phase();
    if (warm) solver.warm_start(vp.data(), dv.data(), inv.data(), n);
  }
  out.v = s.v;
  for (int q = 0; q < 3 * n; ++q) out.v[q] += dv[q];
  return out;
}

double largest_difference(const std::vector<double> &a, const std::vector<double> &b)
{
  double worst = 0.0;
  for (std::size_t q = 0; q < a.size(); ++q) worst = std::max(worst, std::fabs(a[q] - b[q]));
  return worst;
}

double momentum(const State &s, const std::vector<double> &v, int k)
{
  double p = 0.0;
  for (int i = 0; i < s.n(); ++i) p += s.m[i] * v[3 * i + k];
  return p;
}

}    // namespace

// Looking only at the pairs whose particles moved since the last look (set_skip_unmoved,
// which the pair style uses) changes nothing: the same phases, iterations and velocities to
// the bit, at the decks' tolerance and near round-off (one rank, no ghosts to mark)
TEST(WarmStart, SkippingUnmovedPairsChangesNoBit)
{
  const State s = read_state(WETAGG_TEST_DATA_DIR "/agglomerate_state.txt");
  ASSERT_GT(s.n(), 500) << "tests/unit/data/agglomerate_state.txt missing or short";
  for (const double tol : {1e-4, 1e-11}) {
    const Result all = resolve(s, tol, true, false), skip = resolve(s, tol, true, true);
    EXPECT_EQ(all.phases, skip.phases);
    EXPECT_EQ(all.iterations, skip.iterations);
    EXPECT_EQ(all.v, skip.v);
    EXPECT_GT(all.phases, 3);
    std::printf("[skip unmoved] tol %g: %d phases, %d iterations, velocities identical: %s\n", tol, skip.phases,
                skip.iterations, all.v == skip.v ? "yes" : "no");
  }
}

TEST(WarmStart, RecordedAgglomerateStateSameAnswerFewerIterations)
{
  const State s = read_state(WETAGG_TEST_DATA_DIR "/agglomerate_state.txt");
  ASSERT_GT(s.n(), 500) << "tests/unit/data/agglomerate_state.txt missing or short";
  // solved to near round-off both starts must reach the same velocities (each phase's
  // velocities are unique: the answer of a convex problem); the count of phases may differ
  // by a last one whose pairs sit at the activation threshold
  const Result cold = resolve(s, 1e-11, false), warm = resolve(s, 1e-11, true);
  ASSERT_TRUE(cold.converged && warm.converged);
  const double tight = largest_difference(cold.v, warm.v) / cold.fastest;
  // at the decks' tolerance (1e-4 of the fastest approach) each start stops at its own
  // point within the tolerance. Velocities follow from the targets' misses through the
  // network's conditioning: both starts must land within ten tolerances of the answer
  // (measured: 3.3 tolerances cold, 1.3 warm; and 3 at 1e-11)
  const Result cold4 = resolve(s, 1e-4, false), warm4 = resolve(s, 1e-4, true);
  ASSERT_TRUE(cold4.converged && warm4.converged);
  const double err_cold = largest_difference(cold4.v, cold.v) / cold.fastest;
  const double err_warm = largest_difference(warm4.v, cold.v) / cold.fastest;
  printf("recorded state (%d disks, fastest approach %.3e): tolerance 1e-11: cold %d phases %d "
         "iterations, warm %d phases %d iterations, largest velocity difference %.2e of the "
         "fastest approach; tolerance 1e-4: cold %d phases %d iterations (error %.2e), warm %d "
         "phases %d iterations (error %.2e)\n",
         s.n(), cold.fastest, cold.phases, cold.iterations, warm.phases, warm.iterations, tight,
         cold4.phases, cold4.iterations, err_cold, warm4.phases, warm4.iterations, err_warm);
  RecordProperty("iterations_cold_1e-4", cold4.iterations);
  RecordProperty("iterations_warm_1e-4", warm4.iterations);
  EXPECT_LT(tight, 10 * 1e-11);
  EXPECT_LE(std::abs(warm.phases - cold.phases), 1);
  EXPECT_LT(err_warm, 10 * 1e-4);
  EXPECT_LT(err_cold, 10 * 1e-4);
  EXPECT_LT(warm4.iterations, cold4.iterations);
  for (int k = 0; k < 2; ++k) {
    const double p0 = momentum(s, s.v, k), scale = std::fabs(momentum(s, s.v, 0)) + 1.0;
    EXPECT_NEAR(momentum(s, warm4.v, k), p0, 1e-13 * scale);
  }
}

TEST(WarmStart, PlanarPathMatchesTheGeneralOne)
{
  // in 2D every normal has n[2] == 0 and the iterations skip the z terms (exact zeros);
  // the same state turned into the xz plane (y -> z) takes the general 3D path, whose
  // extra terms are then the y ones, again exact zeros: the velocities must agree
  const State s = read_state(WETAGG_TEST_DATA_DIR "/agglomerate_state.txt");
  ASSERT_GT(s.n(), 500);
  State turned = s;
  for (int i = 0; i < s.n(); ++i) {
    std::swap(turned.x[3 * i + 1], turned.x[3 * i + 2]);
    std::swap(turned.v[3 * i + 1], turned.v[3 * i + 2]);
  }
  const Result flat = resolve(s, 1e-4, true), general = resolve(turned, 1e-4, true);
  ASSERT_TRUE(flat.converged && general.converged);
  EXPECT_EQ(flat.phases, general.phases);
  EXPECT_EQ(flat.iterations, general.iterations);
  double worst = 0.0;
  for (int i = 0; i < s.n(); ++i) {
    worst = std::max(worst, std::fabs(flat.v[3 * i] - general.v[3 * i]));
    worst = std::max(worst, std::fabs(flat.v[3 * i + 1] - general.v[3 * i + 2]));
    EXPECT_EQ(general.v[3 * i + 1], 0.0);
  }
  // the same arithmetic (bitwise equal with this project's flags); allow for a compiler
  // that fuses multiply-adds differently in the two paths
  EXPECT_LE(worst, 1e-12 * flat.fastest);
  printf("planar vs general path: largest velocity difference %.3g of the fastest approach, "
         "%d phases, %d iterations\n", worst / flat.fastest, flat.phases, flat.iterations);
}
