#include "bridge_network.h"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace wetagg {

namespace {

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
                        double cn, double ct, const double *lambda0, bool contact)
{
  if (i == j) throw std::invalid_argument("BridgeNetwork::add: a bridge needs two particles");
  const bool contact_alone = contact && cn == 0.0 && ct == 0.0;
  if (!(cn > 0.0 || contact_alone) || !(ct >= 0.0))
    throw std::invalid_argument("BridgeNetwork::add: need cn > 0, ct >= 0 (cn = ct = 0: a contact)");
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
void BridgeNetwork::scatter(const std::vector<double> &lam, int nall)
{
  work_.assign(6 * static_cast<std::size_t>(nall), 0.0);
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
  for (int p = 0; p < nowned; ++p) {
    double *row = &work_[6 * static_cast<std::size_t>(p)];
    for (int k = 0; k < 3; ++k) {
      row[k] *= inv_mass[p];
      row[3 + k] *= inv_inertia[p];
    }
    if (dim_ == 2) row[2] = row[3] = row[4] = 0.0;
  }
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
void BridgeNetwork::apply(const std::vector<double> &p, std::vector<double> &q, int nowned, int nall,
                          const double *inv_mass, const double *inv_inertia, double dt,
                          BridgeExchange &ex)
{
  scatter(p, nall);
  ex.reverse_add(work_, 6);
  apply_inverse_mass(nowned, inv_mass, inv_inertia);
  ex.forward(work_, 6);
  gather(work_.data(), 6, work_.data() + 3, q);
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
int BridgeNetwork::conjugate_gradients(int nowned, int nall, const double *inv_mass,
                                       const double *inv_inertia, double dt, double stop, int maxit,
                                       BridgeExchange &ex)
{
  int iterations = 0;
  r_ = gstar_;
  if (dot(x_, x_, ex) > 0.0) {
    apply(x_, q_, nowned, nall, inv_mass, inv_inertia, dt, ex);
    for (std::size_t k = 0; k < r_.size(); ++k) r_[k] -= q_[k];
  }
  double rr = dot(r_, r_, ex);
  if (!(rr > stop) || maxit <= 0) return 0;
  precondition(r_, z_);
  p_ = z_;
  double rz = dot(r_, z_, ex);
  while (iterations < maxit) {
    apply(p_, q_, nowned, nall, inv_mass, inv_inertia, dt, ex);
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

// One active-set update of the contact bridges from the pass's impulses x_: the end-of-step
// normal velocity g_n = g_n* - (B M^{-1} B^T x)_n; a free contact approaching faster than
// 'threshold' is held, a held one pulling (lambda_n < 0) is let go. Returns the number of
// changes on all processes.
int BridgeNetwork::update_held_contacts(int nowned, int nall, const double *inv_mass,
                                        const double *inv_inertia, double threshold,
                                        BridgeExchange &ex)
{
  scatter(x_, nall);
  ex.reverse_add(work_, 6);
  apply_inverse_mass(nowned, inv_mass, inv_inertia);
  ex.forward(work_, 6);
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
    if (!br.held && gn > threshold) {
      br.held = true;
      if (alone) {
        br.active[0] = true;    // a contact alone enters the system with its g_n*
        gstar_[3 * b] = gn_star_[b];
      }
      ++changed;
    } else if (br.held && x_[3 * b] < 0.0) {
      br.held = false;
      if (alone) {
        br.active[0] = false;
        gstar_[3 * b] = x_[3 * b] = 0.0;
      }
      ++changed;
    }
  }
  return static_cast<int>(ex.sum(static_cast<double>(changed)));
}

BridgeNetwork::Result BridgeNetwork::solve(int nowned, int nall, const double *inv_mass,
                                           const double *inv_inertia, double *v, double *w, double dt,
                                           double tol, int maxit, BridgeExchange &ex, int maxpass)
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
      gn_star_[b] = g[0];
      if (br.cn == 0.0 && g[0] > 0.0) alone_bb += g[0] * g[0];
    }
  }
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

  // preconditioned conjugate gradients from the warm start; with contacts, again after
  // each change of the held set (warm-started from the last pass)
  x_.resize(3 * nb);
  for (std::size_t b = 0; b < nb; ++b)
    for (int k = 0; k < 3; ++k) x_[3 * b + k] = bridges_[b].local[k];
  const double stop = tol * tol * bb;
  for (;;) {
    invert_diagonal_blocks(inv_mass, inv_inertia, dt);
    const int its = conjugate_gradients(nowned, nall, inv_mass, inv_inertia, dt, stop, maxit, ex);
    res.iterations += its;
    if (its >= maxit) res.exhausted = true;
    ++res.passes;
    if (!contacts) break;
    const int changed = update_held_contacts(nowned, nall, inv_mass, inv_inertia, tol * bnorm, ex);
    if (!changed) break;
    if (res.passes >= maxpass) {
      res.settled = false;
      break;
    }
  }

  // u = u* - M^{-1} B^T lambda, on owned particles and (through forward) their ghosts
  scatter(x_, nall);
  ex.reverse_add(work_, 6);
  apply_inverse_mass(nowned, inv_mass, inv_inertia);
  ex.forward(work_, 6);
  for (int p = 0; p < nall; ++p) {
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
      const double e = gend_[3 * b + k] - own;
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

double BridgeNetwork::dissipation() const
{
  double d = 0.0;
  if (!solved_) return 0.0;
  for (std::size_t b = 0; b < bridges_.size(); ++b)
    for (int k = 0; k < 3; ++k) d += bridges_[b].local[k] * 0.5 * (gstar_[3 * b + k] + gend_[3 * b + k]);
  return d;
}

}    // namespace wetagg
