// Unit tests of how a binder's e = 0 contact network answers a push: one whole-network
// phase (ContactSolver::activate with whole_network) against the layer-by-layer cascade
// of e = 0 collisions it stands for.
#include "core/contact_solver.h"
#include "overlapping_pairs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using wetagg::ContactSolver;

namespace {

struct Disks {
  std::vector<double> m, x, v;    // 3 per disk for x and v
  std::vector<bool> wet;          // held by the binder
  int n() const { return static_cast<int>(m.size()); }
  void add(double mass, double px, double py, double vx, double vy, bool binder)
  {
    m.push_back(mass);
    x.insert(x.end(), {px, py, 0.0});
    v.insert(v.end(), {vx, vy, 0.0});
    wet.push_back(binder);
  }
  double momentum(int k) const
  {
    double p = 0.0;
    for (int i = 0; i < n(); ++i) p += m[i] * v[3 * i + k];
    return p;
  }
  double kinetic() const
  {
    double ke = 0.0;
    for (int i = 0; i < n(); ++i)
      for (int k = 0; k < 3; ++k) ke += 0.5 * m[i] * v[3 * i + k] * v[3 * i + k];
    return ke;
  }
  double normal_velocity(int i, int j) const
  {
    double d[3], r = 0.0, g = 0.0;
    for (int k = 0; k < 3; ++k) {
      d[k] = x[3 * i + k] - x[3 * j + k];
      r += d[k] * d[k];
    }
    r = std::sqrt(r);
    for (int k = 0; k < 3; ++k) g += (v[3 * i + k] - v[3 * j + k]) * d[k] / r;
    return g;
  }
};

struct Outcome {
  int phases = 0;
  int sweeps = 0;
};

// The pair style's procedure on one rank (unit diameters, current-position normals):
// detect, solve each phase to round-off with Jacobi sweeps, activate, until nothing is
// pushed. e_wet between binder-held disks (0), e_dry otherwise. 'warm' starts each later
// phase from its pairs' impulses of the phase before (ContactSolver::warm_start).
Outcome resolve(Disks &s, double e_dry, bool whole, bool warm = false)
{
  ContactSolver solver;
  solver.set_warm_start(warm);
  add_overlapping_pairs(solver, s.n(), s.x.data(), s.v.data(), s.m, s.wet, 1.0, e_dry, whole);
  std::vector<double> sums, dv(3 * s.n(), 0.0), inv(s.n());
  for (int i = 0; i < s.n(); ++i) inv[i] = 1.0 / s.m[i];
  std::vector<const double *> vp(s.n());
  for (int i = 0; i < s.n(); ++i) vp[i] = &s.v[3 * i];
  const double fastest = solver.largest_approach(), threshold = 1e-9 * fastest;
  Outcome out;
  while (true) {
    solver.coupling(s.n(), sums);
    solver.set_weights(sums, inv.data());
    solver.sweep(vp.data(), dv.data(), inv.data(), s.n());
    ++out.sweeps;
    while (solver.residual(vp.data(), dv.data()) > 1e-13 * fastest && out.sweeps < 2000000) {
      solver.sweep(vp.data(), dv.data(), inv.data(), s.n(), true);
      ++out.sweeps;
    }
    ++out.phases;
    const bool pushed = whole && solver.network_pushed(vp.data(), dv.data(), threshold);
    if (!solver.activate(vp.data(), dv.data(), threshold, pushed)) break;
    solver.begin_phase();
    if (warm) solver.warm_start(vp.data(), dv.data(), inv.data(), s.n());
  }
  for (int q = 0; q < 3 * s.n(); ++q) s.v[q] += dv[q];
  return out;
}

// a row of binder-held disks at rest, overlapping by 1 %, hit head-on by a dry disk
Disks struck_row(int nwet)
{
  Disks s;
  for (int i = 0; i < nwet; ++i) s.add(1.137, 0.99 * i, 0.0, 0.0, 0.0, true);
  s.add(1.0, -0.985, 0.0, 1.0, 0.0, false);
  return s;
}

// a 5 x 5 square lattice of binder-held disks (overlap 1 %), struck by three dry disks
// from different sides, off-centre
Disks struck_block()
{
  Disks s;
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b) s.add(1.137, 0.99 * a, 0.99 * b, 0.0, 0.0, true);
  s.add(1.0, -0.95, 1.3, 1.0, -0.1, false);
  s.add(1.0, 2.2, 4.9, 0.2, -0.8, false);
  s.add(1.0, 4.5, -0.7, -0.3, 0.7, false);
  return s;
}

}    // namespace

