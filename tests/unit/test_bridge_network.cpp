// Unit tests of the implicit viscous liquid-bridge network (core/bridge_network.h) and of
// the bridge laws (core/bridge_laws.h): exact relaxation of a bridged pair, conservation
// and the backward-Euler equation on random clusters in 2D and 3D, and the ghost/exchange
// plumbing the LAMMPS fix relies on (ghost copies and periodic images in one process, and
// two "ranks" run in lock-step on two threads).
#include "core/bridge_laws.h"
#include "core/bridge_network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <utility>
#include <vector>

using wetagg::Bridge;
using wetagg::BridgeExchange;
using wetagg::BridgeNetwork;
using wetagg::SerialExchange;

namespace {

using Vec3 = std::array<double, 3>;

Vec3 cross(const Vec3 &a, const Vec3 &b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double dot(const Vec3 &a, const Vec3 &b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm(const Vec3 &a)
{
  return std::sqrt(dot(a, a));
}

struct Particles {
  int dim = 2;
  std::vector<double> x, v, w;  // 3 per particle
  std::vector<double> R, m, I, im, iI;
  int n() const { return static_cast<int>(R.size()); }
  void add(const Vec3 &pos, double radius, double mass, double inertia)
  {
    x.insert(x.end(), pos.begin(), pos.end());
    v.insert(v.end(), {0.0, 0.0, 0.0});
    w.insert(w.end(), {0.0, 0.0, 0.0});
    R.push_back(radius);
    m.push_back(mass);
    I.push_back(inertia);
    im.push_back(1.0 / mass);
    iI.push_back(1.0 / inertia);
  }
  Vec3 get(const std::vector<double> &a, int p) const { return {a[3 * p], a[3 * p + 1], a[3 * p + 2]}; }
  Vec3 momentum() const
  {
    Vec3 P{0.0, 0.0, 0.0};
    for (int p = 0; p < n(); ++p)
      for (int k = 0; k < 3; ++k) P[k] += m[p] * v[3 * p + k];
    return P;
  }
  // orbital (about the origin) plus spin
  Vec3 angular_momentum(bool with_spin = true) const
  {
    Vec3 L{0.0, 0.0, 0.0};
    for (int p = 0; p < n(); ++p) {
      const Vec3 o = cross(get(x, p), get(v, p));
      for (int k = 0; k < 3; ++k) L[k] += m[p] * o[k] + (with_spin ? I[p] * w[3 * p + k] : 0.0);
    }
    return L;
  }
  double momentum_scale() const
  {
    double s = 0.0;
    for (int p = 0; p < n(); ++p) s += m[p] * norm(get(v, p));
    return s;
  }
  double angular_scale() const
  {
    double s = 0.0;
    for (int p = 0; p < n(); ++p) s += m[p] * norm(get(x, p)) * norm(get(v, p)) + I[p] * norm(get(w, p));
    return s;
  }
  double kinetic() const
  {
    double e = 0.0;
    for (int p = 0; p < n(); ++p)
      e += 0.5 * m[p] * dot(get(v, p), get(v, p)) + 0.5 * I[p] * dot(get(w, p), get(w, p));
    return e;
  }
};

struct Link {
  int i, j;
  Vec3 shift;  // image vector added to x_j (periodic bridges)
  double cn, ct;
};

// Bridge geometry as the test sees it, independent of BridgeNetwork's frame.
struct Geometry {
  Vec3 n;
  double ai, aj;
};

Geometry geometry(const Particles &P, const Link &l)
{
  Vec3 d;
  for (int k = 0; k < 3; ++k) d[k] = P.x[3 * l.j + k] + l.shift[k] - P.x[3 * l.i + k];
  if (P.dim == 2) d[2] = 0.0;
  const double r = norm(d);
  Geometry g;
  for (int k = 0; k < 3; ++k) g.n[k] = d[k] / r;
  g.ai = r * P.R[l.i] / (P.R[l.i] + P.R[l.j]);
  g.aj = r * P.R[l.j] / (P.R[l.i] + P.R[l.j]);
  return g;
}

// g = v_i - v_j + (a_i w_i + a_j w_j) x n
Vec3 relative_velocity(const Particles &P, const Link &l)
{
  const Geometry G = geometry(P, l);
  Vec3 W;
  for (int k = 0; k < 3; ++k) W[k] = G.ai * P.w[3 * l.i + k] + G.aj * P.w[3 * l.j + k];
  const Vec3 s = cross(W, G.n);
  Vec3 g;
  for (int k = 0; k < 3; ++k) g[k] = P.v[3 * l.i + k] - P.v[3 * l.j + k] + s[k];
  return g;
}

void build(BridgeNetwork &net, const Particles &P, const std::vector<Link> &links,
           const std::vector<Vec3> *warm = nullptr, const std::vector<bool> *contact = nullptr,
           const std::vector<double> *approach = nullptr)
{
  net.clear();
  for (std::size_t b = 0; b < links.size(); ++b) {
    const Link &l = links[b];
    Vec3 xj;
    for (int k = 0; k < 3; ++k) xj[k] = P.x[3 * l.j + k] + l.shift[k];
    net.add(l.i, l.j, &P.x[3 * l.i], xj.data(), P.R[l.i], P.R[l.j], l.cn, l.ct,
            warm ? (*warm)[b].data() : nullptr, contact ? bool((*contact)[b]) : false,
            approach ? (*approach)[b] : 0.0);
  }
}

// Squared norms of the active part of a relative velocity g (normal always; tangential
// where ct > 0: in 2D the in-plane tangent only) and of the backward-Euler residual
// g - C^{-1} lambda / dt.
struct ActiveNorms {
  double g2 = 0.0, res2 = 0.0;
};

void accumulate(const Particles &P, const Link &l, const Vec3 &g, const Vec3 &lam, double dt,
                ActiveNorms &s)
{
  const Geometry G = geometry(P, l);
  const double gn = dot(g, G.n), ln = dot(lam, G.n);
  s.g2 += gn * gn;
  s.res2 += std::pow(gn - ln / (l.cn * dt), 2);
  if (l.ct <= 0.0) return;
  if (P.dim == 2) {
    const Vec3 t{-G.n[1], G.n[0], 0.0};
    const double gt = dot(g, t), lt = dot(lam, t);
    s.g2 += gt * gt;
    s.res2 += std::pow(gt - lt / (l.ct * dt), 2);
  } else {
    for (int k = 0; k < 3; ++k) {
      const double gt = g[k] - gn * G.n[k], lt = lam[k] - ln * G.n[k];
      s.g2 += gt * gt;
      s.res2 += std::pow(gt - lt / (l.ct * dt), 2);
    }
  }
}

// Random bridged cluster on a jittered lattice: 10 x 5 in 2D, 5 x 5 x 2 in 3D (50
// particles), radii 0.4-0.6, masses 0.5-2, bridges where the gap is below 0.12, with
// dt c / m_red between 20 and 80 at dt = 1; a quarter of the bridges without tangential
// part.
struct Cluster {
  Particles P;
  std::vector<Link> links;
};

Cluster make_cluster(int dim, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto u = [&](double a, double b) { return a + (b - a) * U(gen); };
  Cluster c;
  c.P.dim = dim;
  const int nx = dim == 2 ? 10 : 5, ny = 5, nz = dim == 2 ? 1 : 2;
  for (int a = 0; a < nx; ++a)
    for (int b = 0; b < ny; ++b)
      for (int e = 0; e < nz; ++e) {
        const Vec3 pos{a + u(-0.1, 0.1), b + u(-0.1, 0.1), dim == 2 ? 0.0 : e + u(-0.1, 0.1)};
        const double R = u(0.4, 0.6), m = u(0.5, 2.0);
        c.P.add(pos, R, m, (dim == 2 ? 0.5 : 0.4) * m * R * R);
      }
  for (int p = 0; p < c.P.n(); ++p)
    for (int k = 0; k < 3; ++k) {
      c.P.v[3 * p + k] = (dim == 2 && k == 2) ? 0.0 : u(-1.0, 1.0);
      c.P.w[3 * p + k] = (dim == 2 && k < 2) ? 0.0 : u(-1.0, 1.0);
    }
  for (int i = 0; i < c.P.n(); ++i)
    for (int j = i + 1; j < c.P.n(); ++j) {
      const Vec3 d{c.P.x[3 * j] - c.P.x[3 * i], c.P.x[3 * j + 1] - c.P.x[3 * i + 1],
                   c.P.x[3 * j + 2] - c.P.x[3 * i + 2]};
      if (norm(d) - c.P.R[i] - c.P.R[j] >= 0.12) continue;
      const double mred = c.P.m[i] * c.P.m[j] / (c.P.m[i] + c.P.m[j]);
      Link l{i, j, {0.0, 0.0, 0.0}, 40.0 * mred * u(0.5, 2.0), 0.0};
      l.ct = U(gen) < 0.25 ? 0.0 : l.cn * u(0.3, 1.5);
      c.links.push_back(l);
    }
  return c;
}

double max_abs_diff(const std::vector<double> &a, const std::vector<double> &b)
{
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::fabs(a[k] - b[k]));
  return d;
}

double max_abs(const std::vector<double> &a)
{
  double d = 0.0;
  for (double x : a) d = std::max(d, std::fabs(x));
  return d;
}

// ---------------------------------------------------------------------------------------
// 1. An isolated pair: exact relaxation after a kick

// Two touching equal discs (R = 0.5, m = 1), constant law, tau = 1. Kick: relative normal
// velocity v0 = 1 (apart). Each step: solve, then drift x += dt v (the kick is followed by a
// solve before the first drift). Backward Euler gives g_k = v0 q^k, q = 1/(1 + dt/tau), so
// the separation after k steps is exactly v0 tau (1 - q^k).
void pair_normal_kick(double dt_over_tau, int steps)
{
  const double tau = 1.0, dt = dt_over_tau * tau, v0 = 1.0, R = 0.5, m = 1.0;
  Particles P;
  P.add({0.0, 0.0, 0.0}, R, m, 0.5 * m * R * R);
  P.add({1.0, 0.0, 0.0}, R, m, 0.5 * m * R * R);
  P.v = {-0.5 * v0, 0.0, 0.0, 0.5 * v0, 0.0, 0.0};
  const wetagg::BridgeCoefficients c = wetagg::constant_bridge_law(m, m, tau);
  BridgeNetwork net(2);
  SerialExchange ex;
  const double q = 1.0 / (1.0 + dt / tau);
  Vec3 lam{0.0, 0.0, 0.0};
  const Vec3 p0 = P.momentum();
  for (int k = 1; k <= steps; ++k) {
    net.clear();
    net.add(0, 1, &P.x[0], &P.x[3], R, R, c.cn, c.ct, lam.data());
    // tol 1e-12: last step's impulse, the warm start, is 1 + dt/tau times this step's, and
    // the cancellation in B u* - A lambda0 leaves a relative residual of about 1e-16 (1 + dt/tau)
    const BridgeNetwork::Result res =
        net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, 1e-12, 20, ex);
    ASSERT_TRUE(res.converged);
    ASSERT_LE(res.iterations, 1);  // the block preconditioner is exact for one bridge
    for (int e = 0; e < 3; ++e) lam[e] = net.bridges()[0].lambda[e];
    for (int e = 0; e < 6; ++e) P.x[e] += dt * P.v[e];
    const double s = P.x[3] - P.x[0] - 1.0, t = k * dt;
    const double exact = v0 * tau * (1.0 - std::exp(-t / tau));
    const double discrete = v0 * tau * (1.0 - std::pow(q, k));
    EXPECT_NEAR(s, discrete, 1e-13) << "step " << k;
    if (dt_over_tau > 1.0 && k == 1) {
      // the first step is short of v0 tau by exactly the factor 1/(1 + dt/tau)
      EXPECT_NEAR(s, v0 * tau * (1.0 - 1.0 / (1.0 + dt / tau)), 1e-14);
      std::printf("[pair normal] dt/tau = %g: step 1 short of v0 tau by %.6f (1/(1+dt/tau) = %.6f), "
                  "off the discrete value by %.1e v0 tau\n",
                  dt_over_tau, 1.0 - s / (v0 * tau), 1.0 / (1.0 + dt / tau),
                  std::fabs(s - discrete) / (v0 * tau));
    } else if (t > 5.0 * tau) {
      EXPECT_LE(std::fabs(s - exact), 0.01 * v0 * tau) << "step " << k;
      if (dt_over_tau > 1.0 && k == 2)
        std::printf("[pair normal] dt/tau = %g: step 2 off the continuous solution by %.3e v0 tau\n",
                    dt_over_tau, std::fabs(s - exact) / (v0 * tau));
    }
    if (k == steps) {
      EXPECT_NEAR(s, v0 * tau, 1e-10);
      std::printf("[pair normal] dt/tau = %g: after %d steps off v0 tau by %.1e\n", dt_over_tau, k,
                  std::fabs(s - v0 * tau));
    }
    const Vec3 p = P.momentum();
    EXPECT_NEAR(p[0], p0[0], 1e-15);
    EXPECT_NEAR(p[1], p0[1], 1e-15);
  }
}

TEST(BridgeNetwork, PairNormalKickGivesExactDisplacement)
{
  pair_normal_kick(0.1, 300);
  pair_normal_kick(40.0, 10);
}

// Tangential kick of the same pair, with spin. The tangential relative velocity of the
// contact point, g_t = (v_i - v_j).t + R (w_i + w_j), changes by (1/m_i + 1/m_j + a_i^2/I_i
// + a_j^2/I_j) = 2/m + 2 R^2/(m R^2/2) = 6/m per unit tangential impulse; with c_t = m_red/tau
// = m/(2 tau) it relaxes with tau_t = tau/3. The geometry is held fixed (the bridge stays
// along x) and the slip of the contact points, the integral of g_t, is accumulated with
// the end-of-step g_t: exactly g_t0 tau_t (1 - q^k), q = 1/(1 + dt/tau_t).
void pair_tangential_kick(double dt_over_tau, int steps)
{
  const double tau = 1.0, dt = dt_over_tau * tau, R = 0.5, m = 1.0, tau_t = tau / 3.0;
  Particles P;
  P.add({0.0, 0.0, 0.0}, R, m, 0.5 * m * R * R);
  P.add({1.0, 0.0, 0.0}, R, m, 0.5 * m * R * R);
  // a kick without momentum or angular momentum (orbital 1 x (-0.1) plus spin 0.125 x 0.8),
  // so that the velocities themselves, not only their relative part, decay to 0 and the
  // relative tolerance stays reachable to the end (a remaining rigid motion of speed U would
  // put a floor of about 1e-16 U under |B u|)
  P.v = {0.0, 0.1, 0.0, 0.0, -0.1, 0.0};
  P.w = {0.0, 0.0, 0.4, 0.0, 0.0, 0.4};
  auto gt = [&] { return P.v[1] - P.v[4] + R * (P.w[2] + P.w[5]); };
  const double g0 = gt();  // 0.6
  const wetagg::BridgeCoefficients c = wetagg::constant_bridge_law(m, m, tau);
  BridgeNetwork net(2);
  SerialExchange ex;
  const double q = 1.0 / (1.0 + dt / tau_t);
  const Vec3 p0 = P.momentum(), L0 = P.angular_momentum();
  Vec3 lam{0.0, 0.0, 0.0};
  double slip = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double before = gt();
    net.clear();
    net.add(0, 1, &P.x[0], &P.x[3], R, R, c.cn, c.ct, lam.data());
    // tol 1e-12: last step's impulse, the warm start, is 1 + dt/tau times this step's, and
    // the cancellation in B u* - A lambda0 leaves a relative residual of about 1e-16 (1 + dt/tau)
    const BridgeNetwork::Result res =
        net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, 1e-12, 20, ex);
    ASSERT_TRUE(res.converged);
    for (int e = 0; e < 3; ++e) lam[e] = net.bridges()[0].lambda[e];
    EXPECT_NEAR(gt(), before * q, 1e-15) << "step " << k;
    EXPECT_EQ(P.v[0] - P.v[3], 0.0);  // no normal motion appears
    slip += dt * gt();
    const double t = k * dt;
    const double exact = g0 * tau_t * (1.0 - std::exp(-t / tau_t));
    EXPECT_NEAR(slip, g0 * tau_t * (1.0 - std::pow(q, k)), 1e-13) << "step " << k;
    if (dt_over_tau > 1.0 && k == 1) {
      EXPECT_NEAR(slip, g0 * tau_t * (1.0 - 1.0 / (1.0 + dt / tau_t)), 1e-14);
    } else if (t > 5.0 * tau_t) {
      EXPECT_LE(std::fabs(slip - exact), 0.01 * std::fabs(g0) * tau_t) << "step " << k;
    }
    if (k == steps) {
      EXPECT_NEAR(slip, g0 * tau_t, 1e-10);
      std::printf("[pair tangential] dt/tau = %g: after %d steps off g_t0 tau/3 by %.1e\n", dt_over_tau,
                  k, std::fabs(slip - g0 * tau_t));
    }
  }
  const Vec3 p = P.momentum(), L = P.angular_momentum();
  for (int e = 0; e < 3; ++e) {
    EXPECT_NEAR(p[e], p0[e], 1e-15);
    EXPECT_NEAR(L[e], L0[e], 1e-15);
  }
}

