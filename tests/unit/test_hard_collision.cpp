// Unit tests of the binary hard-particle collision against closed-form outcomes.
#include "core/hard_collision.h"
#include "core/overlap_stats.h"

#include <gtest/gtest.h>

#include <cmath>

using wetagg::CollisionOutcome;
using wetagg::PairContact;

namespace {

struct Body {
  double m, x[3], v[3];
};

PairContact contact_of(const Body &i, const Body &j, double contact)
{
  PairContact c;
  c.contact = contact;
  c.rsq = 0.0;
  for (int k = 0; k < 3; ++k) {
    c.delta[k] = i.x[k] - j.x[k];
    c.dv[k] = i.v[k] - j.v[k];
    c.rsq += c.delta[k] * c.delta[k];
  }
  return c;
}

// applies the outcome, returns it
CollisionOutcome collide(Body &i, Body &j, double contact, double e)
{
  const CollisionOutcome out = wetagg::hard_collision(contact_of(i, j, contact), i.m, j.m, e);
  for (int k = 0; k < 3; ++k) {
    i.v[k] += out.impulse_i[k] / i.m;
    j.v[k] -= out.impulse_i[k] / j.m;
  }
  return out;
}

double kinetic(const Body &b)
{
  return 0.5 * b.m * (b.v[0] * b.v[0] + b.v[1] * b.v[1] + b.v[2] * b.v[2]);
}

}    // namespace

TEST(HardCollision, HeadOnEqualMassesExchangeScaledVelocity)
{
  // equal masses, head on: v_i' = ((1-e) v_i + (1+e) v_j)/2
  for (double e : {0.0, 0.5, 0.9, 1.0}) {
    Body a{1.0, {0.0, 0, 0}, {1.0, 0, 0}}, b{1.0, {0.99, 0, 0}, {-1.0, 0, 0}};
    const auto out = collide(a, b, 1.0, e);
    ASSERT_TRUE(out.collides);
    EXPECT_NEAR(a.v[0], -e, 1e-15);
    EXPECT_NEAR(b.v[0], e, 1e-15);
    EXPECT_NEAR(out.overlap, 0.01, 1e-12);
  }
}

TEST(HardCollision, HeadOnUnequalMassesMatchClosedForm)
{
  const double m1 = 1.0, m2 = 3.0, u1 = 2.0, u2 = -0.5, e = 0.7;
  Body a{m1, {0, 0, 0}, {u1, 0, 0}}, b{m2, {0, 0.98, 0}, {0, 0, 0}};
  // put them along y to test a direction other than x
  a.v[0] = 0.0;
  a.v[1] = u1;
  b.v[1] = u2;
  collide(a, b, 1.0, e);
  const double v1 = (m1 * u1 + m2 * u2 - m2 * e * (u1 - u2)) / (m1 + m2);
  const double v2 = (m1 * u1 + m2 * u2 + m1 * e * (u1 - u2)) / (m1 + m2);
  EXPECT_NEAR(a.v[1], v1, 1e-14);
  EXPECT_NEAR(b.v[1], v2, 1e-14);
  EXPECT_NEAR(a.v[0], 0.0, 1e-15);
}

TEST(HardCollision, ObliqueKeepsTangentialAndScalesNormal)
{
  const double e = 0.5, contact = 1.0;
  const double ang = 0.6, r = 0.985;
  Body a{2.0, {0, 0, 0}, {1.3, -0.4, 0.2}}, b{0.5, {r * std::cos(ang), r * std::sin(ang), 0}, {-0.2, 0.1, -0.3}};
  const double n[3] = {-std::cos(ang), -std::sin(ang), 0.0};    // from b to a
  auto dot = [](const double *p, const double *q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; };
  double g0[3], t0[3];
  for (int k = 0; k < 3; ++k) g0[k] = a.v[k] - b.v[k];
  const double gn0 = dot(g0, n);
  for (int k = 0; k < 3; ++k) t0[k] = g0[k] - gn0 * n[k];
  ASSERT_LT(gn0, 0.0);
  double p0[3];
  for (int k = 0; k < 3; ++k) p0[k] = a.m * a.v[k] + b.m * b.v[k];

  collide(a, b, contact, e);
  double g1[3], p1[3];
  for (int k = 0; k < 3; ++k) {
    g1[k] = a.v[k] - b.v[k];
    p1[k] = a.m * a.v[k] + b.m * b.v[k];
  }
  const double gn1 = dot(g1, n);
  EXPECT_NEAR(gn1, -e * gn0, 1e-14);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(g1[k] - gn1 * n[k], t0[k], 1e-14);    // tangential untouched
    EXPECT_NEAR(p1[k], p0[k], 1e-14);                 // momentum conserved
  }
}

