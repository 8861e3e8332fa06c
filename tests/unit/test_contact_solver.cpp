// Unit tests of the simultaneous contact solver and of the contact timing.
#include "core/contact_solver.h"
#include "core/hard_collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using wetagg::ContactSolver;

namespace {

struct System {
  std::vector<double> m, x, v;    // 3 per particle for x and v
  int n() const { return static_cast<int>(m.size()); }
  double kinetic() const
  {
    double ke = 0.0;
    for (int i = 0; i < n(); ++i)
      for (int k = 0; k < 3; ++k) ke += 0.5 * m[i] * v[3 * i + k] * v[3 * i + k];
    return ke;
  }
  double momentum(int k) const
  {
    double p = 0.0;
    for (int i = 0; i < n(); ++i) p += m[i] * v[3 * i + k];
    return p;
  }
};

// the pair style's procedure on one rank without ghosts: detect, solve, apply
int resolve(System &s, double e, double dt, bool contact_rule, int max_sweeps = 200)
{
  ContactSolver solver;
  for (int i = 0; i < s.n(); ++i)
    for (int j = i + 1; j < s.n(); ++j) {
      wetagg::PairContact c;
      c.contact = 1.0;
      c.rsq = 0.0;
      for (int k = 0; k < 3; ++k) {
        c.delta[k] = s.x[3 * i + k] - s.x[3 * j + k];
        c.dv[k] = s.v[3 * i + k] - s.v[3 * j + k];
        c.rsq += c.delta[k] * c.delta[k];
      }
      if (c.rsq >= 1.0) continue;
      const double r = std::sqrt(c.rsq);
      const auto t = wetagg::contact_timing(c, dt);
      if (contact_rule && t.fresh) {
        solver.add(i, j, t.normal, 1.0, t.since, c.dv, s.m[i], s.m[j], e);
      } else {
        const double nrm[3] = {c.delta[0] / r, c.delta[1] / r, c.delta[2] / r};
        solver.add(i, j, nrm, r, 0.0, c.dv, s.m[i], s.m[j], e);
      }
    }
  std::vector<double> sums, dv(3 * s.n(), 0.0), inv(s.n());
  for (int i = 0; i < s.n(); ++i) inv[i] = 1.0 / s.m[i];
  solver.coupling(s.n(), sums);
  solver.set_weights(sums, inv.data());
  std::vector<const double *> vp(s.n());
  for (int i = 0; i < s.n(); ++i) vp[i] = &s.v[3 * i];
  int sweeps = 0;
  solver.sweep(vp.data(), dv.data(), inv.data(), s.n());
  ++sweeps;
  while (solver.residual(vp.data(), dv.data()) > 1e-12 * solver.largest_approach() && sweeps < max_sweeps) {
    solver.sweep(vp.data(), dv.data(), inv.data(), s.n(), true);
    ++sweeps;
  }
  std::vector<double> dx(3 * s.n(), 0.0);
  if (contact_rule) solver.displacements(dx.data(), inv.data(), s.n());
  for (int q = 0; q < 3 * s.n(); ++q) {
    s.v[q] += dv[q];
    s.x[q] += dx[q];
  }
  return sweeps;
}

}    // namespace

TEST(ContactTiming, HeadOnBacktracksToTouching)
{
  // centres 0.98 apart, closing at 2: touched 0.01 ago
  wetagg::PairContact c{{-0.98, 0, 0}, {2.0, 0, 0}, 0.98 * 0.98, 1.0};
  auto t = wetagg::contact_timing(c, 0.02);
  ASSERT_TRUE(t.fresh);
  EXPECT_NEAR(t.since, 0.01, 1e-14);
  EXPECT_NEAR(t.normal[0], -1.0, 1e-14);
  EXPECT_FALSE(wetagg::contact_timing(c, 0.005).fresh);    // overlapping before the step
}

TEST(ContactTiming, ObliqueNormalIsTheOneAtContact)
{
  // i moves along +x at 1 past j at the origin with impact parameter 0.6
  const double b = 0.6, s = 0.015;
  const double xc = -std::sqrt(1.0 - b * b);    // x of i at contact
  wetagg::PairContact c{{xc + s, b, 0}, {1.0, 0, 0}, 0.0, 1.0};
  c.rsq = c.delta[0] * c.delta[0] + b * b;
  auto t = wetagg::contact_timing(c, 0.02);
  ASSERT_TRUE(t.fresh);
  EXPECT_NEAR(t.since, s, 1e-12);
  EXPECT_NEAR(t.normal[0], xc, 1e-12);
  EXPECT_NEAR(t.normal[1], b, 1e-12);
}