TEST(BridgeNetwork, PairTangentialKickRelaxesWithTauOverThree)
{
  pair_tangential_kick(0.1, 120);
  pair_tangential_kick(40.0, 6);
}

// A particle with inverse mass (and inverse inertia) 0 does not move; the other relaxes
// towards it with m_red = m (constant law with an infinite mass).
TEST(BridgeNetwork, FixedParticleHoldsItsPartner)
{
  const double tau = 1.0, dt = 40.0, R = 0.5, m = 2.0;
  Particles P;
  P.add({0.0, 0.0, 0.0}, R, m, 0.4 * m * R * R);
  P.add({0.6, 0.8, 0.0}, R, m, 0.4 * m * R * R);
  P.im[0] = P.iI[0] = 0.0;
  P.v = {0.0, 0.0, 0.0, 0.3, -0.2, 0.1};
  P.w = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const wetagg::BridgeCoefficients c = wetagg::constant_bridge_law(HUGE_VAL, m, tau);
  EXPECT_DOUBLE_EQ(c.cn, m / tau);
  BridgeNetwork net(3);
  SerialExchange ex;
  net.add(0, 1, &P.x[0], &P.x[3], R, R, c.cn, 0.0);
  const Vec3 n{0.6, 0.8, 0.0}, v1{0.3, -0.2, 0.1};
  const double gn = -dot(v1, n);
  const BridgeNetwork::Result res =
      net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, 1e-14, 20, ex);
  EXPECT_TRUE(res.converged);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(P.v[k], 0.0);
  const Vec3 v1n{P.v[3], P.v[4], P.v[5]};
  EXPECT_NEAR(-dot(v1n, n), gn / (1.0 + dt / tau), 1e-15);
  // the tangential velocity of the free particle is untouched (central bridge)
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v1n[k] - dot(v1n, n) * n[k], v1[k] - dot(v1, n) * n[k], 1e-15);
}

// ---------------------------------------------------------------------------------------
// 2. Random clusters

