#include "contact_solver.h"

#include "compressed_rows.h"

#include <algorithm>
#include <cmath>

namespace wetagg {

namespace {
// An impulse along n changes the velocity increments of the pair's owned particles (rows
// 3 per particle): +pi n on i, -pj n on j (pi, pj: the impulse times each inverse mass).
// D: the components to touch; 2 where every normal lies in the xy plane (n[2] == 0, so the
// z rows would only take exact zeros), which skips a third of the work and changes no bit.
template <int D = 3>
inline void spread(double *rows, int i, int j, const double *n, double pi, double pj, int nowned)
{
  if (i < nowned)
    for (int d = 0; d < D; ++d) rows[3 * i + d] += pi * n[d];
  if (j < nowned)
    for (int d = 0; d < D; ++d) rows[3 * j + d] -= pj * n[d];
}

// Normal relative velocity (v + dv)_i - (v + dv)_j along n, over the first D components.
template <int D>
inline double relative_normal_d(int i, int j, const double *n, const double *const *v, const double *dv)
{
  const double *vi = v[i], *vj = v[j], *di = dv + 3 * i, *dj = dv + 3 * j;
  double g = (vi[0] + di[0] - vj[0] - dj[0]) * n[0] + (vi[1] + di[1] - vj[1] - dj[1]) * n[1];
  if (D == 3) g += (vi[2] + di[2] - vj[2] - dj[2]) * n[2];
  return g;
}
}    // namespace

bool ContactSolver::add(int i, int j, const double *n, double arm, double since,
                        const double *v_rel, double mi, double mj, double e, bool network)
{
  Contact c;
  c.i = i;
  c.j = j;
  c.arm = arm;
  c.since = since;
  for (int k = 0; k < 3; ++k) c.n[k] = n[k];
  c.g0 = v_rel[0] * c.n[0] + v_rel[1] * c.n[1] + v_rel[2] * c.n[2];
  if (c.g0 >= 0.0) return false;
  reduced_mass(mi, mj, c.mu, c.root_mu);
  c.target = -e * c.g0;
  c.e = e;
  c.later = false;
  c.network = network;
  c.weight = 1.0;
  c.impulse = 0.0;
  c.hint = 0.0;
  planar_ = planar_ && c.n[2] == 0.0;
  const int slot = static_cast<int>(slots_.size());
  slots_.push_back(Watch{static_cast<int>(contacts_.size()), i, j, static_cast<int>(order_.size()), network,
                         false, {c.n[0], c.n[1], c.n[2]}, 0.0});
  order_.push_back(slot);
  if (network) network_slots_.push_back(slot);
  adjacency_built_ = false;    // (a pair added after a look: the lists are built again)
  contacts_.push_back(c);
  return true;
}

void ContactSolver::add_candidate(int i, int j, const double *n, double arm, double mi, double mj,
                                  double e, bool network, double allow)
{
  Contact c;
  c.i = i;
  c.j = j;
  c.arm = arm;
  c.since = 0.0;
  for (int k = 0; k < 3; ++k) c.n[k] = n[k];
  reduced_mass(mi, mj, c.mu, c.root_mu);
  c.target = 0.0;
  c.e = e;
  c.later = false;
  c.network = network;
  c.weight = 1.0;
  c.impulse = 0.0;
  c.hint = 0.0;
  c.g0 = 0.0;
  planar_ = planar_ && c.n[2] == 0.0;
  const int slot = static_cast<int>(slots_.size());
  const int index = static_cast<int>(candidates_.size());
  slots_.push_back(Watch{index, i, j, index, network, true, {c.n[0], c.n[1], c.n[2]}, allow});
  candidate_slot_.push_back(slot);
  if (network) network_slots_.push_back(slot);
  adjacency_built_ = false;
  candidates_.push_back(c);
}

// the particles of the phase begin_phase() starts: its impulses, warm start included, are
// the only changes to owned increments before activate() looks again
void ContactSolver::mark_phase_particles()
{
  if (!skip_unmoved_) return;
  for (std::size_t k = phase_start_; k < contacts_.size(); ++k) {
    mark_moved(contacts_[k].i);
    mark_moved(contacts_[k].j);
  }
}

bool ContactSolver::network_pushed(const double *const *v, const double *dv, double threshold) const
{
  // the network pairs that the last look left unpushed and whose particles have not moved
  // since cannot be pushed now (see set_skip_unmoved)
  bool any = false;
  for_slots_to_look(
      [&](int s) {
        const Watch &w = slots_[s];
        any = w.network && relative_normal(w.i, w.j, w.n, v, dv) < -threshold;
        return !any;
      },
      &network_slots_);
  return any;
}

bool ContactSolver::left_pushed(const double *const *v, const double *dv, double threshold, int &i, int &j,
                                double &speed) const
{
  speed = 0.0;
  i = j = -1;
  for_slots_to_look([&](int s) {
    const Watch &w = slots_[s];
    const double g = relative_normal(w.i, w.j, w.n, v, dv);
    if (pushed_beyond(w, g, threshold) && -g > speed) {
      speed = -g;
      i = w.i;
      j = w.j;
    }
    return true;
  });
  return i >= 0;
}

void ContactSolver::build_adjacency()
{
  int particles = 0;
  for (const Watch &w : slots_) particles = std::max(particles, std::max(w.i, w.j) + 1);
  // entries 2 s and 2 s + 1 put slot s in the rows of its two particles
  compress_rows(particles, 2 * static_cast<int>(slots_.size()),
                [&](int e) { return e % 2 ? slots_[e / 2].j : slots_[e / 2].i; }, [](int e) { return e / 2; },
                adjacency_start_, adjacency_);
  adjacency_built_ = true;
}

inline void ContactSolver::mark_slot(int s)
{
  const Watch &w = slots_[s];
  unsigned long long *bits = w.waiting ? candidate_bits_.data() : key_bits_.data();
  bits[w.key >> 6] |= 1ULL << (w.key & 63);
}

int ContactSolver::activate(const double *const *v, const double *dv, double threshold,
                            bool whole_network)
{
  apgd_end();
  const std::size_t solved = contacts_.size();
  std::vector<int> &joined = spare_;    // the new entries' indices, in the order they are made
  joined.clear();
  joined_slots_.clear();
  // a network pair joins the new phase with its whole network, or with the others pushed
  // (a pair short of contact only once it approaches faster than its 'allow'; for every
  // other pair allow is 0 and the test is g < -threshold, threshold >= 0)
  auto consider = [&](int s) {
    const Watch &w = slots_[s];
    const double g = relative_normal(w.i, w.j, w.n, v, dv);
    if (!((whole_network && w.network) || pushed_beyond(w, g, threshold))) return;
    // (push_back copies a record of contacts_ itself correctly, also where it reallocates)
    if (!w.waiting) contacts_[w.entry].later = true;
    contacts_.push_back(w.waiting ? candidates_[w.entry] : contacts_[w.entry]);
    Contact &c = contacts_.back();
    c.hint = warm_ ? c.impulse : 0.0;    // a candidate's impulse is 0
    c.g0 = g;
    c.target = -c.e * g;
    c.impulse = 0.0;
    c.since = 0.0;
    c.weight = 1.0;
    c.later = false;
    joined.push_back(static_cast<int>(contacts_.size()) - 1);
    joined_slots_.push_back(s);
  };
  // the solved pairs in the order of their newest entries, then the candidates in theirs:
  // the pairs that collide again are appended in that order
  if (!skip_unmoved_ || !looked_) {
    // every pair
    for (std::size_t key = 0; key < order_.size(); ++key)
      if (slots_[order_[key]].key == static_cast<int>(key)) consider(order_[key]);    // (a newer key: later)
    for (const int s : candidate_slot_)
      if (slots_[s].waiting) consider(s);
  } else {
    // only the pairs with a particle whose increments changed since the last look (the
    // others keep the velocity they had then, which did not make them join), and in a
    // whole-network phase every network pair; each marked once in the bits of its place
    if (!adjacency_built_) build_adjacency();
    key_bits_.assign((order_.size() + 63) / 64, 0ULL);
    candidate_bits_.assign((candidate_slot_.size() + 63) / 64, 0ULL);
    for_moved_slots([&](int s) {
      mark_slot(s);
      return true;
    });
    if (whole_network)
      for (const int s : network_slots_) mark_slot(s);
    // the set bits in ascending order, each place back to its slot
    auto visit = [&](const std::vector<unsigned long long> &marks, const std::vector<int> &slot_at) {
      for (std::size_t word = 0; word < marks.size(); ++word)
        for (unsigned long long bits = marks[word]; bits; bits &= bits - 1)
          consider(slot_at[64 * word + __builtin_ctzll(bits)]);
    };
    visit(key_bits_, order_);
    visit(candidate_bits_, candidate_slot_);
  }
  // the joined pairs now speak through their new entries, in the order those were made
  for (std::size_t q = 0; q < joined.size(); ++q) {
    Watch &w = slots_[joined_slots_[q]];
    w.entry = joined[q];
    w.waiting = false;
    w.key = static_cast<int>(order_.size());
    order_.push_back(joined_slots_[q]);
  }
  next_phase_ = solved;
  forget_moved();
  looked_ = true;
  return static_cast<int>(contacts_.size() - solved);
}

void ContactSolver::warm_direction(const double *inv_mass, double *u, int nowned) const
{
  for (std::size_t k = phase_start_; k < contacts_.size(); ++k) {
    const Contact &c = contacts_[k];
    for (const int p : {c.i, c.j})
      if (p < nowned)
        for (int d = 0; d < 3; ++d) u[3 * p + d] = 0.0;
  }
  for (std::size_t k = phase_start_; k < contacts_.size(); ++k) {
    const Contact &c = contacts_[k];
    if (c.hint <= 0.0) continue;
    spread(u, c.i, c.j, c.n, c.hint * inv_mass[c.i], c.hint * inv_mass[c.j], nowned);
  }
}

void ContactSolver::warm_terms(const double *const *v, const double *dv, const double *u, int nowned,
                               double terms[2]) const
{
  // a pair with a non-owned copy is summed on both ranks (or images): half each time
  for (std::size_t k = phase_start_; k < contacts_.size(); ++k) {
    const Contact &c = contacts_[k];
    if (c.hint <= 0.0) continue;
    const double share = (c.i < nowned && c.j < nowned) ? 1.0 : 0.5;
    const double *ui = u + 3 * c.i, *uj = u + 3 * c.j;
    const double gu = (ui[0] - uj[0]) * c.n[0] + (ui[1] - uj[1]) * c.n[1] + (ui[2] - uj[2]) * c.n[2];
    terms[0] += share * c.hint * (c.target - normal_velocity(c, v, dv));
    terms[1] += share * c.hint * gu;
  }
}

double ContactSolver::warm_scale(const double terms[2])
{
  return terms[1] > 0.0 && terms[0] > 0.0 ? terms[0] / terms[1] : 0.0;
}

void ContactSolver::warm_apply(double s, const double *inv_mass, double *dv, int nowned)
{
  if (s <= 0.0) return;
  for (std::size_t k = phase_start_; k < contacts_.size(); ++k) {
    Contact &c = contacts_[k];
    if (c.hint <= 0.0) continue;
    c.impulse = s * c.hint;
    spread(dv, c.i, c.j, c.n, c.impulse * inv_mass[c.i], c.impulse * inv_mass[c.j], nowned);
  }
}

double ContactSolver::warm_start(const double *const *v, double *dv, const double *inv_mass, int n)
{
  if (warm_u_.size() < 3 * static_cast<std::size_t>(n)) warm_u_.resize(3 * static_cast<std::size_t>(n));
  if (!(phase_flags(n) & WARM_ANY)) return 0.0;
  warm_direction(inv_mass, warm_u_.data(), n);
  double terms[2] = {0.0, 0.0};
  warm_terms(v, dv, warm_u_.data(), n, terms);
  const double s = warm_scale(terms);
  warm_apply(s, inv_mass, dv, n);
  return s;
}

void ContactSolver::coupling(int n, std::vector<double> &sums) const
{
  // only the rows of the phase's particles are written (and read by set_weights): clearing
  // all n rows of 7 numbers in each of a step's ~80 phases cost more than the sums
  const std::size_t rows = COUPLING_SUMS * static_cast<std::size_t>(n);
  if (sums.size() < rows) sums.resize(rows, 0.0);
  for (std::size_t k = phase_start_; k < contacts_.size(); ++k)
    for (const int p : {contacts_[k].i, contacts_[k].j})
      if (p < n) std::fill_n(&sums[COUPLING_SUMS * static_cast<std::size_t>(p)], COUPLING_SUMS, 0.0);
  // in the plane (every n[2] == 0) the z terms are exact zeros: the rows keep the zeros
  // they were cleared to, bit for bit what adding them would leave
  for (std::size_t k = phase_start_; k < contacts_.size(); ++k) {
    const Contact &c = contacts_[k];
    const double a = c.root_mu;
    const double *u = c.n;
    const double terms[COUPLING_SUMS] = {a, a * u[0] * u[0], a * u[1] * u[1], a * u[2] * u[2],
                                         a * u[0] * u[1], a * u[0] * u[2], a * u[1] * u[2]};
    for (const int p : {c.i, c.j}) {
      if (p >= n) continue;
      double *row = &sums[COUPLING_SUMS * static_cast<std::size_t>(p)];
      if (planar_) {
        row[0] += terms[0];
        row[1] += terms[1];
        row[2] += terms[2];
        row[4] += terms[4];
      } else {
        for (int t = 0; t < COUPLING_SUMS; ++t) row[t] += terms[t];
      }
    }
  }
}

namespace {
// Bound on the sum over a particle's other pairs l of sqrt(mu_l) |n.n_l|, from the
// particle's sums s (coupling()) less pair k's own share a = sqrt(mu_k) (its n.n is 1):
// by Cauchy-Schwarz, sqrt of (sum a_l)(sum a_l (n.n_l)^2) over the other pairs.
// In the plane (D = 2, every n[2] == 0) the z terms are exact zeros and are left out (the
// same value to the bit).
template <int D>
double cosine_coupling(const double *s, const double *n, double a)
{
  const double others = s[0] - a;
  const double along = D == 2 ? s[1] * n[0] * n[0] + s[2] * n[1] * n[1] + 2.0 * (s[4] * n[0] * n[1]) - a
                              : s[1] * n[0] * n[0] + s[2] * n[1] * n[1] + s[3] * n[2] * n[2] +
          2.0 * (s[4] * n[0] * n[1] + s[5] * n[0] * n[2] + s[6] * n[1] * n[2]) - a;
  if (others <= 0.0 || along <= 0.0) return 0.0;
  return std::min(others, std::sqrt(others * along));
}
}    // namespace

bool ContactSolver::set_weights(const std::vector<double> &sums, const double *inv_mass)
{
  // D - A diagonally dominant for the diagonal D = diag(1/w): the preconditioned
  // (Richardson) iteration contracts for every mass ratio and contact geometry
  apgd_end();
  coupled_.clear();
  for (std::size_t k = phase_start_; k < contacts_.size(); ++k) {
    Contact &c = contacts_[k];
    const double root = c.root_mu;
    const double *si = &sums[COUPLING_SUMS * static_cast<std::size_t>(c.i)];
    const double *sj = &sums[COUPLING_SUMS * static_cast<std::size_t>(c.j)];
    const double ci = planar_ ? cosine_coupling<2>(si, c.n, root) : cosine_coupling<3>(si, c.n, root);
    const double cj = planar_ ? cosine_coupling<2>(sj, c.n, root) : cosine_coupling<3>(sj, c.n, root);
    const double bound = 1.0 + root * (ci * inv_mass[c.i] + cj * inv_mass[c.j]);
    c.weight = 1.0 / bound;
    // coupled: sharing a particle with another pair, whatever the angle
    if (si[0] - root > 1e-12 * root || sj[0] - root > 1e-12 * root) coupled_.push_back(static_cast<int>(k));
  }
  return !coupled_.empty();
}

inline double ContactSolver::relative_normal(int i, int j, const double *n, const double *const *v,
                                             const double *dv) const
{
  return planar_ ? relative_normal_d<2>(i, j, n, v, dv) : relative_normal_d<3>(i, j, n, v, dv);
}

inline double ContactSolver::normal_velocity(const Contact &c, const double *const *v,
                                             const double *dv) const
{
  return relative_normal(c.i, c.j, c.n, v, dv);
}

template <int D>
inline double ContactSolver::increment_normal(const Hot &h, const double *rows)
{
  const double *di = rows + h.ri, *dj = rows + h.rj;
  double g = (di[0] - dj[0]) * h.n[0] + (di[1] - dj[1]) * h.n[1];
  if (D == 3) g += (di[2] - dj[2]) * h.n[2];
  return g;
}

inline double ContactSolver::violation(double impulse, double target, double g)
{
  // target met exactly while pushing, or exceeded without a push
  return impulse > 0.0 ? std::fabs(g - target) : std::max(0.0, target - g);
}

void ContactSolver::sweep(const double *const *v, double *dv, const double *inv_mass, int nowned,
                          bool coupled_only)
{
  // all corrections from the same velocities, applied afterwards (Jacobi)
  const std::size_t n = coupled_only ? coupled_.size() : contacts_.size() - phase_start_;
  change_.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    Contact &c = contacts_[coupled_only ? coupled_[q] : phase_start_ + q];
    const double g = normal_velocity(c, v, dv);
    const double updated = std::max(0.0, c.impulse + c.weight * c.mu * (c.target - g));
    change_[q] = updated - c.impulse;
    c.impulse = updated;
  }
  for (std::size_t q = 0; q < n; ++q) {
    if (change_[q] == 0.0) continue;
    const Contact &c = contacts_[coupled_only ? coupled_[q] : phase_start_ + q];
    spread(dv, c.i, c.j, c.n, change_[q] * inv_mass[c.i], change_[q] * inv_mass[c.j], nowned);
  }
}

