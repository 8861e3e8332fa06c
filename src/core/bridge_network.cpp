#include "bridge_network.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace wetagg {

namespace {

constexpr int MAX_PASSES = 20;    // active-set passes after the contact solve

double dot3(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Impulse L on j (xyz) and K = n x L of a bridge for impulse components l in its frame.
// K is formed from the frame (n x t1 = t2, n x t2 = -t1) rather than by a cross product, so
// that a bridge without tangential impulse has exactly no torque.
void impulse_of(const Bridge &b, const double *l, double *L, double *K)
{
  for (int k = 0; k < 3; ++k) {
    L[k] = l[0] * b.n[k] + l[1] * b.t1[k] + l[2] * b.t2[k];
    K[k] = l[1] * b.t2[k] - l[2] * b.t1[k];
  }
}

// Relative velocity of the bridge's contact point in its frame, from velocities vi, vj and
// spins wi, wj. With W = a_i w_i + a_j w_j: g = v_i - v_j + W x n, and (W x n).n = 0,
// (W x n).t1 = W.(n x t1) = W.t2, (W x n).t2 = W.(n x t2) = -W.t1. This is the exact
// transpose of impulse_of (the operator stays symmetric to round-off).
void relative_velocity(const Bridge &b, const double *vi, const double *wi, const double *vj,
                       const double *wj, double *g)
{
  double dv[3], W[3];
  for (int k = 0; k < 3; ++k) {
    dv[k] = vi[k] - vj[k];
    W[k] = b.ai * wi[k] + b.aj * wj[k];
  }
  g[0] = dot3(dv, b.n);
  g[1] = dot3(dv, b.t1) + dot3(W, b.t2);
  g[2] = dot3(dv, b.t2) - dot3(W, b.t1);
}

}    // namespace

BridgeNetwork::BridgeNetwork(int dimension) : dim_(dimension)
{
  if (dimension != 2 && dimension != 3)
    throw std::invalid_argument("BridgeNetwork: dimension must be 2 or 3");
}

void BridgeNetwork::add(int i, int j, const double *xi, const double *xj, double ri, double rj,
                        double cn, double ct, const double *lambda0, bool contact, double approach)
{
  if (i == j) throw std::invalid_argument("BridgeNetwork::add: a bridge needs two particles");
  const bool contact_alone = contact && cn == 0.0 && ct == 0.0;
  if (!(cn > 0.0 || contact_alone) || !(ct >= 0.0))
    throw std::invalid_argument("BridgeNetwork::add: need cn > 0, ct >= 0 (cn = ct = 0: a contact)");
  if (!(approach >= 0.0) || !std::isfinite(approach) || (approach > 0.0 && !contact))
    throw std::invalid_argument("BridgeNetwork::add: a contact's approach speed must be finite and >= 0");
  Bridge b;
  b.i = i;
  b.j = j;
  b.cn = cn;
  b.ct = ct;
  double d[3] = {xj[0] - xi[0], xj[1] - xi[1], dim_ == 2 ? 0.0 : xj[2] - xi[2]};
  b.r = std::sqrt(dot3(d, d));
  if (!(b.r > 0.0) || !(ri + rj > 0.0))
    throw std::invalid_argument("BridgeNetwork::add: coincident particles");
  for (int k = 0; k < 3; ++k) b.n[k] = d[k] / b.r;
  if (b.n[2] == 0.0) {
    // in the xy plane (always in 2D): t1 = z x n, t2 = z, so in 2D t2 is the out-of-plane
    // direction and t1 the in-plane tangent
    b.t1[0] = -b.n[1];
    b.t1[1] = b.n[0];
    b.t1[2] = 0.0;
    b.t2[0] = b.t2[1] = 0.0;
    b.t2[2] = 1.0;
  } else {
    // t1 along the component of the axis least aligned with n, orthogonal to n
    int e = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(b.n[k]) < std::fabs(b.n[e])) e = k;
    double t[3] = {0.0, 0.0, 0.0};
    t[e] = 1.0;
    const double c = b.n[e];
    for (int k = 0; k < 3; ++k) t[k] -= c * b.n[k];
    const double len = std::sqrt(dot3(t, t));
    for (int k = 0; k < 3; ++k) b.t1[k] = t[k] / len;
    b.t2[0] = b.n[1] * b.t1[2] - b.n[2] * b.t1[1];
    b.t2[1] = b.n[2] * b.t1[0] - b.n[0] * b.t1[2];
    b.t2[2] = b.n[0] * b.t1[1] - b.n[1] * b.t1[0];
  }
  // the arms sum to r whatever the gap: this is what balances the torques against the
  // orbital moment of the bridge forces, and so conserves total angular momentum
  b.ai = b.r * ri / (ri + rj);
  b.aj = b.r * rj / (ri + rj);
  b.active[0] = !contact_alone;    // a contact alone acts only while held
  b.active[1] = ct > 0.0;
  b.active[2] = ct > 0.0 && dim_ == 3;
  b.contact = contact;
  b.approach = approach;
  b.held = false;
  b.local[0] = lambda0 ? dot3(lambda0, b.n) : 0.0;
  b.local[1] = lambda0 && b.active[1] ? dot3(lambda0, b.t1) : 0.0;
  b.local[2] = lambda0 && b.active[2] ? dot3(lambda0, b.t2) : 0.0;
  for (int k = 0; k < 3; ++k)
    b.lambda[k] = b.local[0] * b.n[k] + b.local[1] * b.t1[k] + b.local[2] * b.t2[k];
  bridges_.push_back(b);
  solved_ = false;
}