void cluster_checks(int dim)
{
  const double dt = 1.0;
  Cluster c = make_cluster(dim, 1234u + dim);
  const int N = c.P.n();
  ASSERT_EQ(N, 50);
  ASSERT_GT(c.links.size(), 60u);
  int no_tangent = 0;
  for (const Link &l : c.links) no_tangent += l.ct == 0.0;
  ASSERT_GT(no_tangent, 5);
  SerialExchange ex;

  for (const double tol : {1e-10, 1e-2}) {
    const int maxit = tol < 1e-5 ? 1000 : 3;
    Particles P = c.P;
    const Vec3 p0 = P.momentum(), L0 = P.angular_momentum();
    const double ke0 = P.kinetic(), pscale = P.momentum_scale(), lscale = P.angular_scale();
    std::vector<Vec3> g0(c.links.size());
    for (std::size_t b = 0; b < c.links.size(); ++b) g0[b] = relative_velocity(P, c.links[b]);
    BridgeNetwork net(dim);
    build(net, P, c.links);
    const BridgeNetwork::Result res =
        net.solve(N, N, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, tol, maxit, ex);

    const Vec3 p = P.momentum(), L = P.angular_momentum();
    double dp = 0.0, dl = 0.0;
    for (int k = 0; k < 3; ++k) {
      dp = std::max(dp, std::fabs(p[k] - p0[k]));
      dl = std::max(dl, std::fabs(L[k] - L0[k]));
    }
    EXPECT_LE(dp, 1e-12 * pscale);
    EXPECT_LE(dl, 1e-12 * lscale);
    const double ke = P.kinetic();
    EXPECT_LT(ke, ke0);
    EXPECT_NEAR(ke - ke0, -net.dissipation(), 1e-12 * ke0);
    std::printf("[cluster %dD] tol %g: %d iterations (maxit %d), residual %.3e, %zu bridges, |dP|/sum "
                "m|v| = %.2e, "
                "|dL|/scale = %.2e, KE %.4f -> %.4f, |dKE + dissipation|/KE = %.2e\n",
                dim, tol, res.iterations, maxit, res.residual, c.links.size(), dp / pscale, dl / lscale,
                ke0, ke, std::fabs(ke - ke0 + net.dissipation()) / ke0);

    // bridges without tangential part carry exactly no tangential impulse
    for (std::size_t b = 0; b < c.links.size(); ++b) {
      if (c.links[b].ct != 0.0) continue;
      const Bridge &br = net.bridges()[b];
      EXPECT_EQ(br.local[1], 0.0);
      EXPECT_EQ(br.local[2], 0.0);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(br.lambda[k], br.local[0] * br.n[k]);
    }
    if (dim == 2) {
      for (const Bridge &br : net.bridges()) EXPECT_EQ(br.lambda[2], 0.0);
    }

    if (tol < 1e-5) {
      EXPECT_TRUE(res.converged);
      // the backward-Euler equation lambda = dt C g(u), with g from the new velocities,
      // holds to the solver tolerance (relative to |B u*|)
      ActiveNorms s, s0;
      for (std::size_t b = 0; b < c.links.size(); ++b) {
        const Bridge &br = net.bridges()[b];
        const Vec3 lam{br.lambda[0], br.lambda[1], br.lambda[2]};
        accumulate(P, c.links[b], relative_velocity(P, c.links[b]), lam, dt, s);
        accumulate(P, c.links[b], g0[b], {0.0, 0.0, 0.0}, dt, s0);
      }
      const double rel = std::sqrt(s.res2) / std::sqrt(s0.g2);
      EXPECT_LE(rel, tol);
      EXPECT_NEAR(rel, res.residual, 1e-3 * tol);
      std::printf("[cluster %dD] backward-Euler residual from the test's own g: %.3e\n", dim, rel);

      // warm start with the converged impulses from the same u*: nothing left to do
      Particles Q = c.P;
      std::vector<Vec3> warm(c.links.size());
      for (std::size_t b = 0; b < c.links.size(); ++b)
        for (int k = 0; k < 3; ++k) warm[b][k] = net.bridges()[b].lambda[k];
      BridgeNetwork again(dim);
      build(again, Q, c.links, &warm);
      const BridgeNetwork::Result r2 =
          again.solve(N, N, Q.im.data(), Q.iI.data(), Q.v.data(), Q.w.data(), dt, tol, maxit, ex);
      EXPECT_EQ(r2.iterations, 0);
      EXPECT_TRUE(r2.converged);
      EXPECT_LE(max_abs_diff(Q.v, P.v), 1e-14 * max_abs(c.P.v));
      EXPECT_LE(max_abs_diff(Q.w, P.w), 1e-14 * max_abs(c.P.w));
    }
  }

  // rigid motion: no relative velocity anywhere, no impulse
  {
    Particles P = c.P;
    const Vec3 V = dim == 2 ? Vec3{0.3, -0.7, 0.0} : Vec3{0.3, -0.7, 0.5};
    const Vec3 W = dim == 2 ? Vec3{0.0, 0.0, 0.45} : Vec3{-0.2, 0.35, 0.45};
    for (int p = 0; p < N; ++p) {
      const Vec3 o = cross(W, P.get(P.x, p));
      for (int k = 0; k < 3; ++k) {
        P.v[3 * p + k] = V[k] + o[k];
        P.w[3 * p + k] = W[k];
      }
    }
    const Particles before = P;
    BridgeNetwork net(dim);
    build(net, P, c.links);
    net.solve(N, N, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, 1e-10, 1000, ex);
    double lmax = 0.0, cmax = 0.0;
    for (std::size_t b = 0; b < c.links.size(); ++b) {
      cmax = std::max(cmax, c.links[b].cn * dt);
      for (int k = 0; k < 3; ++k) lmax = std::max(lmax, std::fabs(net.bridges()[b].lambda[k]));
    }
    const double speed = max_abs(before.v);
    EXPECT_LE(lmax, 1e-13 * cmax * speed);
    EXPECT_LE(max_abs_diff(P.v, before.v), 1e-13 * speed);
    EXPECT_LE(max_abs_diff(P.w, before.w), 1e-13 * norm(W));
    std::printf("[cluster %dD] rigid motion: largest impulse %.2e (dt c |v| = %.2e)\n", dim, lmax,
                cmax * speed);
  }
}

TEST(BridgeNetwork, Cluster2D)
{
  cluster_checks(2);
}
TEST(BridgeNetwork, Cluster3D)
{
  cluster_checks(3);
}

// A pure translation gives B u* = 0 exactly: immediate return, lambda = 0 even with a warm
// start.
TEST(BridgeNetwork, PureTranslationReturnsAtOnce)
{
  Cluster c = make_cluster(3, 99u);
  const int N = c.P.n();
  for (int p = 0; p < N; ++p) {
    c.P.v[3 * p] = 0.25;
    c.P.v[3 * p + 1] = -0.5;
    c.P.v[3 * p + 2] = 0.125;
    c.P.w[3 * p] = c.P.w[3 * p + 1] = c.P.w[3 * p + 2] = 0.0;
  }
  std::vector<Vec3> warm(c.links.size(), Vec3{1.0, 2.0, 3.0});
  BridgeNetwork net(3);
  build(net, c.P, c.links, &warm);
  SerialExchange ex;
  const std::vector<double> v0 = c.P.v;
  const BridgeNetwork::Result res =
      net.solve(N, N, c.P.im.data(), c.P.iI.data(), c.P.v.data(), c.P.w.data(), 1.0, 1e-10, 100, ex);
  EXPECT_EQ(res.iterations, 0);
  EXPECT_TRUE(res.converged);
  EXPECT_EQ(c.P.v, v0);
  for (const Bridge &br : net.bridges())
    for (int k = 0; k < 3; ++k) EXPECT_EQ(br.lambda[k], 0.0);
  EXPECT_EQ(net.dissipation(), 0.0);
}

// In 2D only v_x, v_y and w_z take part: out-of-plane components (which a 2D LAMMPS run
// keeps at 0) are neither read nor changed.
TEST(BridgeNetwork, TwoDimensionsIgnoresOutOfPlaneComponents)
{
  Cluster c = make_cluster(2, 7u);
  const int N = c.P.n();
  Particles A = c.P, B = c.P;
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int p = 0; p < N; ++p) {
    B.v[3 * p + 2] = U(gen);
    B.w[3 * p] = U(gen);
    B.w[3 * p + 1] = U(gen);
    B.x[3 * p + 2] = U(gen);
  }
  const Particles B0 = B;
  SerialExchange ex;
  BridgeNetwork na(2), nb(2);
  build(na, A, c.links);
  build(nb, B, c.links);
  na.solve(N, N, A.im.data(), A.iI.data(), A.v.data(), A.w.data(), 1.0, 1e-10, 1000, ex);
  nb.solve(N, N, B.im.data(), B.iI.data(), B.v.data(), B.w.data(), 1.0, 1e-10, 1000, ex);
  for (int p = 0; p < N; ++p) {
    EXPECT_EQ(B.v[3 * p + 2], B0.v[3 * p + 2]);
    EXPECT_EQ(B.w[3 * p], B0.w[3 * p]);
    EXPECT_EQ(B.w[3 * p + 1], B0.w[3 * p + 1]);
    for (int k = 0; k < 2; ++k) EXPECT_EQ(B.v[3 * p + k], A.v[3 * p + k]);
    EXPECT_EQ(B.w[3 * p + 2], A.w[3 * p + 2]);
  }
}

// ---------------------------------------------------------------------------------------
// 3. Exchange plumbing

// Ghost rows k >= nowned are copies of owned particles owner[k - nowned].
class GhostCopyExchange : public BridgeExchange {
 public:
  GhostCopyExchange(int nowned, std::vector<int> owner) : nowned_(nowned), owner_(std::move(owner)) {}
  void reverse_add(std::vector<double> &data, int width) override
  {
    for (std::size_t g = 0; g < owner_.size(); ++g)
      for (int c = 0; c < width; ++c) data[owner_[g] * width + c] += data[(nowned_ + g) * width + c];
  }
  void forward(std::vector<double> &data, int width) override
  {
    for (std::size_t g = 0; g < owner_.size(); ++g)
      for (int c = 0; c < width; ++c) data[(nowned_ + g) * width + c] = data[owner_[g] * width + c];
  }
  double sum(double local) override { return local; }
  double max(double local) override { return local; }