int ContactSolver::phase_flags(int nowned, const char *shared) const
{
  int flags = 0;
  for (std::size_t k = next_phase_; k < contacts_.size(); ++k) {
    const Contact &c = contacts_[k];
    if (c.i >= nowned || c.j >= nowned) flags |= PHASE_GHOSTS | PHASE_SHARED;
    if (warm_ && c.hint > 0.0) flags |= WARM_ANY;
    if (shared && ((c.i < nowned && shared[c.i]) || (c.j < nowned && shared[c.j]))) flags |= PHASE_SHARED;
  }
  return flags;
}

bool ContactSolver::coupled_ghosts(int nowned) const
{
  for (const int k : coupled_)
    if (contacts_[k].i >= nowned || contacts_[k].j >= nowned) return true;
  return false;
}

double ContactSolver::largest_approach() const
{
  double top = 0.0;
  for (const Contact &c : contacts_) top = std::max(top, -c.g0);
  return top;
}

double ContactSolver::residual(const double *const *v, const double *dv) const
{
  double worst = 0.0;
  worst_contact(v, dv, worst);
  return worst;
}

int ContactSolver::worst_contact(const double *const *v, const double *dv, double &violation) const
{
  int worst = -1;
  violation = 0.0;
  if (hot_current_) {
    // during the accelerated iterations: the same numbers from their contiguous copy
    for (std::size_t q = 0; q < hot_.size(); ++q) {
      const Hot &h = hot_[q];
      // g - target from the phase's constant part and the increments (so target 0 here)
      const double off = h.base + (planar_ ? increment_normal<2>(h, rows_x_.data()) : increment_normal<3>(h, rows_x_.data()));
      const double miss = ContactSolver::violation(ximp_[q], 0.0, off);
      if (miss > violation) {
        violation = miss;
        worst = coupled_[q];
      }
    }
    return worst;
  }
  for (int k : coupled_) {
    const Contact &c = contacts_[k];
    const double miss = ContactSolver::violation(c.impulse, c.target, normal_velocity(c, v, dv));
    if (miss > violation) {
      violation = miss;
      worst = k;
    }
  }
  return worst;
}