// work_ <- B^T lam on every particle, owned or ghost: (L, a_i K) on i and (-L, a_j K) on j.
// The velocities change by -M^{-1} of it: impulse -L and angular impulse -a_i K on i, +L and
// -a_j K on j. Equal and opposite, with moments that balance (see the header).
void BridgeNetwork::scatter(const std::vector<double> &lam)
{
  for (const int p : rows_) std::fill_n(&work_[6 * static_cast<std::size_t>(p)], 6, 0.0);
  for (std::size_t b = 0; b < bridges_.size(); ++b) {
    const Bridge &br = bridges_[b];
    double L[3], K[3];
    impulse_of(br, &lam[3 * b], L, K);
    double *pi = &work_[6 * static_cast<std::size_t>(br.i)];
    double *pj = &work_[6 * static_cast<std::size_t>(br.j)];
    for (int k = 0; k < 3; ++k) {
      pi[k] += L[k];
      pi[3 + k] += br.ai * K[k];
      pj[k] -= L[k];
      pj[3 + k] += br.aj * K[k];
    }
  }
}

// M^{-1} on the owned rows of work_. In 2D only v_x, v_y and w_z move.
void BridgeNetwork::apply_inverse_mass(int nowned, const double *inv_mass, const double *inv_inertia)
{
  for (const int p : rows_) {
    if (p >= nowned) break;    // rows_ is ascending: the ghosts come last
    double *row = &work_[6 * static_cast<std::size_t>(p)];
    for (int k = 0; k < 3; ++k) {
      row[k] *= inv_mass[p];
      row[3 + k] *= inv_inertia[p];
    }
    if (dim_ == 2) row[2] = row[3] = row[4] = 0.0;
  }
}

// The particles whose rows of work_ an operator application can make nonzero: the ends of
// this process's bridges, the owners of ghost ends (through reverse_add, possibly bridged
// only on another process) and the ghosts of those owners (through forward). Marked by one
// exchange of a marker; work_ is then sized for all nall particles and zero, and the
// operator only ever touches these rows, so its cost no longer grows with the particles
// that have no bridge (the granular phase around an agglomerate).
void BridgeNetwork::find_rows(int nall, BridgeExchange &ex)
{
  work_.assign(6 * static_cast<std::size_t>(nall), 0.0);
  for (const Bridge &br : bridges_) {
    work_[6 * static_cast<std::size_t>(br.i)] = 1.0;
    work_[6 * static_cast<std::size_t>(br.j)] = 1.0;
  }
  ex.reverse_add(work_, 6);
  ex.forward(work_, 6);
  rows_.clear();
  for (int p = 0; p < nall; ++p)
    if (work_[6 * static_cast<std::size_t>(p)] != 0.0) rows_.push_back(p);
  for (const int p : rows_) std::fill_n(&work_[6 * static_cast<std::size_t>(p)], 6, 0.0);
}