TEST(BinderNetwork, StruckRowMovesTogetherInAHandfulOfPhases)
{
  Disks layers = struck_row(6), whole = struck_row(6);
  const double p0 = whole.momentum(0), ke0 = whole.kinetic();
  const Outcome l = resolve(layers, 0.5, false), w = resolve(whole, 0.5, true);
  // the row ends with one common velocity either way; the whole-network answer is the
  // limit of the e = 0 cascade
  for (int i = 1; i < 6; ++i) EXPECT_NEAR(whole.v[3 * i], whole.v[0], 1e-10);
  for (int q = 0; q < 3 * whole.n(); ++q) EXPECT_NEAR(whole.v[q], layers.v[q], 1e-7) << q;
  EXPECT_NEAR(whole.momentum(0), p0, 1e-13);
  EXPECT_LT(whole.kinetic(), ke0);
  printf("row: whole %d phases, layers %d phases\n", w.phases, l.phases);
  EXPECT_LT(w.phases * 4, l.phases);
}

TEST(BinderNetwork, StruckBlockMatchesTheLayeredCascade)
{
  Disks layers = struck_block(), whole = struck_block();
  const double px = whole.momentum(0), py = whole.momentum(1), ke0 = whole.kinetic();
  const Outcome l = resolve(layers, 0.5, false), w = resolve(whole, 0.5, true);
  double worst = 0.0;
  for (int q = 0; q < 3 * whole.n(); ++q) worst = std::max(worst, std::fabs(whole.v[q] - layers.v[q]));
  RecordProperty("largest_velocity_difference", std::to_string(worst));
  printf("block: whole %d phases %d sweeps, layers %d phases %d sweeps, largest velocity "
         "difference %.3e (impact speed 1)\n", w.phases, w.sweeps, l.phases, l.sweeps, worst);
  EXPECT_NEAR(whole.momentum(0), px, 1e-12);
  EXPECT_NEAR(whole.momentum(1), py, 1e-12);
  EXPECT_LT(whole.kinetic(), ke0);
  // no pair of the block is left approaching
  for (int i = 0; i < 25; ++i)
    for (int j = i + 1; j < 25; ++j) {
      const double dx = whole.x[3 * i] - whole.x[3 * j], dy = whole.x[3 * i + 1] - whole.x[3 * j + 1];
      if (dx * dx + dy * dy < 1.0) EXPECT_GT(whole.normal_velocity(i, j), -1e-8);
    }
  EXPECT_LT(worst, 1e-6);    // measured 1.7e-9: the cascade's threshold, not a model difference
  EXPECT_LT(w.phases * 4, l.phases);    // measured 16 against 118
}

TEST(BinderNetwork, WarmStartedPhasesGiveTheSameAnswerInFewerSweeps)
{
  Disks cold = struck_block(), warm = struck_block();
  const double px = warm.momentum(0), py = warm.momentum(1);
  const Outcome c = resolve(cold, 0.5, true, false), w = resolve(warm, 0.5, true, true);
  const double worst = [&] {
    double d = 0.0;
    for (int q = 0; q < 3 * warm.n(); ++q) d = std::max(d, std::fabs(warm.v[q] - cold.v[q]));
    return d;
  }();
  printf("block, whole network: cold %d phases %d sweeps, warm %d phases %d sweeps, largest "
         "velocity difference %.3e (impact speed 1)\n", c.phases, c.sweeps, w.phases, w.sweeps, worst);
  // each phase is solved to 1e-13 of the impact speed: the answers agree to that order
  EXPECT_LT(worst, 1e-11);
  EXPECT_NEAR(warm.momentum(0), px, 1e-12);
  EXPECT_NEAR(warm.momentum(1), py, 1e-12);
  EXPECT_LT(w.sweeps, c.sweeps);
}