TEST(ContactSolver, BinaryOneSweepEqualsClosedForm)
{
  System s{{1.0, 2.0}, {0, 0, 0, 0.99, 0, 0}, {1.0, 0.2, 0, -0.5, 0.1, 0}};
  const double e = 0.8;
  const double mu = 2.0 / 3.0, g = 1.0 - (-0.5);
  const int sweeps = resolve(s, e, 0.001, false);
  EXPECT_EQ(sweeps, 1);
  EXPECT_NEAR(s.v[0], 1.0 - (1 + e) * mu * g / 1.0, 1e-14);
  EXPECT_NEAR(s.v[3], -0.5 + (1 + e) * mu * g / 2.0, 1e-14);
  EXPECT_NEAR(s.v[1], 0.2, 1e-15);    // tangential untouched
}

TEST(ContactSolver, ContactRuleMatchesEventDrivenPositions)
{
  // head-on, equal masses, e = 1, touched 'since' ago: the outcome must be reflection at
  // the moment of contact followed by free flight for 'since'
  const double since = 0.004, v0 = 1.5;
  const double sep = 1.0 - 2 * v0 * since;
  System s{{1.0, 1.0}, {0, 0, 0, sep, 0, 0}, {v0, 0, 0, -v0, 0, 0}};
  resolve(s, 1.0, 0.01, true);
  EXPECT_NEAR(s.v[0], -v0, 1e-14);
  EXPECT_NEAR(s.v[3], v0, 1e-14);
  EXPECT_NEAR(s.x[0], -2 * v0 * since, 1e-14);
  EXPECT_NEAR(s.x[3], sep + 2 * v0 * since, 1e-14);
  // rule overlap (as published) leaves positions alone
  System o{{1.0, 1.0}, {0, 0, 0, sep, 0, 0}, {v0, 0, 0, -v0, 0, 0}};
  resolve(o, 1.0, 0.01, false);
  EXPECT_DOUBLE_EQ(o.x[0], 0.0);
  EXPECT_NEAR(o.v[0], -v0, 1e-14);
}

TEST(ContactSolver, ContactRuleDoesNotPushAParticleIntoItsPersistentPartner)
{
  // k at rest at 0; i at 0.9 closing on it at 0.1 (it already overlapped k when the step
  // began: a persistent contact); j at 1.885 closing at 1 touched i during the step
  // (1.003 apart at its start). With e = 0 the three leave together at vf = -1.1/3. j
  // is free after its collision: it is placed where the event-driven sequence puts it
  // (it moved at vf for 'since'). i is pressed against k: moving it by its fresh impulse
  // times 'since' would sink it 0.0095 deeper into k (the impulse from k, acting at the
  // end of the step, has no such correction), step after step; it stays where the drift
  // put it, as in the published rule.
  const double dt = 0.02, since = dt - 0.003 / 0.9, vf = -1.1 / 3.0;
  System s{{1.0, 1.0, 1.0}, {0, 0, 0, 0.9, 0, 0, 1.885, 0, 0}, {0, 0, 0, -0.1, 0, 0, -1.0, 0, 0}};
  resolve(s, 0.0, dt, true);
  for (int p = 0; p < 3; ++p) EXPECT_NEAR(s.v[3 * p], vf, 1e-10);
  EXPECT_NEAR(s.x[6], 1.885 + (vf + 1.0) * since, 1e-10);
  EXPECT_DOUBLE_EQ(s.x[3], 0.9);
  EXPECT_DOUBLE_EQ(s.x[0], 0.0);
}

TEST(ContactSolver, GrazingFreshPairSeparatingAtDetectionStillCollides)
{
  // i passes j (at rest, origin) along +x with impact parameter 0.9 and is already past
  // its closest approach: separating now, but it touched during the step
  const double b = 0.9, now = 0.2, dt = 0.7;
  System s{{1.0, 1.0}, {now, b, 0, 0, 0, 0}, {1.0, 0, 0, 0, 0, 0}};
  ASSERT_LT(now * now + b * b, 1.0);
  const double px = s.momentum(0), py = s.momentum(1);
  resolve(s, 1.0, dt, true);
  EXPECT_GT(s.v[1], 0.0) << "the impulse acts along the normal at contact";
  EXPECT_NEAR(s.kinetic(), 0.5, 1e-13);
  EXPECT_NEAR(s.momentum(0), px, 1e-14);
  EXPECT_NEAR(s.momentum(1), py, 1e-14);
  // the published rule sees a separating pair and does nothing
  System o{{1.0, 1.0}, {now, b, 0, 0, 0, 0}, {1.0, 0, 0, 0, 0, 0}};
  resolve(o, 1.0, dt, false);
  EXPECT_DOUBLE_EQ(o.v[1], 0.0);
}