void BridgeNetwork::gather(const double *v, int stride, const double *w, std::vector<double> &g) const
{
  g.resize(3 * bridges_.size());
  for (std::size_t b = 0; b < bridges_.size(); ++b) {
    const Bridge &br = bridges_[b];
    const std::size_t i = static_cast<std::size_t>(br.i) * stride,
                      j = static_cast<std::size_t>(br.j) * stride;
    relative_velocity(br, v + i, w + i, v + j, w + j, &g[3 * b]);
    for (int k = 0; k < 3; ++k)
      if (!br.active[k]) g[3 * b + k] = 0.0;
  }
}

// q = (C^{-1}/dt + B M^{-1} B^T) p on the active components
void BridgeNetwork::apply(const std::vector<double> &p, std::vector<double> &q, int nowned,
                          const double *inv_mass, const double *inv_inertia, double dt,
                          BridgeExchange &ex)
{
  apply_network(p, q, nowned, inv_mass, inv_inertia, ex);
  for (std::size_t b = 0; b < bridges_.size(); ++b) {
    const Bridge &br = bridges_[b];
    for (int k = 0; k < 3; ++k)
      if (resists(br, k)) q[3 * b + k] += p[3 * b + k] / (coefficient(br, k) * dt);
  }
}

void BridgeNetwork::precondition(const std::vector<double> &r, std::vector<double> &z) const
{
  z.resize(r.size());
  for (std::size_t b = 0; b < bridges_.size(); ++b) {
    const double *D = &block_[9 * b];
    for (int k = 0; k < 3; ++k)
      z[3 * b + k] = bridges_[b].active[k] ? D[3 * k] * r[3 * b] + D[3 * k + 1] * r[3 * b + 1] +
                                                 D[3 * k + 2] * r[3 * b + 2]
                                           : 0.0;
  }
}

double BridgeNetwork::dot(const std::vector<double> &a, const std::vector<double> &b,
                          BridgeExchange &ex) const
{
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
  return ex.sum(s);
}

// D_b = C_b^{-1}/dt + B_b M^{-1} B_b^T from this bridge's two particles alone (unit impulse
// per frame component, the same masks as apply_inverse_mass), inverted on the active
// components (the inactive ones decouple as identity and are zeroed in precondition()); a
// held contact's normal has no C^{-1}/dt term
void BridgeNetwork::invert_diagonal_blocks(const double *inv_mass, const double *inv_inertia, double dt)
{
  const std::size_t nb = bridges_.size();
  block_.resize(9 * nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const Bridge &br = bridges_[b];
    Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
    for (int c = 0; c < 3; ++c) {
      double e[3] = {0.0, 0.0, 0.0}, L[3], K[3];
      e[c] = 1.0;
      impulse_of(br, e, L, K);
      double vi[3], wi[3], vj[3], wj[3], g[3];
      for (int k = 0; k < 3; ++k) {
        vi[k] = inv_mass[br.i] * L[k];
        wi[k] = inv_inertia[br.i] * br.ai * K[k];
        vj[k] = -inv_mass[br.j] * L[k];
        wj[k] = inv_inertia[br.j] * br.aj * K[k];
      }
      if (dim_ == 2) vi[2] = vj[2] = wi[0] = wi[1] = wj[0] = wj[1] = 0.0;
      relative_velocity(br, vi, wi, vj, wj, g);
      for (int k = 0; k < 3; ++k) D(k, c) = g[k];
    }
    for (int k = 0; k < 3; ++k) {
      if (br.active[k]) {
        if (resists(br, k)) D(k, k) += 1.0 / (coefficient(br, k) * dt);
      } else {
        D.row(k).setZero();
        D.col(k).setZero();
        D(k, k) = 1.0;
      }
    }
    const Eigen::Matrix3d Dinv = D.inverse();
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) block_[9 * b + 3 * k + c] = Dinv(k, c);
  }
}