 private:
  int nowned_;
  std::vector<int> owner_;
};

// A 2D strip, periodic in x with period 10: the links across the boundary join column 9 to
// the image of column 0.
Cluster make_periodic_strip(unsigned seed)
{
  Cluster c = make_cluster(2, seed);
  const double Lx = 10.0;
  std::mt19937 gen(seed + 1);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < c.P.n(); ++i)
    for (int j = i + 1; j < c.P.n(); ++j) {
      const double dx = c.P.x[3 * j] - c.P.x[3 * i];
      if (std::fabs(dx) < 0.5 * Lx) continue;  // already considered by make_cluster
      const double sx = dx > 0.0 ? -Lx : Lx;
      const Vec3 d{dx + sx, c.P.x[3 * j + 1] - c.P.x[3 * i + 1], 0.0};
      if (norm(d) - c.P.R[i] - c.P.R[j] >= 0.12) continue;
      const double mred = c.P.m[i] * c.P.m[j] / (c.P.m[i] + c.P.m[j]);
      Link l{i, j, {sx, 0.0, 0.0}, 40.0 * mred * (0.5 + 1.5 * U(gen)), 0.0};
      l.ct = U(gen) < 0.25 ? 0.0 : l.cn * (0.3 + 1.2 * U(gen));
      c.links.push_back(l);
    }
  return c;
}

TEST(BridgeNetwork, GhostCopiesAndImagesAgreeWithDirectSolve)
{
  Cluster c = make_periodic_strip(31u);
  const int N = c.P.n();
  int wrapped = 0;
  for (const Link &l : c.links) wrapped += l.shift[0] != 0.0;
  ASSERT_GE(wrapped, 3);
  const double dt = 1.0, tol = 1e-13;

  // direct: bridges reference the owned particles, the image through the positions
  Particles D = c.P;
  BridgeNetwork nd(2);
  build(nd, D, c.links);
  SerialExchange serial;
  const BridgeNetwork::Result rd =
      nd.solve(N, N, D.im.data(), D.iI.data(), D.v.data(), D.w.data(), dt, tol, 1000, serial);

  // ghosts: every periodic partner and, for every third other bridge, particle i, are
  // reached through ghost copies (one per particle and image) appended after the owned
  Particles G = c.P;
  std::vector<int> owner;
  std::map<std::pair<int, int>, int> ghost_of;  // (particle, image sign) -> ghost index
  auto ghost = [&](int p, double sx) {
    const std::pair<int, int> key{p, sx > 0.0 ? 1 : (sx < 0.0 ? -1 : 0)};
    auto it = ghost_of.find(key);
    if (it != ghost_of.end()) return it->second;
    const int k = G.n();
    G.add({G.x[3 * p] + sx, G.x[3 * p + 1], G.x[3 * p + 2]}, G.R[p], G.m[p], G.I[p]);
    for (int e = 0; e < 3; ++e) {
      G.v[3 * k + e] = G.v[3 * p + e];
      G.w[3 * k + e] = G.w[3 * p + e];
    }
    owner.push_back(p);
    ghost_of[key] = k;
    return k;
  };
  std::vector<Link> glinks = c.links;
  for (std::size_t b = 0; b < glinks.size(); ++b) {
    Link &l = glinks[b];
    if (l.shift[0] != 0.0) {
      l.j = ghost(l.j, l.shift[0]);
      l.shift = {0.0, 0.0, 0.0};
    } else if (b % 3 == 0) {
      l.i = ghost(l.i, 0.0);
    }
  }
  const int nall = G.n();
  ASSERT_GT(nall, N + 5);
  BridgeNetwork ng(2);
  build(ng, G, glinks);
  GhostCopyExchange gx(N, owner);
  const BridgeNetwork::Result rg =
      ng.solve(N, nall, G.im.data(), G.iI.data(), G.v.data(), G.w.data(), dt, tol, 1000, gx);

  EXPECT_TRUE(rd.converged);
  EXPECT_TRUE(rg.converged);
  EXPECT_EQ(rd.iterations, rg.iterations);
  double lmax = 0.0, ldiff = 0.0;
  for (std::size_t b = 0; b < c.links.size(); ++b)
    for (int k = 0; k < 3; ++k) {
      lmax = std::max(lmax, std::fabs(nd.bridges()[b].lambda[k]));
      ldiff = std::max(ldiff, std::fabs(nd.bridges()[b].lambda[k] - ng.bridges()[b].lambda[k]));
    }
  EXPECT_LE(ldiff, 1e-12 * lmax);
  const double vscale = max_abs(c.P.v), wscale = max_abs(c.P.w);
  double vdiff = 0.0, wdiff = 0.0;
  for (int e = 0; e < 3 * N; ++e) {
    vdiff = std::max(vdiff, std::fabs(D.v[e] - G.v[e]));
    wdiff = std::max(wdiff, std::fabs(D.w[e] - G.w[e]));
  }
  EXPECT_LE(vdiff, 1e-12 * vscale);
  EXPECT_LE(wdiff, 1e-12 * wscale);
  // the ghosts were updated along with their owners
  for (int k = N; k < nall; ++k)
    for (int e = 0; e < 3; ++e) {
      EXPECT_EQ(G.v[3 * k + e], G.v[3 * owner[k - N] + e]);
      EXPECT_EQ(G.w[3 * k + e], G.w[3 * owner[k - N] + e]);
    }
  EXPECT_NEAR(nd.dissipation(), ng.dissipation(), 1e-12 * nd.dissipation());
  std::printf("[ghost copies] %d owned + %d ghosts, %d periodic bridges: %d iterations; impulses differ "
              "by %.2e, "
              "velocities by %.2e (relative)\n",
              N, nall - N, wrapped, rg.iterations, ldiff / lmax, vdiff / vscale);
}

// Two ranks in lock-step on two threads: each owns the particles of one half of the strip
// (x below 4.5 on rank 0), holds the bridges whose first particle it owns, and has ghost
// copies of the other rank's particles it needs (including periodic images). The
// exchange passes rows through shared buffers between barriers, as MPI would.
struct LockStep {
  std::mutex mu;
  std::condition_variable cv;
  int arrived = 0;
  long generation = 0;
  std::vector<double> box[2];
  double value[2] = {0.0, 0.0};
  void barrier()
  {
    std::unique_lock<std::mutex> lock(mu);
    const long g = generation;
    if (++arrived == 2) {
      arrived = 0;
      ++generation;
      cv.notify_all();
    } else {
      cv.wait(lock, [&] { return generation != g; });
    }
  }
};

struct Rank {
  std::vector<int> owned;         // global ids, local index = position
  std::vector<int> ghosts;        // global ids of ghosts, local index = nowned + position
  std::vector<Vec3> ghost_shift;  // image vector of each ghost
  std::map<int, int> local_of;    // owned global id -> local index
  std::vector<int> links;         // indices of the bridges held here
  Particles P;                    // local arrays: owned, then ghosts
  std::vector<Vec3> lambda;       // results per held bridge
  BridgeNetwork::Result result;
  double dissipation = 0.0;
};

class ThreadExchange : public BridgeExchange {
 public:
  ThreadExchange(LockStep &ls, int me, const Rank *ranks) : ls_(ls), me_(me), ranks_(ranks) {}
  void reverse_add(std::vector<double> &data, int width) override
  {
    const Rank &mine = ranks_[me_], &other = ranks_[1 - me_];
    const int no = static_cast<int>(mine.owned.size());
    ls_.box[me_].assign(data.begin() + no * width, data.begin() + (no + mine.ghosts.size()) * width);
    ls_.barrier();
    const std::vector<double> &in = ls_.box[1 - me_];
    for (std::size_t g = 0; g < other.ghosts.size(); ++g) {
      const int p = mine.local_of.at(other.ghosts[g]);
      for (int c = 0; c < width; ++c) data[p * width + c] += in[g * width + c];
    }
    ls_.barrier();
  }
  void forward(std::vector<double> &data, int width) override
  {
    const Rank &mine = ranks_[me_], &other = ranks_[1 - me_];
    const int no = static_cast<int>(mine.owned.size());
    std::vector<double> &out = ls_.box[me_];
    out.clear();
    for (int gid : other.ghosts) {
      const int p = mine.local_of.at(gid);
      out.insert(out.end(), data.begin() + p * width, data.begin() + (p + 1) * width);
    }
    ls_.barrier();
    const std::vector<double> &in = ls_.box[1 - me_];
    std::copy(in.begin(), in.end(), data.begin() + no * width);
    ls_.barrier();
  }
  double sum(double local) override
  {
    ls_.value[me_] = local;
    ls_.barrier();
    const double s = ls_.value[0] + ls_.value[1];  // the same order on both ranks
    ls_.barrier();
    return s;
  }
  double max(double local) override
  {
    ls_.value[me_] = local;
    ls_.barrier();
    const double m = std::max(ls_.value[0], ls_.value[1]);
    ls_.barrier();
    return m;
  }

 private:
  LockStep &ls_;
  int me_;
  const Rank *ranks_;
};