TEST(HardCollision, EnergyConservedAtUnitRestitutionAndLostByNormalPartOtherwise)
{
  for (double e : {1.0, 0.9, 0.5, 0.0}) {
    Body a{1.5, {0, 0, 0}, {0.8, 0.3, -0.1}}, b{0.7, {0.6, 0.78, 0.1}, {-0.4, -0.9, 0.2}};
    const double mu = a.m * b.m / (a.m + b.m);
    const auto c = contact_of(a, b, 1.0);
    const double r = std::sqrt(c.rsq);
    const double gn = (c.dv[0] * c.delta[0] + c.dv[1] * c.delta[1] + c.dv[2] * c.delta[2]) / r;
    const double before = kinetic(a) + kinetic(b);
    collide(a, b, 1.0, e);
    const double after = kinetic(a) + kinetic(b);
    // loss = (1 - e^2)/2 * mu * gn^2: that fraction of the normal relative kinetic energy
    EXPECT_NEAR(before - after, 0.5 * (1.0 - e * e) * mu * gn * gn, 1e-13) << "e = " << e;
  }
}

TEST(HardCollision, SeparatingOrApartPairsUntouched)
{
  Body a{1.0, {0, 0, 0}, {-1.0, 0, 0}}, b{1.0, {0.95, 0, 0}, {1.0, 0, 0}};
  auto out = collide(a, b, 1.0, 0.9);
  EXPECT_FALSE(out.collides);
  EXPECT_DOUBLE_EQ(a.v[0], -1.0);
  EXPECT_DOUBLE_EQ(b.v[0], 1.0);
  EXPECT_NEAR(out.overlap, 0.05, 1e-12);    // overlapping but separating

  Body c{1.0, {0, 0, 0}, {1.0, 0, 0}}, d{1.0, {1.2, 0, 0}, {-1.0, 0, 0}};
  out = collide(c, d, 1.0, 0.9);    // approaching but not in contact
  EXPECT_FALSE(out.collides);
  EXPECT_DOUBLE_EQ(c.v[0], 1.0);

  // tangential motion only: neither approaching nor separating
  Body g{1.0, {0, 0, 0}, {0, 1.0, 0}}, h{1.0, {0.99, 0, 0}, {0, -1.0, 0}};
  out = collide(g, h, 1.0, 0.9);
  EXPECT_FALSE(out.collides);
}

TEST(HardCollision, PolydisperseContactDistance)
{
  // radii 0.3 and 0.2: contact 0.5
  Body a{1.0, {0, 0, 0}, {1, 0, 0}}, b{0.3, {0.49, 0, 0}, {0, 0, 0}};
  EXPECT_TRUE(collide(a, b, 0.5, 1.0).collides);
  Body c{1.0, {0, 0, 0}, {1, 0, 0}}, d{0.3, {0.51, 0, 0}, {0, 0, 0}};
  EXPECT_FALSE(collide(c, d, 0.5, 1.0).collides);
}

TEST(HardCollision, VirialScaleIsImpulseAlongSeparation)
{
  Body a{1.0, {0, 0, 0}, {1, 0, 0}}, b{1.0, {0.99, 0, 0}, {-1, 0, 0}};
  const auto out = wetagg::hard_collision(contact_of(a, b, 1.0), 1.0, 1.0, 0.5);
  EXPECT_NEAR(out.scale * (-0.99), out.impulse_i[0], 1e-15);
  EXPECT_NEAR(out.impulse_i[0], -1.5, 1e-14);    // (1+e) mu |g| = 1.5 * 0.5 * 2
}

TEST(FreshContact, DistinguishesNewFromPersistentContacts)
{
  // moving together at 1 per unit time, dt = 0.02: 0.01 overlap now, apart before
  Body a{1.0, {0, 0, 0}, {0.5, 0, 0}}, b{1.0, {0.99, 0, 0}, {-0.5, 0, 0}};
  EXPECT_TRUE(wetagg::fresh_contact(contact_of(a, b, 1.0), 0.02));
  // same overlap, slow approach: it was already overlapping at the start of the step
  Body c{1.0, {0, 0, 0}, {0.05, 0, 0}}, d{1.0, {0.99, 0, 0}, {-0.05, 0, 0}};
  EXPECT_FALSE(wetagg::fresh_contact(contact_of(c, d, 1.0), 0.02));
}

TEST(OverlapStats, MeanMaxAndTimeStepForTarget)
{
  wetagg::OverlapStats s;
  s.add_collision(true, 0.01);
  s.add_collision(true, 0.03);
  s.add_collision(false, 0.5);    // persistent: counted as a collision only
  EXPECT_DOUBLE_EQ(s.collisions, 3.0);
  EXPECT_DOUBLE_EQ(s.fresh, 2.0);
  EXPECT_DOUBLE_EQ(s.mean_overlap(), 0.02);
  EXPECT_DOUBLE_EQ(s.overlap_max, 0.03);
  EXPECT_DOUBLE_EQ(s.dt_for_target(0.01, 0.01), 0.005);
  wetagg::OverlapStats empty;
  EXPECT_DOUBLE_EQ(empty.dt_for_target(0.01, 0.02), 0.01);
  empty.merge(s);
  EXPECT_DOUBLE_EQ(empty.overlap_max, 0.03);
}