// CG on (C^{-1}/dt + B M^{-1} B^T) x = B u* from x_ as it is; returns the iterations
int BridgeNetwork::conjugate_gradients(int nowned, const double *inv_mass,
                                       const double *inv_inertia, double dt, double stop, int maxit,
                                       BridgeExchange &ex)
{
  int iterations = 0;
  r_ = gstar_;
  if (dot(x_, x_, ex) > 0.0) {
    apply(x_, q_, nowned, inv_mass, inv_inertia, dt, ex);
    for (std::size_t k = 0; k < r_.size(); ++k) r_[k] -= q_[k];
  }
  double rr = dot(r_, r_, ex);
  if (!(rr > stop) || maxit <= 0) return 0;
  precondition(r_, z_);
  p_ = z_;
  double rz = dot(r_, z_, ex);
  while (iterations < maxit) {
    apply(p_, q_, nowned, inv_mass, inv_inertia, dt, ex);
    const double pq = dot(p_, q_, ex);
    if (!(pq > 0.0)) break;  // p = 0 to round-off: nothing left to gain
    const double alpha = rz / pq;
    for (std::size_t k = 0; k < x_.size(); ++k) {
      x_[k] += alpha * p_[k];
      r_[k] -= alpha * q_[k];
    }
    ++iterations;
    rr = dot(r_, r_, ex);
    if (rr <= stop) break;
    precondition(r_, z_);
    const double rz_new = dot(r_, z_, ex);
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t k = 0; k < p_.size(); ++k) p_[k] = z_[k] + beta * p_[k];
  }
  return iterations;
}

// The contact solve (header: "Contacts"). The impulses minimise the convex, piecewise
// quadratic dual
//
//     f(x) = 1/2 x^T A x - x^T g* + sum_k h_k(x_k),     A = B M^{-1} B^T,
//
// h_k = x^2/(2 c dt) for a component with its own resistance, for a contact's normal only
// on x < 0 (a pushing contact impulse costs nothing: the contact holds), and for a contact
// alone's normal 0 with the bound x >= 0. The minimiser satisfies the complementarity
// conditions; a contact is held where x_n > 0. Preconditioned nonlinear conjugate
// gradients (Polak-Ribiere+) with an exact line search: along a direction p the derivative
// of f is monotone and piecewise linear in the step, so a few safeguarded Newton steps on
// it (one global sum each, no operator application) find its root; a contact alone that
// would cross zero stops the step there and the search restarts from the gradient. Once
// the signs stop changing this is linear CG on the held system. Returns the iterations.

// work_ <- M^{-1} B^T lam, the velocity changes of impulses lam, on owned particles and
// (through forward) their ghosts
void BridgeNetwork::velocity_changes(const std::vector<double> &lam, int nowned, const double *inv_mass,
                                     const double *inv_inertia, BridgeExchange &ex)
{
  scatter(lam);
  ex.reverse_add(work_, 6);
  apply_inverse_mass(nowned, inv_mass, inv_inertia);
  ex.forward(work_, 6);
}

// q = B M^{-1} B^T p on the active components (apply() without the resistance terms)
void BridgeNetwork::apply_network(const std::vector<double> &p, std::vector<double> &q, int nowned,
                                  const double *inv_mass, const double *inv_inertia, BridgeExchange &ex)
{
  velocity_changes(p, nowned, inv_mass, inv_inertia, ex);
  gather(work_.data(), 6, work_.data() + 3, q);
}