void ContactSolver::apgd_begin(const double *const *v, double *dvx, int nowned, int nall, const double *inv_mass,
                               const char *shared)
{
  ximp_.resize(coupled_.size());
  step_.assign(coupled_.size(), 0.0);
  beta_ = 0.0;
  hot_.resize(coupled_.size());
  // the pairs' particles, each once, owned ones first: the iterations read and write
  // compact copies of their rows (a few kilobytes for an agglomerate, where the rows of all
  // particles are hundreds), and apgd_advance runs over the owned ones without a test
  touched_.clear();
  if (row_of_.size() < static_cast<std::size_t>(nall)) row_of_.resize(nall, -1);
  for (const bool owned : {true, false})
    for (const int k : coupled_)
      for (const int p : {contacts_[k].i, contacts_[k].j})
        if (row_of_[p] < 0 && (p < nowned) == owned) {
          row_of_[p] = static_cast<int>(touched_.size());
          touched_.push_back(p);
        }
  for (owned_touched_ = 0; owned_touched_ < touched_.size() && touched_[owned_touched_] < nowned;)
    ++owned_touched_;
  // the owned rows an exchange may read: all, or those of the particles ghosts copy
  published_.clear();
  for (std::size_t t = 0; t < owned_touched_; ++t)
    if (!shared || shared[touched_[t]]) published_.push_back(static_cast<int>(t));
  // what the iterations read of each coupled pair, contiguous and in their order
  for (std::size_t q = 0; q < coupled_.size(); ++q) {
    const Contact &c = contacts_[coupled_[q]];
    Hot &h = hot_[q];
    h.ri = 3 * row_of_[c.i];
    h.rj = 3 * row_of_[c.j];
    for (int d = 0; d < 3; ++d) h.n[d] = c.n[d];
    h.wmu = c.weight * c.mu;
    // the velocities at the start of the step do not change while the phase iterates: their
    // part of the gradient is taken once here, so the iterations read the increments only
    const double *vi = v[c.i], *vj = v[c.j];
    h.base = (vi[0] - vj[0]) * c.n[0] + (vi[1] - vj[1]) * c.n[1] + (vi[2] - vj[2]) * c.n[2] - c.target;
    h.inv_i = inv_mass[c.i];
    h.inv_j = inv_mass[c.j];
    ximp_[q] = c.impulse;
  }
  rows_x_.resize(3 * touched_.size());
  for (std::size_t t = 0; t < touched_.size(); ++t) {
    const int p = touched_[t];
    row_of_[p] = -1;
    for (int d = 0; d < 3; ++d) rows_x_[3 * t + d] = dvx[3 * p + d];
  }
  // (the extrapolation starts as the increments)
  rows_y_ = rows_x_;
  before_ = rows_x_;
  full_dvx_ = dvx;
  theta_ = 1.0;
  hot_current_ = true;
}