TEST(BridgeNetwork, TwoRanksInLockStepAgreeWithSerial)
{
  Cluster c = make_periodic_strip(47u);
  const int N = c.P.n();
  const double dt = 1.0, tol = 1e-13;
  Particles S = c.P;
  BridgeNetwork ns(2);
  build(ns, S, c.links);
  SerialExchange serial;
  const BridgeNetwork::Result rs =
      ns.solve(N, N, S.im.data(), S.iI.data(), S.v.data(), S.w.data(), dt, tol, 1000, serial);

  Rank ranks[2];
  auto rank_of = [&](int p) { return c.P.x[3 * p] < 4.5 ? 0 : 1; };
  for (int p = 0; p < N; ++p) {
    Rank &R = ranks[rank_of(p)];
    R.local_of[p] = static_cast<int>(R.owned.size());
    R.owned.push_back(p);
  }
  // local index of global particle p seen with image shift s on rank R (a ghost is
  // created for a particle owned elsewhere, or for a periodic image of one's own)
  auto local = [&](Rank &R, int p, const Vec3 &s, bool owned_here) {
    if (owned_here && s[0] == 0.0) return R.local_of.at(p);
    for (std::size_t g = 0; g < R.ghosts.size(); ++g)
      if (R.ghosts[g] == p && R.ghost_shift[g][0] == s[0]) return static_cast<int>(R.owned.size() + g);
    R.ghosts.push_back(p);
    R.ghost_shift.push_back(s);
    return static_cast<int>(R.owned.size() + R.ghosts.size() - 1);
  };
  // even bridges are held by the rank of i, odd ones by the rank of j; the image shift goes
  // to whichever particle is reached through a ghost
  std::vector<Link> local_links[2];
  for (std::size_t b = 0; b < c.links.size(); ++b) {
    const Link &l = c.links[b];
    const int r = b % 2 == 0 ? rank_of(l.i) : rank_of(l.j);
    Rank &R = ranks[r];
    Link m = l;
    if (r == rank_of(l.i)) {
      m.i = R.local_of.at(l.i);
      m.j = local(R, l.j, l.shift, rank_of(l.j) == r);
    } else {
      m.i = local(R, l.i, {-l.shift[0], -l.shift[1], -l.shift[2]}, false);
      m.j = R.local_of.at(l.j);
    }
    m.shift = {0.0, 0.0, 0.0};
    R.links.push_back(static_cast<int>(b));
    local_links[r].push_back(m);
  }
  for (int r = 0; r < 2; ++r) {
    Rank &R = ranks[r];
    R.P.dim = 2;
    auto copy = [&](int gid, const Vec3 &s) {
      R.P.add({c.P.x[3 * gid] + s[0], c.P.x[3 * gid + 1] + s[1], c.P.x[3 * gid + 2] + s[2]}, c.P.R[gid],
              c.P.m[gid], c.P.I[gid]);
      const int k = R.P.n() - 1;
      for (int e = 0; e < 3; ++e) {
        R.P.v[3 * k + e] = c.P.v[3 * gid + e];
        R.P.w[3 * k + e] = c.P.w[3 * gid + e];
      }
    };
    for (int gid : R.owned) copy(gid, {0.0, 0.0, 0.0});
    for (std::size_t g = 0; g < R.ghosts.size(); ++g) copy(R.ghosts[g], R.ghost_shift[g]);
  }
  ASSERT_FALSE(ranks[0].links.empty());
  ASSERT_FALSE(ranks[1].links.empty());
  ASSERT_FALSE(ranks[0].ghosts.empty());
  ASSERT_FALSE(ranks[1].ghosts.empty());

  LockStep ls;
  auto run = [&](int r) {
    Rank &R = ranks[r];
    ThreadExchange ex(ls, r, ranks);
    BridgeNetwork net(2);
    build(net, R.P, local_links[r]);
    R.result = net.solve(static_cast<int>(R.owned.size()), R.P.n(), R.P.im.data(), R.P.iI.data(),
                         R.P.v.data(), R.P.w.data(), dt, tol, 1000, ex);
    for (const Bridge &br : net.bridges())
      R.lambda.push_back({br.lambda[0], br.lambda[1], br.lambda[2]});
    R.dissipation = net.dissipation();
  };
  std::thread t0(run, 0), t1(run, 1);
  t0.join();
  t1.join();

  EXPECT_TRUE(rs.converged);
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(ranks[r].result.iterations, rs.iterations);
    EXPECT_EQ(ranks[r].result.residual, ranks[0].result.residual);  // identical global sums
  }
  double lmax = 0.0, ldiff = 0.0, vdiff = 0.0, wdiff = 0.0;
  for (int r = 0; r < 2; ++r) {
    const Rank &R = ranks[r];
    for (std::size_t b = 0; b < R.links.size(); ++b)
      for (int k = 0; k < 3; ++k) {
        const double s = ns.bridges()[R.links[b]].lambda[k];
        lmax = std::max(lmax, std::fabs(s));
        ldiff = std::max(ldiff, std::fabs(s - R.lambda[b][k]));
      }
    auto compare = [&](int local_index, int gid) {
      for (int e = 0; e < 3; ++e) {
        vdiff = std::max(vdiff, std::fabs(R.P.v[3 * local_index + e] - S.v[3 * gid + e]));
        wdiff = std::max(wdiff, std::fabs(R.P.w[3 * local_index + e] - S.w[3 * gid + e]));
      }
    };
    for (std::size_t k = 0; k < R.owned.size(); ++k) compare(static_cast<int>(k), R.owned[k]);
    for (std::size_t g = 0; g < R.ghosts.size(); ++g)
      compare(static_cast<int>(R.owned.size() + g), R.ghosts[g]);
  }
  EXPECT_LE(ldiff, 1e-12 * lmax);
  EXPECT_LE(vdiff, 1e-12 * max_abs(c.P.v));
  EXPECT_LE(wdiff, 1e-12 * max_abs(c.P.w));
  EXPECT_NEAR(ranks[0].dissipation + ranks[1].dissipation, ns.dissipation(), 1e-12 * ns.dissipation());
  std::printf(
      "[two ranks] %zu + %zu owned, %zu + %zu ghosts, %zu + %zu bridges: %d iterations (serial %d); "
      "impulses differ by %.2e, velocities by %.2e (relative)\n",
      ranks[0].owned.size(), ranks[1].owned.size(), ranks[0].ghosts.size(), ranks[1].ghosts.size(),
      ranks[0].links.size(), ranks[1].links.size(), ranks[0].result.iterations, rs.iterations,
      ldiff / lmax, vdiff / max_abs(c.P.v));
}

// ---------------------------------------------------------------------------------------
// 4. No tangential part anywhere: a central-force network

TEST(BridgeNetwork, CentralOnlyNetwork)
{
  for (int dim : {2, 3}) {
    Cluster c = make_cluster(dim, 555u + dim);
    for (Link &l : c.links) l.ct = 0.0;
    const int N = c.P.n();
    Particles P = c.P;
    const Vec3 p0 = P.momentum(), L0 = P.angular_momentum(false);
    BridgeNetwork net(dim);
    build(net, P, c.links);
    SerialExchange ex;
    const BridgeNetwork::Result res =
        net.solve(N, N, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), 1.0, 1e-10, 1000, ex);
    EXPECT_TRUE(res.converged);
    for (const Bridge &br : net.bridges()) {
      EXPECT_EQ(br.local[1], 0.0);
      EXPECT_EQ(br.local[2], 0.0);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(br.lambda[k], br.local[0] * br.n[k]);
    }
    // no torque at all: spins exactly as they were
    EXPECT_EQ(P.w, c.P.w);
    // central forces conserve momentum and the orbital angular momentum on its own
    const Vec3 p = P.momentum(), L = P.angular_momentum(false);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(p[k], p0[k], 1e-12 * P.momentum_scale());
      EXPECT_NEAR(L[k], L0[k], 1e-12 * P.angular_scale());
    }
    std::printf("[central %dD] %d iterations, residual %.3e\n", dim, res.iterations, res.residual);
  }
  // an isolated central bridge leaves the tangential relative velocity alone
  Particles P;
  P.dim = 3;
  P.add({0.0, 0.0, 0.0}, 0.5, 1.0, 0.1);
  P.add({0.5, 0.6, 0.7}, 0.6, 2.0, 0.2);
  P.v = {0.1, 0.2, -0.3, -0.4, 0.5, 0.6};
  P.w = {0.3, -0.1, 0.2, 0.0, 0.4, -0.5};
  const Link l{0, 1, {0.0, 0.0, 0.0}, 50.0, 0.0};
  const Geometry G = geometry(P, l);
  const Vec3 g0 = relative_velocity(P, l);
  BridgeNetwork net(3);
  build(net, P, {l});
  SerialExchange ex;
  net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), 1.0, 1e-14, 10, ex);
  const Vec3 g = relative_velocity(P, l);
  const double mred = 1.0 / (1.0 + 0.5);
  EXPECT_NEAR(dot(g, G.n), dot(g0, G.n) / (1.0 + 50.0 / mred), 1e-15);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(g[k] - dot(g, G.n) * G.n[k], g0[k] - dot(g0, G.n) * G.n[k], 1e-15);
}

// ---------------------------------------------------------------------------------------
// 5. Contacts: overlapping bridged pairs are not left approaching

// An overlapping pair approaching with g0: the bridge alone would leave g0/(1 + dt c/m_red);
// as a contact it stops, exactly as an e = 0 collision: g_n = 0, lambda_n = m_red g0.
// Apart, a contact acts as a plain bridge (bit for bit).
TEST(BridgeNetwork, ContactPairStopsLikeAnInelasticCollision)
{
  for (const double g0 : {1.0, -1.0}) {
    Particles P;
    P.dim = 2;
    P.add({0.0, 0.0, 0.0}, 0.5, 1.0, 0.125);
    P.add({0.9, 0.0, 0.0}, 0.5, 2.0, 0.25);
    P.v = {g0, 0.3, 0.0, 0.0, 0.0, 0.0};
    Particles Q = P;
    const Link l{0, 1, {0.0, 0.0, 0.0}, 40.0, 20.0};
    const std::vector<bool> contact{true};
    SerialExchange ex;
    BridgeNetwork net(2), plain(2);
    build(net, P, {l}, nullptr, &contact);
    build(plain, Q, {l});
    const BridgeNetwork::Result res =
        net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), 1.0, 1e-14, 20, ex);
    plain.solve(2, 2, Q.im.data(), Q.iI.data(), Q.v.data(), Q.w.data(), 1.0, 1e-14, 20, ex);
    const double mred = 2.0 / 3.0;
    if (g0 > 0.0) {
      EXPECT_EQ(res.held, 1);
      EXPECT_NEAR(relative_velocity(P, l)[0], 0.0, 1e-14);
      EXPECT_NEAR(net.bridges()[0].local[0], mred * g0, 1e-14);
      EXPECT_NEAR(relative_velocity(Q, l)[0], g0 / (1.0 + 40.0 / mred), 1e-14);
      // the tangential bridge acts as without the contact (2D: spin and v_y, decoupled)
      EXPECT_NEAR(net.bridges()[0].local[1], plain.bridges()[0].local[1], 1e-14);
    } else {
      EXPECT_EQ(res.held, 0);
      EXPECT_EQ(P.v, Q.v);
      EXPECT_EQ(P.w, Q.w);
    }
    EXPECT_NEAR(P.momentum()[0], g0, 1e-15);
    std::printf("[contact pair] g0 %+g: end g_n %.2e (plain bridge %.4f), lambda_n %.6f, %d iterations\n", g0,
                relative_velocity(P, l)[0], relative_velocity(Q, l)[0], net.bridges()[0].local[0],
                res.iterations);
  }
}