int BridgeNetwork::contact_gradients(int nowned, const double *inv_mass,
                                     const double *inv_inertia, double dt, double stop, int maxit,
                                     BridgeExchange &ex)
{
  const std::size_t n = x_.size(), nb = bridges_.size();
  // a contact alone's normal impulse is bounded below by 0
  auto bounded = [&](std::size_t b) { return bridges_[b].contact && bridges_[b].cn == 0.0; };
  for (std::size_t b = 0; b < nb; ++b)
    if (bounded(b) && x_[3 * b] < 0.0) x_[3 * b] = 0.0;
  // resistances: soft_ of the components that always have one, soft_normal_ of a contact's
  // normal (only below its kink), kinked_ the indices of every contact's normal
  soft_.assign(n, 0.0);
  soft_normal_.assign(nb, 0.0);
  kinked_.clear();
  for (std::size_t b = 0; b < nb; ++b) {
    const Bridge &br = bridges_[b];
    if (br.contact) kinked_.push_back(3 * b);
    for (int k = 0; k < 3; ++k) {
      const double c = coefficient(br, k);
      if (!br.active[k] || !(c > 0.0)) continue;
      if (k == 0 && br.contact)
        soft_normal_[b] = 1.0 / (c * dt);
      else
        soft_[3 * b + k] = 1.0 / (c * dt);
    }
  }
  // h'(y) of a contact's normal: its resistance below the kink, its approach speed above
  auto contact_slope = [&](std::size_t b, double y) {
    return y < kink_[b] ? soft_normal_[b] * y : bridges_[b].approach;
  };
  // ga = g* - A x: the end-of-step relative velocities of the current impulses
  std::vector<double> ga(gstar_), r(n), old_r(n);
  if (dot(x_, x_, ex) > 0.0) {
    apply_network(x_, q_, nowned, inv_mass, inv_inertia, ex);
    for (std::size_t k = 0; k < n; ++k) ga[k] -= q_[k];
  }
  // r = -grad f, with a contact alone at its bound and pushed into it left out
  auto descent = [&]() {
    double rr = 0.0;
    for (std::size_t b = 0; b < nb; ++b)
      for (int k = 0; k < 3; ++k) {
        const std::size_t m = 3 * b + k;
        // (a contact's normal resists only below its kink)
        const double own = k == 0 && bridges_[b].contact ? contact_slope(b, x_[m]) : soft_[m] * x_[m];
        r[m] = bridges_[b].active[k] ? ga[m] - own : 0.0;
        if (k == 0 && bounded(b) && x_[m] <= 0.0 && r[m] < 0.0) r[m] = 0.0;
        rr += r[m] * r[m];
      }
    return ex.sum(rr);
  };
  // a contact alone at its bound stays out of a direction that would push it below
  auto unpin = [&]() {
    for (std::size_t b = 0; b < nb; ++b)
      if (bounded(b) && x_[3 * b] <= 0.0 && p_[3 * b] < 0.0) p_[3 * b] = 0.0;
  };
  double rr = descent();
  if (!(rr > stop) || maxit <= 0) return 0;
  precondition(r, z_);
  p_ = z_;
  double rz = dot(r, z_, ex);
  int iterations = 0;
  bool steepest = true;    // p is the preconditioned gradient (no conjugate part)
  while (iterations < maxit) {
    apply_network(p_, q_, nowned, inv_mass, inv_inertia, ex);
    // the largest step before a contact alone reaches its bound (as -max of -step)
    double bound = -std::numeric_limits<double>::max();
    for (std::size_t b = 0; b < nb; ++b)
      if (bounded(b) && p_[3 * b] < 0.0) bound = std::max(bound, x_[3 * b] / p_[3 * b]);
    const double amax = -ex.max(bound);
    // phi'(a) = a p.q - p.ga + sum_k p_k h'_k(x_k + a p_k), monotone and piecewise linear
    // in a: linear in the components that always resist, kinked in the contact normals;
    // its root by safeguarded Newton steps, bracketed in [lo, hi]
    double pq = 0.0, pg = 0.0, px = 0.0, pp = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      pq += p_[k] * q_[k];
      pg += p_[k] * ga[k];
      px += p_[k] * soft_[k] * x_[k];
      pp += p_[k] * soft_[k] * p_[k];
    }
    pq = ex.sum(pq);
    pg = ex.sum(pg);
    px = ex.sum(px);
    pp = ex.sum(pp);
    auto derivative = [&](double a, double &slope) {
      double h = 0.0, c = 0.0;
      for (const std::size_t m : kinked_) {
        const std::size_t b = m / 3;
        const double y = x_[m] + a * p_[m];
        h += p_[m] * contact_slope(b, y);
        if (y < kink_[b]) c += p_[m] * soft_normal_[b] * p_[m];
      }
      h = ex.sum(h);
      slope = pq + pp + ex.sum(c);
      return a * (pq + pp) - pg + px + h;
    };
    double slope = 0.0;
    double d = derivative(0.0, slope);
    if (!(d < 0.0) || !(slope > 0.0)) {
      // not a descent direction (the line searches are exact only to round-off, and a
      // contact alone pinned at its bound bends the search): restart from the
      // preconditioned gradient; if that is no descent either, nothing is left to gain
      if (steepest) break;
      p_ = z_;
      unpin();
      steepest = true;
      continue;
    }
    const double scale = std::fabs(d);
    double lo = 0.0, hi = amax, a = 0.0;
    for (int newton = 0; newton < 50; ++newton) {
      double next = a - d / slope;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (!std::isfinite(next)) break;
      a = next;
      d = derivative(a, slope);
      if (d < 0.0)
        lo = a;
      else
        hi = a;
      // (within one linear piece a Newton step is exact to round-off)
      if (std::fabs(d) <= 1e-12 * scale || hi - lo <= 1e-15 * hi) break;
    }
    const bool stopped = d < 0.0 && !(a < amax);    // a contact alone reached its bound
    if (stopped) a = amax;
    for (std::size_t k = 0; k < n; ++k) {
      x_[k] += a * p_[k];
      ga[k] -= a * q_[k];
    }
    if (stopped)
      for (std::size_t b = 0; b < nb; ++b)
        if (bounded(b) && x_[3 * b] < 0.0) x_[3 * b] = 0.0;
    ++iterations;
    old_r = r;
    rr = descent();
    if (rr <= stop) break;
    precondition(r, z_);
    double num = 0.0;
    for (std::size_t k = 0; k < n; ++k) num += z_[k] * (r[k] - old_r[k]);
    num = ex.sum(num);
    const double beta = stopped ? 0.0 : std::max(0.0, num / rz);    // Polak-Ribiere+
    rz = dot(r, z_, ex);
    for (std::size_t k = 0; k < n; ++k) p_[k] = z_[k] + beta * p_[k];
    unpin();
    steepest = beta == 0.0;
  }
  return iterations;
}