TEST(ContactSolver, SimultaneousChainMeetsTargetsConservesMomentumAndEnergy)
{
  // a row of three touching disks, outer two closing in: the middle one sits in two
  // contacts; plain Jacobi would overshoot
  for (double e : {1.0, 0.6, 0.0}) {
    System s{{1.0, 1.0, 1.0}, {0, 0, 0, 0.99, 0.02, 0, 1.98, 0, 0}, {1.0, 0, 0, 0, 0, 0, -0.7, 0.1, 0}};
    const double ke0 = s.kinetic(), px = s.momentum(0), py = s.momentum(1);
    const int sweeps = resolve(s, e, 0.001, false);
    EXPECT_GT(sweeps, 1);
    EXPECT_NEAR(s.momentum(0), px, 1e-13);
    EXPECT_NEAR(s.momentum(1), py, 1e-13);
    if (e == 1.0)
      EXPECT_NEAR(s.kinetic(), ke0, 1e-10) << "elastic simultaneous impacts conserve energy";
    else
      EXPECT_LT(s.kinetic(), ke0);
  }
}

TEST(ContactSolver, ResultDoesNotDependOnPairOrder)
{
  System a{{1.0, 1.3, 0.7, 1.1}, {0, 0, 0, 0.97, 0.1, 0, 0.3, 0.95, 0, -0.5, 0.8, 0.1},
           {0.5, 0.2, 0, -0.6, 0.1, 0, 0.1, -0.9, 0.1, 0.7, -0.3, 0}};
  System b = a;
  // b: same particles numbered in reverse
  std::reverse(b.m.begin(), b.m.end());
  for (auto *vec : {&b.x, &b.v}) {
    std::vector<double> r(vec->size());
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) r[3 * i + k] = (*vec)[3 * (3 - i) + k];
    *vec = r;
  }
  resolve(a, 0.5, 0.001, true);
  resolve(b, 0.5, 0.001, true);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a.v[3 * i + k], b.v[3 * (3 - i) + k], 1e-13);
      EXPECT_NEAR(a.x[3 * i + k], b.x[3 * (3 - i) + k], 1e-13);
    }
}

namespace {
// Three disks in a row, diameter 1, unit masses: A (moving +x at 1) overlaps B, and B is
// short of contact with C by 'gap'. A-B collides (e = 1); B-C is a candidate short of
// contact (pair_style hard/overlap reach), allowed to approach at max(gap/dt, its own
// approach) before it collides. Returns the x velocities after the step's phases.
std::vector<double> row_with_gap(double gap, double dt, double vc = 0.0)
{
  std::vector<double> v = {1.0, 0, 0, 0, 0, 0, vc, 0, 0};
  const double n[3] = {-1.0, 0.0, 0.0};    // from the second disk of each pair to the first
  const double dv_ab[3] = {v[0] - v[3], 0.0, 0.0};
  ContactSolver solver;
  solver.add(0, 1, n, 0.99, 0.0, dv_ab, 1.0, 1.0, 1.0);
  const double g_bc = (v[3] - v[6]) * n[0];
  solver.add_candidate(1, 2, n, 1.0 + gap, 1.0, 1.0, 1.0, false, std::max(gap / dt, -g_bc));
  std::vector<double> sums, dv(9, 0.0), inv(3, 1.0);
  std::vector<const double *> vp = {&v[0], &v[3], &v[6]};
  for (int phase = 0; phase < 10; ++phase) {
    if (phase > 0) {
      if (solver.activate(vp.data(), dv.data(), 1e-9) == 0) break;
      solver.begin_phase();
    }
    solver.coupling(3, sums);
    solver.set_weights(sums, inv.data());
    solver.sweep(vp.data(), dv.data(), inv.data(), 3);
  }
  return {v[0] + dv[0], v[3] + dv[3], v[6] + dv[6]};
}
}    // namespace