void ContactSolver::publish_row(std::size_t t)
{
  const int p = touched_[t];
  for (int d = 0; d < 3; ++d) {
    full_dvx_[3 * p + d] = rows_x_[3 * t + d];
  }
}

void ContactSolver::apgd_publish()
{
  if (!hot_current_) return;
  for (const int t : published_) publish_row(t);
}

void ContactSolver::apgd_collect()
{
  if (!hot_current_) return;
  for (std::size_t t = owned_touched_; t < touched_.size(); ++t) {
    const int p = touched_[t];
    for (int d = 0; d < 3; ++d) {
      rows_x_[3 * t + d] = full_dvx_[3 * p + d];
    }
  }
}

void ContactSolver::apgd_end()
{
  if (!hot_current_) return;
  for (std::size_t t = 0; t < owned_touched_; ++t) publish_row(t);
  for (std::size_t q = 0; q < hot_.size(); ++q) contacts_[coupled_[q]].impulse = ximp_[q];
  hot_current_ = false;
}

double ContactSolver::apgd_gradient_step()
{
  return planar_ ? gradient_step<2>() : gradient_step<3>();
}

template <int D>
double ContactSolver::gradient_step()
{
  // projected, diagonally preconditioned gradient step from the extrapolated impulses,
  // applied at once to the increments of the impulses (rows_x_: the step does not depend
  // on the restart test, only the extrapolation does); the return value (restart test
  // grad . (x_new - x_old)) counts a pair seen twice (with a non-owned copy) half each
  // time, so its sum over ranks is the same everywhere
  double restart = 0.0;
  const int owned_rows = static_cast<int>(3 * owned_touched_);
  double *rows_x = rows_x_.data();
  const double *rows_y = rows_y_.data();
  for (std::size_t q = 0; q < hot_.size(); ++q) {
    const Hot &h = hot_[q];
    const double grad = h.base + increment_normal<D>(h, rows_y);
    const double extrapolated = ximp_[q] + beta_ * step_[q];
    const double next = std::max(0.0, extrapolated - h.wmu * grad);
    const double step = next - ximp_[q];
    const double share = (h.ri < owned_rows && h.rj < owned_rows) ? 1.0 : 0.5;
    restart += share * grad * step;
    ximp_[q] = next;
    step_[q] = step;    // kept for the extrapolation (advance)
    if (step == 0.0) continue;
    // the impulse's change on the owned rows: +step n / m_i on i, -step n / m_j on j
    const double pi = step * h.inv_i, pj = step * h.inv_j;
    if (h.ri < owned_rows)
      for (int d = 0; d < D; ++d) rows_x[h.ri + d] += pi * h.n[d];
    if (h.rj < owned_rows)
      for (int d = 0; d < D; ++d) rows_x[h.rj + d] -= pj * h.n[d];
  }
  return restart;
}