// The right-hand side of a contact's normal in the linear system of the held set: a held
// contact's end-of-step g_n is its approach speed (its own resistance is then out of the
// system), a free one's is its own business (g_n*, or out of the system for a contact alone)
void BridgeNetwork::held_rhs(std::size_t b)
{
  const Bridge &br = bridges_[b];
  if (!br.contact) return;
  gstar_[3 * b] = br.held ? gn_star_[b] - br.approach : br.cn == 0.0 ? 0.0 : gn_star_[b];
}

// One active-set update of the contact bridges from the impulses x_ (a refinement after
// contact_gradients, which leaves it nothing to change when it converged): the end-of-step
// normal velocity g_n = g_n* - (B M^{-1} B^T x)_n; a free contact approaching faster than
// its approach speed plus 'threshold' is held, a held one whose contact impulse pulls
// (lambda_n below the kink) is let go. Returns the number of changes on all processes.
int BridgeNetwork::update_held_contacts(int nowned, const double *inv_mass,
                                        const double *inv_inertia, double threshold, BridgeExchange &ex)
{
  velocity_changes(x_, nowned, inv_mass, inv_inertia, ex);
  int changed = 0;
  for (std::size_t b = 0; b < bridges_.size(); ++b) {
    Bridge &br = bridges_[b];
    if (!br.contact) continue;
    // the velocity change's normal component in full (gather() drops a free contact alone's)
    const std::size_t i = 6 * static_cast<std::size_t>(br.i), j = 6 * static_cast<std::size_t>(br.j);
    double dg[3];
    relative_velocity(br, &work_[i], &work_[i + 3], &work_[j], &work_[j + 3], dg);
    const double gn = gn_star_[b] - dg[0];
    const bool alone = br.cn == 0.0;
    if (!br.held && gn > br.approach + threshold) {
      br.held = true;
      br.active[0] = true;    // a contact alone enters the system
      ++changed;
    } else if (br.held && x_[3 * b] < kink_[b]) {
      br.held = false;
      if (alone) {
        br.active[0] = false;
        x_[3 * b] = 0.0;
      }
      ++changed;
    }
    held_rhs(b);
  }
  return static_cast<int>(ex.sum(static_cast<double>(changed)));
}