// A contact alone (no bridge): dry D overlaps wet W1, bridged to W2 at a gap. W2 pushed
// towards W1 pushes W1 into D through the bridge; the contact then makes D and W1 end with
// the same normal velocity, with a pushing impulse. W2 moving away: D is left exactly as it
// was (the contact never acts).
TEST(BridgeNetwork, ContactWithoutBridgeActsOnlyWhenPushed)
{
  for (const double u : {-1.0, 1.0}) {
    Particles P;
    P.dim = 2;
    P.add({-0.95, 0.0, 0.0}, 0.5, 1.0, 0.125);    // D
    P.add({0.0, 0.0, 0.0}, 0.5, 1.0, 0.125);      // W1
    P.add({1.05, 0.0, 0.0}, 0.5, 1.0, 0.125);     // W2
    P.v = {0.0, 0.2, 0.0, 0.0, 0.0, 0.0, u, 0.0, 0.0};
    const std::vector<Link> links{{0, 1, {0.0, 0.0, 0.0}, 0.0, 0.0}, {1, 2, {0.0, 0.0, 0.0}, 40.0, 10.0}};
    const std::vector<bool> contact{true, false};
    const Particles before = P;
    BridgeNetwork net(2);
    build(net, P, links, nullptr, &contact);
    SerialExchange ex;
    const BridgeNetwork::Result res =
        net.solve(3, 3, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), 1.0, 1e-14, 50, ex);
    EXPECT_NEAR(P.momentum()[0], u, 1e-15);
    EXPECT_NEAR(P.momentum()[1], 0.2, 1e-15);
    if (u < 0.0) {
      EXPECT_EQ(res.held, 1);
      EXPECT_NEAR(P.v[0], P.v[3], 1e-14);
      EXPECT_LT(P.v[0], -0.1);
      EXPECT_GT(net.bridges()[0].local[0], 0.1);
      EXPECT_EQ(P.v[1], 0.2);    // frictionless: the tangential motion of D is untouched
    } else {
      EXPECT_EQ(res.held, 0);
      EXPECT_EQ(net.bridges()[0].local[0], 0.0);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(P.v[k], before.v[k]);
    }
    std::printf("[contact alone] W2 at %+g: v_D %.6f, v_W1 %.6f, v_W2 %.6f, contact impulse %.6f, %d iterations\n", u,
                P.v[0], P.v[3], P.v[6], net.bridges()[0].local[0], res.iterations);
  }
}

// The same with nothing else in the network: a wet particle pushed onto a dry one, no
// bridge moving. The contact alone is the only constraint and must still stop the pair
// (an inelastic collision of the two: common normal velocity, momentum conserved).
TEST(BridgeNetwork, ContactAloneStopsAPairWithoutBridges)
{
  Particles P;
  P.dim = 3;
  P.add({0.0, 0.0, 0.0}, 0.5, 1.0, 0.1);
  P.add({0.95, 0.0, 0.0}, 0.5, 3.0, 0.3);
  P.v = {0.4, 0.1, 0.0, -0.2, 0.0, 0.0};
  const std::vector<Link> links{{0, 1, {0.0, 0.0, 0.0}, 0.0, 0.0}};
  const std::vector<bool> contact{true};
  BridgeNetwork net(3);
  build(net, P, links, nullptr, &contact);
  SerialExchange ex;
  const BridgeNetwork::Result res =
      net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), 1.0, 1e-14, 50, ex);
  EXPECT_EQ(res.held, 1);
  const double common = (1.0 * 0.4 + 3.0 * -0.2) / 4.0;    // perfectly inelastic along x
  EXPECT_NEAR(P.v[0], common, 1e-14);
  EXPECT_NEAR(P.v[3], common, 1e-14);
  EXPECT_EQ(P.v[1], 0.1);    // frictionless
  EXPECT_NEAR(net.bridges()[0].local[0], 3.0 * (common + 0.2), 1e-14);
  // the energy removed is the collision's loss, reported as dissipation
  const double loss = 0.5 * (1.0 * 0.4 * 0.4 + 3.0 * 0.2 * 0.2) - 0.5 * 4.0 * common * common;
  EXPECT_NEAR(net.dissipation(), loss, 1e-14);
}

// A random cluster with its overlapping pairs as contacts: the answer satisfies the
// complementarity conditions of the header (no contact approaches beyond the tolerance, no
// contact impulse pulls, the two are complementary, the other bridges keep lambda = dt C g),
// conserves momentum and angular momentum to round-off and does not create energy; 1 and
// 2 "ranks" agree.
// speculative: every link is a contact, one a gap apart with the approach speed gap/dt that
// closes it in the next drift (header, "Speculative contacts"); then no pair may overlap
// after the drift x + dt v that did not overlap before, nor overlap deeper.
void contact_cluster_checks(int dim, int maxit = 1000, bool speculative = false)
{
  Cluster c = make_cluster(dim, 4321u + dim);
  const int N = c.P.n();
  const double dt = 1.0, tol = 1e-10;
  // push the particles together towards the cluster's centre, so that contacts approach
  Vec3 centre{0.0, 0.0, 0.0};
  for (int p = 0; p < N; ++p)
    for (int k = 0; k < 3; ++k) centre[k] += c.P.x[3 * p + k] / N;
  for (int p = 0; p < N; ++p)
    for (int k = 0; k < dim; ++k) c.P.v[3 * p + k] += 0.5 * (centre[k] - c.P.x[3 * p + k]);
  std::vector<bool> contact(c.links.size());
  std::vector<double> approach(c.links.size(), 0.0), gap(c.links.size());
  int ncontact = 0;
  for (std::size_t b = 0; b < c.links.size(); ++b) {
    const Link &l = c.links[b];
    Vec3 d;
    for (int k = 0; k < 3; ++k) d[k] = c.P.x[3 * l.j + k] - c.P.x[3 * l.i + k];
    gap[b] = norm(d) - c.P.R[l.i] - c.P.R[l.j];
    contact[b] = speculative || gap[b] < 0.0;
    if (speculative) approach[b] = std::max(gap[b], 0.0) / dt;
    ncontact += contact[b];
  }
  ASSERT_GT(ncontact, 10);
  // every fourth contact is a contact alone (no bridge: a wet particle on a dry one)
  int alone = 0;
  for (std::size_t b = 0; b < c.links.size(); ++b)
    if (contact[b] && b % 4 == 0) {
      c.links[b].cn = c.links[b].ct = 0.0;
      ++alone;
    }

  SerialExchange ex;
  Particles Q = c.P;
  BridgeNetwork plain(dim);
  std::vector<Link> bridged;    // without the contacts alone
  for (std::size_t b = 0; b < c.links.size(); ++b)
    if (c.links[b].cn > 0.0) bridged.push_back(c.links[b]);
  build(plain, Q, bridged);
  plain.solve(N, N, Q.im.data(), Q.iI.data(), Q.v.data(), Q.w.data(), dt, tol, 1000, ex);
  int approaching = 0;
  for (std::size_t b = 0; b < c.links.size(); ++b)
    if (contact[b] && dot(relative_velocity(Q, c.links[b]), geometry(Q, c.links[b]).n) > approach[b] + 1e-6)
      ++approaching;
  ASSERT_GT(approaching, 3);    // without contacts the solve leaves some approaching

  Particles P = c.P;
  const Vec3 p0 = P.momentum(), L0 = P.angular_momentum();
  const double ke0 = P.kinetic();
  double gscale = 0.0;
  for (const Link &l : c.links) gscale = std::max(gscale, norm(relative_velocity(P, l)));
  BridgeNetwork net(dim);
  build(net, P, c.links, nullptr, &contact, &approach);
  const BridgeNetwork::Result res =
      net.solve(N, N, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, tol, maxit, ex);
  EXPECT_TRUE(res.converged) << "residual " << res.residual << " exhausted " << res.exhausted;
  EXPECT_TRUE(res.settled);
  EXPECT_GE(res.held, approaching / 2);

  const Vec3 p = P.momentum(), L = P.angular_momentum();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(p[k], p0[k], 1e-12 * P.momentum_scale());
    EXPECT_NEAR(L[k], L0[k], 1e-12 * P.angular_scale());
  }
  EXPECT_LT(P.kinetic(), ke0);
  EXPECT_NEAR(P.kinetic() - ke0, -net.dissipation(), 1e-12 * ke0);

  int held = 0;
  double worst_gn = -1e300, worst_mu = 1e300, worst_product = 0.0, worst_res = 0.0;
  for (std::size_t b = 0; b < c.links.size(); ++b) {
    const Link &l = c.links[b];
    const Bridge &br = net.bridges()[b];
    const double gn = dot(relative_velocity(P, l), geometry(P, l).n);
    const double viscous = dt * l.cn * gn;
    if (contact[b]) {
      held += br.held;
      if (l.cn == 0.0 && !br.held) {
        EXPECT_EQ(br.local[0], 0.0);    // a free contact alone: nothing
      }
      if (l.cn == 0.0) {
        EXPECT_EQ(br.local[1], 0.0);
      }
      // a held contact's viscous part is that of its approach speed
      const double mu = br.local[0] - (br.held ? dt * l.cn * approach[b] : viscous);
      worst_gn = std::max(worst_gn, gn - approach[b]);
      if (br.held) worst_mu = std::min(worst_mu, mu);
      worst_product = std::max(worst_product, std::fabs(mu * (gn - approach[b])));
      if (br.held) {
        EXPECT_NEAR(gn, approach[b], 1e-8 * gscale);
      }
    } else {
      worst_res = std::max(worst_res, std::fabs(br.local[0] - viscous));
    }
  }
  EXPECT_EQ(held, res.held);
  EXPECT_LE(worst_gn, 1e-8 * gscale);          // nothing approaches beyond the tolerance
  EXPECT_GE(worst_mu, 0.0);                    // no held contact pulls
  EXPECT_LE(worst_product, 1e-8 * gscale * gscale * 40.0);
  EXPECT_LE(worst_res, 1e-7 * gscale * 80.0);  // lambda_n = dt c_n g_n elsewhere
  // the drift the velocities are meant for: no contact ends closer than it started or than
  // touching, beyond the tolerance
  double worst_overlap = 0.0;
  for (std::size_t b = 0; b < c.links.size(); ++b) {
    if (!contact[b]) continue;
    const Link &l = c.links[b];
    Vec3 d;
    for (int k = 0; k < 3; ++k)
      d[k] = c.P.x[3 * l.j + k] + dt * P.v[3 * l.j + k] - c.P.x[3 * l.i + k] - dt * P.v[3 * l.i + k];
    if (dim == 2) d[2] = 0.0;
    const double after = norm(d) - c.P.R[l.i] - c.P.R[l.j];
    if (speculative) worst_overlap = std::max(worst_overlap, std::min(gap[b], 0.0) - after);
  }
  EXPECT_LE(worst_overlap, 1e-8 * gscale * dt);
  std::printf("[contact cluster %dD, maxit %d%s] %d contacts (%d without bridge), %d approaching "
              "beyond their speed without them, %d held; %d iterations; worst g_n - a %.2e, least mu %.3e, "
              "|mu (g_n - a)| %.2e, worst overlap after the drift %.2e\n",
              dim, maxit, speculative ? ", speculative" : "", ncontact, alone, approaching, res.held,
              res.iterations, worst_gn, worst_mu, worst_product, worst_overlap);
}