TEST(ContactSolver, PairShortOfContactCollidesWhenPushedToCloseItsGapWithinTheStep)
{
  // pushed at 1 towards C, B closes a gap of 0.01 within a step of 0.1 (0.01 / 0.1 = 0.1 < 1):
  // the push goes on to C in the same step, as between hard disks in continuous time
  const std::vector<double> joined = row_with_gap(0.01, 0.1);
  EXPECT_NEAR(joined[0], 0.0, 1e-14);
  EXPECT_NEAR(joined[1], 0.0, 1e-14);
  EXPECT_NEAR(joined[2], 1.0, 1e-14);
  // within a step of 0.001 it would not (0.01 / 0.001 = 10 > 1): C waits for a later step
  const std::vector<double> apart = row_with_gap(0.01, 0.001);
  EXPECT_NEAR(apart[0], 0.0, 1e-14);
  EXPECT_NEAR(apart[1], 1.0, 1e-14);
  EXPECT_EQ(apart[2], 0.0);
  // C coming at B at 0.5 (allowed 0.5): B's push makes them approach at 1.5, so they collide;
  // B then rebounds into A. Momentum and (e = 1) energy are kept: A -0.5, B 0, C 1
  const std::vector<double> v = row_with_gap(0.01, 0.1, -0.5);
  EXPECT_NEAR(v[0], -0.5, 1e-14);
  EXPECT_NEAR(v[1], 0.0, 1e-14);
  EXPECT_NEAR(v[2], 1.0, 1e-14);
  EXPECT_NEAR(v[0] + v[1] + v[2], 1.0 - 0.5, 1e-14);
  EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1.0 + 0.25, 1e-13);
}

TEST(ContactSolver, LeftPushedNamesThePairANewPhaseWouldTakeWithoutTakingIt)
{
  // A (at 1) strikes B, which rests pressed on C (e = 0.5, unit masses): after the first
  // phase B moves at 0.75 into C. left_pushed names B-C with that speed and adds nothing;
  // activate() then takes the pair as it would have; after the whole cascade none is left.
  // The same with and without looking only at the moved pairs, and a candidate short of
  // contact whose allowed approach (2) exceeds the push is not named.
  for (const bool skip : {false, true})
    for (const double allow : {0.0, 2.0}) {
      std::vector<double> v = {1.0, 0, 0, 0, 0, 0, 0, 0, 0};
      const double n[3] = {-1.0, 0.0, 0.0};
      const double dv_ab[3] = {1.0, 0.0, 0.0};
      ContactSolver solver;
      solver.set_skip_unmoved(skip);
      solver.add(0, 1, n, 0.98, 0.0, dv_ab, 1.0, 1.0, 0.5);
      solver.add_candidate(1, 2, n, 0.99, 1.0, 1.0, 0.5, false, allow);
      std::vector<double> sums, dv(9, 0.0), inv(3, 1.0);
      std::vector<const double *> vp = {&v[0], &v[3], &v[6]};
      solver.coupling(3, sums);
      solver.set_weights(sums, inv.data());
      solver.sweep(vp.data(), dv.data(), inv.data(), 3);
      int i = -7, j = -7;
      double speed = -1.0;
      const bool left = solver.left_pushed(vp.data(), dv.data(), 1e-9, i, j, speed);
      if (allow > 0.0) {
        EXPECT_FALSE(left);
        EXPECT_EQ(solver.activate(vp.data(), dv.data(), 1e-9), 0);
        continue;
      }
      ASSERT_TRUE(left);
      EXPECT_EQ(i, 1);
      EXPECT_EQ(j, 2);
      EXPECT_NEAR(speed, 0.75, 1e-15);
      EXPECT_EQ(solver.contacts().size(), 1u);
      EXPECT_EQ(solver.activate(vp.data(), dv.data(), 1e-9), 1);
      int phases = 1;
      do {
        solver.begin_phase();
        solver.coupling(3, sums);
        solver.set_weights(sums, inv.data());
        solver.sweep(vp.data(), dv.data(), inv.data(), 3);
        ++phases;
      } while (solver.left_pushed(vp.data(), dv.data(), 1e-9, i, j, speed) &&
               solver.activate(vp.data(), dv.data(), 1e-9) > 0 && phases < 200);
      EXPECT_FALSE(solver.left_pushed(vp.data(), dv.data(), 1e-9, i, j, speed));
      EXPECT_EQ(solver.activate(vp.data(), dv.data(), 1e-9), 0);
      EXPECT_LT(phases, 200);
      EXPECT_NEAR(v[0] + dv[0] + v[3] + dv[3] + v[6] + dv[6], 1.0, 1e-14);
    }
}