BridgeNetwork::Result BridgeNetwork::solve(int nowned, int nall, const double *inv_mass,
                                           const double *inv_inertia, double *v, double *w, double dt,
                                           double tol, int maxit, BridgeExchange &ex)
{
  if (nowned < 0 || nowned > nall)
    throw std::invalid_argument("BridgeNetwork::solve: need 0 <= nowned <= nall");
  for (const Bridge &br : bridges_)
    if (br.i < 0 || br.j < 0 || br.i >= nall || br.j >= nall)
      throw std::out_of_range("BridgeNetwork::solve: bridge particle index out of range");
  const std::size_t nb = bridges_.size();
  Result res;

  // right-hand side B u* (on the active components)
  gather(v, 3, w, gstar_);
  find_stretch(v, dt);
  int ncontact = 0;
  for (const Bridge &br : bridges_)
    if (br.contact) ++ncontact;
  const bool contacts = ex.sum(static_cast<double>(ncontact)) > 0.0;
  double alone_bb = 0.0;
  if (contacts) {
    // g_n* of every contact, a contact alone's included (gather leaves it out while
    // inactive); an approaching contact alone counts in the scale ||B u*|| too, so that a
    // wet particle pushed onto a dry one with no bridge moving is still stopped
    gn_star_.assign(nb, 0.0);
    for (std::size_t b = 0; b < nb; ++b) {
      const Bridge &br = bridges_[b];
      if (!br.contact) continue;
      const std::size_t i = 3 * static_cast<std::size_t>(br.i), j = 3 * static_cast<std::size_t>(br.j);
      double g[3];
      relative_velocity(br, v + i, w + i, v + j, w + j, g);
      // (with the centripetal correction the rate the drift closes the pair at)
      gn_star_[b] = g[0] - stretch_[b];
      const double excess = gn_star_[b] - br.approach;
      if (br.cn == 0.0 && excess > 0.0) alone_bb += excess * excess;
    }
  }
  // centripetal: a bridge resists the change of separation the next straight-line drift
  // makes, g_n - s, not g_n alone: the system's right-hand side is B u* - s n
  for (std::size_t b = 0; b < nb; ++b)
    if (bridges_[b].active[0]) gstar_[3 * b] -= stretch_[b];
  const double bb = dot(gstar_, gstar_, ex) + (contacts ? ex.sum(alone_bb) : 0.0);
  if (bb == 0.0) {
    // nothing moves relative to anything: the exact solution is lambda = 0
    for (Bridge &br : bridges_)
      for (int k = 0; k < 3; ++k) br.local[k] = br.lambda[k] = 0.0;
    gend_ = gstar_;
    solved_ = true;
    return res;
  }
  const double bnorm = std::sqrt(bb);

  // preconditioned conjugate gradients from the warm start; with contacts their nonlinear
  // version, with the preconditioner's blocks set from the warm start's signs (a contact
  // pushing then is taken as held) and a contact alone's normal as an unknown
  find_rows(nall, ex);
  x_.resize(3 * nb);
  for (std::size_t b = 0; b < nb; ++b)
    for (int k = 0; k < 3; ++k) x_[3 * b + k] = bridges_[b].local[k];
  kink_.assign(nb, 0.0);
  if (contacts)
    for (std::size_t b = 0; b < nb; ++b) {
      Bridge &br = bridges_[b];
      if (!br.contact) continue;
      kink_[b] = br.cn * dt * br.approach;
      br.held = br.cn == 0.0 || br.local[0] > kink_[b];
      if (br.cn == 0.0) {
        br.active[0] = true;
        gstar_[3 * b] = gn_star_[b];
      }
    }
  invert_diagonal_blocks(inv_mass, inv_inertia, dt);
  const double stop = tol * tol * bb;
  res.iterations = contacts ? contact_gradients(nowned, inv_mass, inv_inertia, dt, stop, maxit, ex)
                            : conjugate_gradients(nowned, inv_mass, inv_inertia, dt, stop, maxit, ex);
  res.exhausted = res.iterations >= maxit;
  if (contacts) {
    // held: pushing at the answer; a contact alone that does not push is not in the system
    for (std::size_t b = 0; b < nb; ++b) {
      Bridge &br = bridges_[b];
      if (!br.contact) continue;
      br.held = x_[3 * b] > kink_[b];
      if (br.cn == 0.0 && !br.held) {
        br.active[0] = false;
        x_[3 * b] = 0.0;
      }
      held_rhs(b);
    }
    // Where the nonlinear CG did not converge (soft bridges, St_def ~ 1, where the held set
    // changes the curvature most), an active set finishes from its answer: linear CG on
    // the held system, then hold the contacts left approaching and let go of those that
    // pull, until nothing changes. After a converged solve it checks and changes nothing.
    for (int pass = 0; pass < MAX_PASSES; ++pass) {
      if (pass > 0 || res.exhausted) {
        invert_diagonal_blocks(inv_mass, inv_inertia, dt);
        const int its = conjugate_gradients(nowned, inv_mass, inv_inertia, dt, stop, maxit, ex);
        res.iterations += its;
        res.exhausted = its >= maxit;
      }
      if (!update_held_contacts(nowned, inv_mass, inv_inertia, tol * bnorm, ex)) break;
      res.settled = pass + 1 < MAX_PASSES;
    }
  }

  // u = u* - M^{-1} B^T lambda, on owned particles and their ghosts
  velocity_changes(x_, nowned, inv_mass, inv_inertia, ex);
  for (const int p : rows_) {
    const double *row = &work_[6 * static_cast<std::size_t>(p)];
    for (int k = 0; k < 3; ++k) {
      v[3 * p + k] -= row[k];
      w[3 * p + k] -= row[3 + k];
    }
  }
  for (std::size_t b = 0; b < nb; ++b) {
    Bridge &br = bridges_[b];
    for (int k = 0; k < 3; ++k) br.local[k] = x_[3 * b + k];
    for (int k = 0; k < 3; ++k)
      br.lambda[k] = br.local[0] * br.n[k] + br.local[1] * br.t1[k] + br.local[2] * br.t2[k];
  }

  // the true residual, B u - C^{-1} lambda/dt, from the updated velocities (the recursive
  // one drifts from it by round-off)
  gather(v, 3, w, gend_);
  double s = 0.0;
  for (std::size_t b = 0; b < nb; ++b) {
    const Bridge &br = bridges_[b];
    for (int k = 0; k < 3; ++k) {
      if (!br.active[k]) continue;
      const double own = resists(br, k) ? x_[3 * b + k] / (coefficient(br, k) * dt) : 0.0;
      const double target = k == 0 ? stretch_[b] + (br.held ? br.approach : 0.0) : 0.0;
      const double e = gend_[3 * b + k] - target - own;
      s += e * e;
    }
  }
  res.residual = std::sqrt(ex.sum(s)) / bnorm;
  res.converged = res.residual <= tol;
  int held = 0;
  for (const Bridge &br : bridges_)
    if (br.held) ++held;
  if (contacts) res.held = static_cast<int>(ex.sum(static_cast<double>(held)));
  solved_ = true;
  return res;
}