TEST(BridgeNetwork, ContactCluster2D)
{
  contact_cluster_checks(2);
}

TEST(BridgeNetwork, ContactCluster3D)
{
  contact_cluster_checks(3);
}

// The same with an iteration budget below what the nonlinear CG needs (76 and 115 above)
// but enough for one linear CG pass: the active-set passes that follow from its answer
// must reach the same conditions.
TEST(BridgeNetwork, ContactClusterFinishedByActiveSet)
{
  contact_cluster_checks(2, 40);
  contact_cluster_checks(3, 100);
}

// Speculative contacts: every pair of the cluster a contact, those a gap apart allowed to
// close it in the next drift but not to overlap
TEST(BridgeNetwork, SpeculativeContactCluster2D)
{
  contact_cluster_checks(2, 1000, true);
}

TEST(BridgeNetwork, SpeculativeContactCluster3D)
{
  contact_cluster_checks(3, 1000, true);
}

// (the nonlinear CG needs 128 and 130 iterations above)
TEST(BridgeNetwork, SpeculativeContactClusterFinishedByActiveSet)
{
  contact_cluster_checks(2, 80, true);
  contact_cluster_checks(3, 100, true);
}

// A bridged pair a gap h apart, approaching with g0 (dt = 1): as a speculative contact
// (approach h/dt) it ends at g_n = h/dt exactly when the bridge alone would leave it closing
// faster, so the drift brings it to touching, no further; when the bridge alone already
// slows it below h/dt the contact never acts (bit for bit the plain bridge). The same for a
// contact alone (no bridge), which otherwise leaves the pair exactly as it was.
TEST(BridgeNetwork, SpeculativeContactClosesTheGapWithoutOverlap)
{
  const double h = 0.05, dt = 1.0;
  for (const bool bridged : {true, false})
    for (const double g0 : {10.0, 0.5 * h}) {
      Particles P;
      P.dim = 2;
      P.add({0.0, 0.0, 0.0}, 0.5, 1.0, 0.125);
      P.add({1.0 + h, 0.0, 0.0}, 0.5, 2.0, 0.25);
      P.v = {g0, 0.3, 0.0, 0.0, 0.0, 0.0};
      P.w = {0.0, 0.0, 0.2, 0.0, 0.0, -0.1};
      Particles Q = P;
      const Link l{0, 1, {0.0, 0.0, 0.0}, bridged ? 40.0 : 0.0, bridged ? 20.0 : 0.0};
      const std::vector<bool> contact{true};
      const std::vector<double> approach{h / dt};
      SerialExchange ex;
      BridgeNetwork net(2), plain(2);
      build(net, P, {l}, nullptr, &contact, &approach);
      const BridgeNetwork::Result res =
          net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, 1e-14, 20, ex);
      if (bridged) {
        build(plain, Q, {l});
        plain.solve(2, 2, Q.im.data(), Q.iI.data(), Q.v.data(), Q.w.data(), dt, 1e-14, 20, ex);
      }
      const double gap_after = (P.x[3] + dt * P.v[3]) - (P.x[0] + dt * P.v[0]) - 1.0;
      const bool closes = bridged ? relative_velocity(Q, l)[0] > h / dt : g0 > h / dt;
      EXPECT_EQ(res.held, closes ? 1 : 0);
      if (closes) {
        EXPECT_NEAR(relative_velocity(P, l)[0], h / dt, 1e-14);
        EXPECT_NEAR(gap_after, 0.0, 1e-14);
        // the impulse that does it: the reduced mass times the change of approach speed
        EXPECT_NEAR(net.bridges()[0].local[0], 2.0 / 3.0 * (g0 - h / dt), 1e-14);
      } else {
        EXPECT_GT(gap_after, 0.0);
        if (bridged) {
          // (the nonlinear CG's arithmetic, not the linear CG's: equal to round-off)
          for (int k = 0; k < 6; ++k) {
            EXPECT_NEAR(P.v[k], Q.v[k], 1e-15);
            EXPECT_NEAR(P.w[k], Q.w[k], 1e-15);
          }
        } else {
          EXPECT_EQ(net.bridges()[0].local[0], 0.0);
          EXPECT_EQ(P.v[0], g0);
        }
      }
      EXPECT_NEAR(P.momentum()[0], g0, 1e-15);
      EXPECT_NEAR(P.momentum()[1], 0.3, 1e-15);
      std::printf("[speculative pair] %s, g0 %g: end g_n %.6f (h/dt %.3f), gap after the drift %+.2e, %d held\n",
                  bridged ? "bridged" : "contact alone", g0, relative_velocity(P, l)[0], h / dt,
                  gap_after, res.held);
    }
}

// A bad approach speed is refused
TEST(BridgeNetwork, SpeculativeApproachMustBeFiniteAndNonNegative)
{
  BridgeNetwork net(2);
  const double xi[3] = {0.0, 0.0, 0.0}, xj[3] = {1.1, 0.0, 0.0};
  EXPECT_THROW(net.add(0, 1, xi, xj, 0.5, 0.5, 1.0, 1.0, nullptr, true, -1.0), std::invalid_argument);
  EXPECT_THROW(net.add(0, 1, xi, xj, 0.5, 0.5, 1.0, 1.0, nullptr, true, HUGE_VAL), std::invalid_argument);
  EXPECT_THROW(net.add(0, 1, xi, xj, 0.5, 0.5, 1.0, 1.0, nullptr, false, 0.1), std::invalid_argument);
  EXPECT_NO_THROW(net.add(0, 1, xi, xj, 0.5, 0.5, 1.0, 1.0, nullptr, true, 0.1));
}

// ---------------------------------------------------------------------------------------
// Laws

// ---------------------------------------------------------------------------------------
// Centripetal correction (BridgeNetwork::set_centripetal)