void ContactSolver::apgd_advance(double restart_sum)
{
  if (planar_)
    advance<2>(restart_sum);
  else
    advance<3>(restart_sum);
}

template <int D>
void ContactSolver::advance(double restart_sum)
{
  double beta = 0.0;
  if (restart_sum > 0.0) {
    theta_ = 1.0;    // the extrapolation overshot: plain projected step from here
  } else {
    const double t2 = theta_ * theta_;
    const double next = 0.5 * (-t2 + theta_ * std::sqrt(t2 + 4.0));
    beta = theta_ * (1.0 - theta_) / (t2 + next);
    theta_ = next;
  }
  // y = x_new + beta (x_new - x_old): for the impulses, formed by the next gradient step as
  // it reads them; for the rows, one pass over them instead of a second spread over the
  // pairs (before_ holds the rows as the last iteration, or apgd_begin, left them). A
  // ghost's row, received from its owner, is extrapolated here as its owner extrapolates
  // it: beta is the same on every rank, and so are the numbers
  beta_ = beta;
  for (std::size_t t = 0; t < touched_.size(); ++t)
    for (int d = 0; d < D; ++d) {
      const double now = rows_x_[3 * t + d];
      rows_y_[3 * t + d] = beta == 0.0 ? now : now + beta * (now - before_[3 * t + d]);
      before_[3 * t + d] = now;
    }
}

void ContactSolver::displacements(double *dx, const double *inv_mass, int nowned)
{
  apgd_end();
  held_.assign(static_cast<size_t>(nowned), 0);
  for (const Contact &c : contacts_) {
    if (c.since > 0.0 || c.impulse <= 0.0) continue;
    if (c.i < nowned) held_[c.i] = 1;
    if (c.j < nowned) held_[c.j] = 1;
  }
  for (const Contact &c : contacts_) {
    if (c.since <= 0.0 || c.impulse <= 0.0) continue;
    for (int d = 0; d < 3; ++d) {
      const double p = c.impulse * c.n[d] * c.since;
      if (c.i < nowned && !held_[c.i]) dx[3 * c.i + d] += p * inv_mass[c.i];
      if (c.j < nowned && !held_[c.j]) dx[3 * c.j + d] -= p * inv_mass[c.j];
    }
  }
}

}    // namespace wetagg