// s per bridge (0 unless centripetal): the rate at which a drift by dt
// with the relative velocity v_i - v_j changes the separation when its normal part is 0,
// (sqrt(r^2 + |g_t|^2 dt^2) - r) / dt with g_t the orbital relative velocity's tangential part
void BridgeNetwork::find_stretch(const double *v, double dt)
{
  stretch_.assign(bridges_.size(), 0.0);
  if (!centripetal_) return;
  for (std::size_t b = 0; b < bridges_.size(); ++b) {
    const Bridge &br = bridges_[b];
    const double *vi = v + 3 * static_cast<std::size_t>(br.i), *vj = v + 3 * static_cast<std::size_t>(br.j);
    double dv[3];
    for (int k = 0; k < 3; ++k) dv[k] = vi[k] - vj[k];
    if (dim_ == 2) dv[2] = 0.0;
    const double gn = dot3(dv, br.n);
    const double tt = std::max(0.0, dot3(dv, dv) - gn * gn) * dt * dt;
    stretch_[b] = tt / (dt * (br.r + std::sqrt(br.r * br.r + tt)));
  }
}

double BridgeNetwork::dissipation() const
{
  double d = 0.0;
  if (!solved_) return 0.0;
  for (std::size_t b = 0; b < bridges_.size(); ++b)
    for (int k = 0; k < 3; ++k) {
      // g* itself: gstar_ holds the right-hand side, less the centripetal rate on the normal
      // (or, on a held contact's, its approach speed)
      const bool contact_normal = k == 0 && bridges_[b].contact;
      const double before = (contact_normal ? gn_star_[b] : gstar_[3 * b + k]) + (k == 0 ? stretch_[b] : 0.0);
      d += bridges_[b].local[k] * 0.5 * (before + gend_[3 * b + k]);
    }
  return d;
}

}    // namespace wetagg