// A bridged pair turning rigidly about its centre (orbit and spins at omega), moved in
// straight lines by dt after each solve as fix nve/sphere moves it. In continuous time the
// centrifugal acceleration omega^2 r/2 of each particle against the normal damping (relative
// normal velocity relaxing with tau) separates the pair at omega^2 r tau, i.e.
// 2 pi omega tau r per revolution to leading order in omega tau. With the geometry frozen
// over the step the drift adds r (omega dt)^2 / 2 per step, pi omega dt r per revolution,
// which the normal resistance cannot undo; the correction makes the bridge resist the
// separation change of the drift itself. Returns the stretch of one revolution over its
// leading-order exact value.
double rotating_pair_stretch(double omega_tau, double dt_over_tau, bool centripetal)
{
  const double tau = 1.0, R = 0.5, m = 1.0, I = 0.5 * m * R * R;
  const double omega = omega_tau / tau, dt = dt_over_tau * tau;
  Particles P;
  P.add({-0.5, 0.0, 0.0}, R, m, I);
  P.add({0.5, 0.0, 0.0}, R, m, I);
  P.v = {0.0, -0.5 * omega, 0.0, 0.0, 0.5 * omega, 0.0};
  P.w = {0.0, 0.0, omega, 0.0, 0.0, omega};
  const Vec3 p0 = P.momentum(), L0 = P.angular_momentum();
  const wetagg::BridgeCoefficients c = wetagg::constant_bridge_law(m, m, tau);
  BridgeNetwork net(2);
  net.set_centripetal(centripetal);
  SerialExchange ex;
  const long steps = std::lround(2.0 * M_PI / (omega * dt));
  for (long k = 0; k < steps; ++k) {
    for (int d = 0; d < 6; ++d) P.x[d] += P.v[d] * dt;
    net.clear();
    net.add(0, 1, &P.x[0], &P.x[3], R, R, c.cn, c.ct);
    const BridgeNetwork::Result res =
        net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, 1e-10, 50, ex);
    EXPECT_TRUE(res.converged) << "step " << k;
    if (!res.converged) return 0.0;
  }
  const Vec3 p = P.momentum(), L = P.angular_momentum();
  for (int e = 0; e < 3; ++e) {
    EXPECT_NEAR(p[e], p0[e], 1e-15);
    EXPECT_NEAR(L[e], L0[e], 1e-12 * std::fabs(L0[2]));
  }
  const double stretch = std::hypot(P.x[3] - P.x[0], P.x[4] - P.x[1]) - 1.0;
  const double exact = 2.0 * M_PI * omega_tau * 1.0;
  std::printf("[rotating pair] omega tau %g, dt/tau %g, centripetal %s: %ld steps, stretch per "
              "revolution %.4e = %.3f x 2 pi omega tau r\n",
              omega_tau, dt_over_tau, centripetal ? "yes" : "no", steps, stretch, stretch / exact);
  return stretch / exact;
}

TEST(BridgeNetwork, CentripetalKeepsARotatingPairTogether)
{
  // the Table 2 regime: St_def 0.018 (tau = 0.001), dt about 0.036, local rotation about 0.5;
  // uncorrected, the drift's pi omega dt r per revolution comes on top: 1 + dt/(2 tau) x
  EXPECT_NEAR(rotating_pair_stretch(5e-4, 36.0, false) / 19.0, 1.0, 0.1);
  EXPECT_NEAR(rotating_pair_stretch(5e-4, 1.0, false) / 1.5, 1.0, 0.01);
  EXPECT_NEAR(rotating_pair_stretch(5e-4, 36.0, true), 1.0, 0.1);
  EXPECT_NEAR(rotating_pair_stretch(5e-4, 1.0, true), 1.0, 0.01);
}

// On the random clusters: momenta to round-off, dissipation() still exactly minus the
// change of kinetic energy, and the corrected backward-Euler equation
// lambda_n = c_n dt (g_n - s) (tangential components unchanged) to the tolerance.
void centripetal_cluster_checks(int dim)
{
  const double dt = 1.0, tol = 1e-10;
  Cluster c = make_cluster(dim, 4321u + dim);
  const int N = c.P.n();
  SerialExchange ex;
  Particles P = c.P;
  const Vec3 p0 = P.momentum(), L0 = P.angular_momentum();
  const double ke0 = P.kinetic();
  // s per link from the velocities before the solve, computed here independently
  std::vector<double> s(c.links.size());
  for (std::size_t b = 0; b < c.links.size(); ++b) {
    const Link &l = c.links[b];
    const Geometry G = geometry(P, l);
    Vec3 dv;
    for (int k = 0; k < 3; ++k) dv[k] = P.v[3 * l.i + k] - P.v[3 * l.j + k];
    if (dim == 2) dv[2] = 0.0;
    const double gn = dot(dv, G.n), vt2 = dot(dv, dv) - gn * gn, r = G.ai + G.aj;
    s[b] = (std::sqrt(r * r + vt2 * dt * dt) - r) / dt;
  }
  BridgeNetwork net(dim);
  net.set_centripetal(true);
  build(net, P, c.links);
  const BridgeNetwork::Result res =
      net.solve(N, N, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, tol, 1000, ex);
  EXPECT_TRUE(res.converged);
  const Vec3 p = P.momentum(), L = P.angular_momentum();
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::fabs(p[k] - p0[k]), 1e-12 * P.momentum_scale());
    EXPECT_LE(std::fabs(L[k] - L0[k]), 1e-12 * P.angular_scale());
  }
  EXPECT_NEAR(P.kinetic() - ke0, -net.dissipation(), 1e-12 * ke0);
  double worst = 0.0, scale = 0.0;
  for (std::size_t b = 0; b < c.links.size(); ++b) {
    const Bridge &br = net.bridges()[b];
    const double gn = dot(relative_velocity(P, c.links[b]), geometry(P, c.links[b]).n);
    worst = std::max(worst, std::fabs(br.local[0] / (c.links[b].cn * dt) - (gn - s[b])));
    scale = std::max(scale, s[b]);
  }
  EXPECT_GT(scale, 0.0);
  EXPECT_LE(worst, 1e-8 * scale);
  std::printf("[centripetal cluster %dD] %d iterations, largest s %.3e, worst miss of "
              "lambda_n/(c dt) = g_n - s: %.2e\n", dim, res.iterations, scale, worst);
}

// A contact with the correction: two touching discs turning about their centre (orbital
// relative velocity g_t = omega r) and pushed together at g0. Held at g_n = 0 the drift
// opens the pair by about r (omega dt)^2 / 2; held at g_n = s it closes the pair only by
// what the drift's tangential part opens, and the pair stays touching to O(s^2 dt^2 / r).
TEST(BridgeNetwork, CentripetalContactKeepsATurningPairTouching)
{
  const double dt = 1.0, omega = 0.05, g0 = 0.2;
  double opened[2];
  for (const bool centripetal : {false, true}) {
    Particles P;
    P.dim = 2;
    P.add({-0.5, 0.0, 0.0}, 0.5, 1.0, 0.125);
    P.add({0.5, 0.0, 0.0}, 0.5, 1.0, 0.125);
    P.v = {0.5 * g0, -0.5 * omega, 0.0, -0.5 * g0, 0.5 * omega, 0.0};
    const std::vector<Link> links{{0, 1, {0.0, 0.0, 0.0}, 0.0, 0.0}};
    const std::vector<bool> contact{true};
    BridgeNetwork net(2);
    net.set_centripetal(centripetal);
    build(net, P, links, nullptr, &contact);
    SerialExchange ex;
    const BridgeNetwork::Result res =
        net.solve(2, 2, P.im.data(), P.iI.data(), P.v.data(), P.w.data(), dt, 1e-14, 20, ex);
    EXPECT_EQ(res.held, 1);
    const double dx = 1.0 + dt * (P.v[3] - P.v[0]), dy = dt * (P.v[4] - P.v[1]);
    opened[centripetal] = std::hypot(dx, dy) - 1.0;
    EXPECT_NEAR(P.momentum()[0], 0.0, 1e-16);
    EXPECT_NEAR(P.v[1], -0.5 * omega, 1e-16);    // frictionless: the orbit is untouched
    std::printf("[turning contact] centripetal %s: gap after the drift %.3e\n", centripetal ? "yes" : "no",
                opened[centripetal]);
  }
  const double rw = omega * dt;
  EXPECT_NEAR(opened[0], std::sqrt(1.0 + rw * rw) - 1.0, 1e-15);    // r (omega dt)^2 / 2 to leading order
  EXPECT_LT(std::fabs(opened[1]), 1e-2 * opened[0]);
}

TEST(BridgeNetwork, CentripetalCluster2D)
{
  centripetal_cluster_checks(2);
}
TEST(BridgeNetwork, CentripetalCluster3D)
{
  centripetal_cluster_checks(3);
}

TEST(BridgeLaws, ConstantLaw)
{
  const wetagg::BridgeCoefficients c = wetagg::constant_bridge_law(1.0, 3.0, 0.5);
  EXPECT_DOUBLE_EQ(c.cn, 0.75 / 0.5);
  EXPECT_DOUBLE_EQ(c.ct, 0.75 / 0.5);
}

TEST(BridgeLaws, LubricationLaw)
{
  const double pi = 3.14159265358979323846;
  const double ri = 1.0, rj = 2.0, rstar = 2.0 / 3.0, mu = 0.1, hmin = 1e-3;
  wetagg::BridgeCoefficients c = wetagg::lubrication_bridge_law(ri, rj, 0.01, mu, hmin);
  EXPECT_DOUBLE_EQ(c.cn, 6.0 * pi * mu * rstar * rstar / 0.01);
  EXPECT_DOUBLE_EQ(c.ct, 6.0 * pi * mu * rstar * (8.0 / 15.0 * std::log(rstar / 0.01) + 0.9588));
  // at contact and in overlap the gap is floored
  for (double gap : {0.0, -0.05, 1e-4}) {
    c = wetagg::lubrication_bridge_law(ri, rj, gap, mu, hmin);
    EXPECT_DOUBLE_EQ(c.cn, 6.0 * pi * mu * rstar * rstar / hmin);
    EXPECT_DOUBLE_EQ(c.ct, 6.0 * pi * mu * rstar * (8.0 / 15.0 * std::log(rstar / hmin) + 0.9588));
  }
  // beyond s = R* exp(0.9588 * 15/8) = 6.04 R* the tangential part is clipped to 0
  const double s0 = rstar * std::exp(0.9588 * 15.0 / 8.0);
  EXPECT_GT(wetagg::lubrication_bridge_law(ri, rj, 0.99 * s0, mu, hmin).ct, 0.0);
  EXPECT_EQ(wetagg::lubrication_bridge_law(ri, rj, 1.01 * s0, mu, hmin).ct, 0.0);
  EXPECT_GT(wetagg::lubrication_bridge_law(ri, rj, 1.01 * s0, mu, hmin).cn, 0.0);
}

TEST(BridgeLaws, RuptureDistance)
{
  EXPECT_DOUBLE_EQ(wetagg::bridge_rupture_distance(8.0, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(wetagg::bridge_rupture_distance(8.0, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(wetagg::bridge_rupture_distance(0.001, 0.2), 1.1 * 0.1);
}

}    // namespace
