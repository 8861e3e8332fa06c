/* WETAGG: simultaneous resolution of all collisions of one step, no LAMMPS types.

   After the drift of a step every overlapping, approaching pair k (normal n_k from j
   to i, normal relative velocity g_k < 0) must leave with g_k' = -e_k g_k. A particle
   may sit in several such pairs at once. Summing binary impulses computed from the
   pre-collision velocities (plain Jacobi) over- or under-shoots those targets and
   creates or destroys energy; the rule here instead finds the impulses P_k >= 0 that
   meet every target simultaneously (where a target can be met with a push), by
   projected, relaxed Jacobi sweeps:

       P_k <- max(0, P_k + w_k mu_k (target_k - g_k')),

   with w_k the inverse of a bound of row k of the Delassus operator scaled by sqrt(mu)
   (diagonal dominance, so diag(1/(w mu)) - A stays positive semi-definite):
   1/w_k = 1 + sqrt(mu_k) [C_ik/m_i + C_jk/m_j], where C_ik bounds the sum over the other
   pairs l of particle i of sqrt(mu_l) |n_k.n_l| (the coupling of two pairs is the cosine
   of their normals). By Cauchy-Schwarz C_ik = sqrt((S_i - a_k)(n_k.T_i n_k - a_k)), with
   a = sqrt(mu), S_i = sum of a_l and T_i = sum of a_l n_l n_l^T over the pairs l of i: two
   per-particle sums that a rank can receive for its ghosts. A square lattice, whose
   perpendicular contacts do not couple, gets weights 1.46 times those of the cosine-blind
   bound 1 + sqrt(mu_k) [(S_i - a_k)/m_i + (S_j - a_k)/m_j]. For an isolated pair w = 1 and one
   sweep gives the exact binary outcome. At convergence the kinetic energy changes by
   sum_k P_k (g_k + g_k')/2 = -sum_k P_k (1 - e_k) |g_k| / 2: exactly conserved at e = 1,
   never created otherwise. Each sweep uses only the velocities at its start, so the
   result does not depend on the order of the pairs, on newton or on the rank count.

   The solver updates the velocity increments of 'owned' particles only (index below
   nowned): a contact with a non-owned copy of a particle is also held by the rank or
   periodic image that owns it, and the caller communicates increments between sweeps. */

#ifndef WETAGG_CORE_CONTACT_SOLVER_H
#define WETAGG_CORE_CONTACT_SOLVER_H

#include <algorithm>
#include <cmath>
#include <vector>

namespace wetagg {

struct Contact {
  int i, j;           // particle indices
  double n[3];        // unit normal from j to i (at the moment of contact)
  double arm;         // centre distance at which the impulse acts (virial)
  double since;       // time since contact within the step (0: persistent contact)
  double mu;          // reduced mass
  double root_mu;     // sqrt(mu), which the relaxation weights of every phase read
  double target;      // required normal relative velocity after the step (>= 0)
  double weight;      // relaxation w_k, set by ContactSolver::set_weights
  double impulse;     // accumulated impulse P_k >= 0 along n
  double g0;          // normal relative velocity before the collisions (< 0)
  double e;           // restitution of the pair
  bool later;         // the pair collided again in a later phase (a newer entry follows)
  bool network;       // an e = 0 pair of binder-held particles (see activate())
  double hint;        // warm start: the pair's impulse in its previous phase (see warm_start)
};

class ContactSolver {
 public:
  // Adds pair (i, j) if it approaches along the unit normal n (from j to i); returns
  // whether it was added. v_rel = v_i - v_j; arm and since as in Contact; network as in
  // Contact (e must then be 0).
  bool add(int i, int j, const double *n, double arm, double since, const double *v_rel, double mi,
           double mj, double e, bool network = false);
  void clear()
  {
    contacts_.clear();
    hot_current_ = false;
    candidates_.clear();
    slots_.clear();
    order_.clear();
    candidate_slot_.clear();
    network_slots_.clear();
    adjacency_built_ = false;
    phase_start_ = next_phase_ = 0;
    planar_ = true;
    forget_moved();
    looked_ = false;
  }

  // An overlapping pair that does not approach now but may be pushed into approach by
  // the other collisions of the step (a persistent contact in an agglomerate, a pair just
  // bounced apart); 'e' is the restitution to use if that happens. A pair short of contact
  // (pair_style hard/overlap reach) is a candidate with 'allow' > 0: it collides only once
  // the step's collisions make it approach faster than 'allow' (the speed that would close
  // its gap in the next drift, or its own approach speed at detection if that is faster).
  void add_candidate(int i, int j, const double *n, double arm, double mi, double mj, double e,
                     bool network = false, double allow = 0.0);

  // After the contacts are solved: every overlapping pair (candidate, or contact solved
  // before) whose normal relative velocity is now below -threshold collides again, later
  // in the same step: it starts a new phase with target -e g at that moment. Only the new
  // phase's pairs are solved next (the earlier impulses stay), so every phase is a
  // simultaneous problem from its own starting velocities: dissipative, exact at e = 1.
  //
  // Network pairs (e = 0 between binder-held particles) are the exception when
  // whole_network is set: one pushed into approach brings every network pair into the new
  // phase, approaching or not, with target 0 (they end at rest relative to each other or
  // separating, P >= 0, P g = 0). The network then answers a push in one phase rather than
  // one particle layer per phase; that is the limit the layer-by-layer cascade of e = 0
  // collisions converges to, in a handful of phases instead of about a hundred. Call
  // network_pushed() first and pass its result, or'ed over all ranks, as whole_network.
  // Returns how many were added; the caller then solves again.
  bool network_pushed(const double *const *v, const double *dv, double threshold) const;
  // Whether activate() would bring a pair into a new phase (one approaching faster than the
  // threshold, or than its 'allow'), without doing it: the check of a step whose budget of
  // sweeps ran out just as a phase converged, so that a cascade cut short is reported, not
  // taken as complete. Of those pairs, the one approaching fastest: its particles in i and j
  // and its approach speed (-g > 0) in 'speed'. Looks where activate() would look.
  bool left_pushed(const double *const *v, const double *dv, double threshold, int &i, int &j,
                   double &speed) const;
  int activate(const double *const *v, const double *dv, double threshold, bool whole_network = false);

  // Optional (off by default): network_pushed() and activate() look only at the pairs with
  // a particle whose increments changed since activate() last looked at them. The others
  // keep the normal velocity they had then, when they neither joined a phase nor were left
  // pushed (a converged phase leaves none of its pairs approaching beyond the threshold),
  // so the answer is the same to the bit. begin_phase() marks the particles of the phase it
  // starts (the only owned increments its solve and warm start change); a ghost whose increments a caller overwrites with its owner's (another
  // rank's phase moved it) must be marked by that caller with mark_moved. The first
  // activate() after clear() looks at every pair.
  void set_skip_unmoved(bool on) { skip_unmoved_ = on; }
  void mark_moved(int p)
  {
    if (static_cast<std::size_t>(p) >= moved_.size()) moved_.resize(p + 1, 0);
    if (!moved_[p]) {
      moved_[p] = 1;
      marked_.push_back(p);
    }
  }
  // Starts the phase prepared by activate(). On several ranks, call it on every rank as
  // soon as any rank added a pair, so all ranks freeze the same earlier impulses.
  void begin_phase()
  {
    phase_start_ = next_phase_;
    mark_phase_particles();
  }
  // where the current phase's entries begin in contacts()
  std::size_t phase_begin() const { return phase_start_; }
  std::vector<Contact> &contacts()
  {
    apgd_end();
    return contacts_;
  }

  // Per particle (below 'n') the sums over its contacts seen here of sqrt(mu) (S_i) and of
  // sqrt(mu) n n^T (T_i: xx, yy, zz, xy, xz, yz), COUPLING_SUMS numbers per particle. Only
  // the rows of particles in the phase's pairs are set; the others keep what they held.
  static constexpr int COUPLING_SUMS = 7;
  void coupling(int n, std::vector<double> &sums) const;
  // Relaxation weights from those sums of both particles of each pair; inv_mass per
  // particle. Returns whether any particle sits in more than one contact.
  bool set_weights(const std::vector<double> &sums, const double *inv_mass);

  // One sweep. v: velocities at the start of the step (3 per particle), dv: increments
  // so far (3 per particle, read for all, written for indices < nowned), inv_mass per
  // particle. The first sweep must visit all pairs; after it an isolated pair has its
  // exact binary outcome, so later sweeps may visit only the coupled ones (coupled_only).
  void sweep(const double *const *v, double *dv, const double *inv_mass, int nowned,
             bool coupled_only = false);

  // Largest violation of the targets (a velocity) with the current increments, over the
  // coupled pairs (isolated ones are exact after one sweep). Callers compare it with a
  // fraction of the step's largest approach speed: relative to each pair's own approach
  // speed, a persistent contact that barely approaches would never count as converged.
  double residual(const double *const *v, const double *dv) const;
  double largest_approach() const;
  // Whether a coupled pair of the phase (after set_weights) has a particle at or above nowned
  // (a ghost or periodic image): only then do its iterations need the increments exchanged.
  bool coupled_ghosts(int nowned) const;
  // Flags of the phase that activate() has just prepared (or the first phase, or the current
  // one: the same entries until the next activate): PHASE_GHOSTS if a pair has a particle at
  // or above nowned (only then does any rank need its ghosts' coupling sums, or the warm
  // start's increments, from their owners), WARM_ANY if the warm start is on and a pair has
  // a hint, PHASE_SHARED if a pair has a ghost or an owned particle marked in 'shared' (one
  // that other ranks or periodic images hold as a ghost: only then does the phase change
  // increments that any ghost copies). One reduction (bitwise or) over ranks serves all.
  int phase_flags(int nowned, const char *shared = nullptr) const;
  // The coupled pair that misses its target most (an index into contacts(), -1 if none),
  // with its miss in 'violation': which atoms to name when a solve does not converge.
  int worst_contact(const double *const *v, const double *dv, double &violation) const;

  // Accelerated projected gradient (Nesterov, with adaptive restart) on the coupled pairs,
  // which converges in far fewer passes than Jacobi sweeps when clusters are large (a
  // dense agglomerate, a dense granular flow). Start after the first sweep; each
  // iteration is gradient_step (local: the projected step, applied to the impulses and
  // the increments dvx; its return value summed over ranks), then advance with that global
  // sum (the extrapolation). dvx: increments of the current impulses (3 per particle, the
  // caller's array). The iterations work on compact copies of the rows of the coupled
  // pairs' particles, of the increments and of their extrapolation: apgd_publish() writes
  // the owned rows of the increments back to dvx (before the caller sends ghosts' rows
  // from it; with 'shared', only those of the particles marked there, the ones that ghosts
  // copy), and apgd_collect() reads the ghosts' rows from it (after the caller has
  // received those). Both do nothing before apgd_begin and after apgd_end. The ghosts'
  // rows must be current before each advance: advance extrapolates every row, a ghost's
  // from its increments as its owner does, so the extrapolation needs no exchange of its
  // own (the same numbers from the same numbers). residual() reads the copies while the
  // iterations run. v: the velocities at the start of the step, as for sweep; apgd_begin
  // reads them once (they do not change while a phase iterates). Particles below nowned
  // are owned.
  void apgd_begin(const double *const *v, double *dvx, int nowned, int nall, const double *inv_mass,
                  const char *shared = nullptr);
  double apgd_gradient_step();
  void apgd_advance(double restart_sum);
  void apgd_publish();
  void apgd_collect();
  // Ends the iterations: all owned rows go back to dvx, and the impulses, kept in their
  // contiguous copy while they run, to contacts(). Call it before reading contacts() or
  // dvx after apgd_begin (set_weights, activate and
  // displacements call it themselves; a second call does nothing).
  void apgd_end();

  // Warm start of a phase. A pair that collides again in a later phase of the step tends to
  // need an impulse like the one it took in the phase before (a network answers each push
  // much as it answered the last), so with set_warm_start(true) activate() keeps that
  // impulse as the pair's hint h (0 for pairs new to the step). The phase then starts from
  // P = s h, with s >= 0 minimising the phase's quadratic 1/2 P.A P - P.(target - g) along h:
  //   s = h.(target - g) / h.A h,
  // so the start is never worse than zero impulses by that measure. Any start is valid:
  // the iterations converge to the same answer (to the solver tolerance); only their count
  // changes. On several ranks (pair style): where phase_flags() or'ed over ranks has
  // WARM_ANY, warm_direction fills u = M^-1 J^T h for owned rows (3 per particle; rows of
  // particles outside the phase are not touched); u goes to the ghosts (if PHASE_GHOSTS); warm_terms adds
  // this rank's shares of h.(target - g) and h.A h; with the sums over ranks, warm_apply
  // sets the impulses and adds their increments to dv (owned rows; dv then goes to the
  // ghosts). warm_start does all of it on one rank (no ghosts).
  enum { WARM_ANY = 1, PHASE_GHOSTS = 2, PHASE_SHARED = 4 };
  void set_warm_start(bool on) { warm_ = on; }
  void warm_direction(const double *inv_mass, double *u, int nowned) const;
  void warm_terms(const double *const *v, const double *dv, const double *u, int nowned,
                  double terms[2]) const;
  static double warm_scale(const double terms[2]);
  void warm_apply(double s, const double *inv_mass, double *dv, int nowned);
  double warm_start(const double *const *v, double *dv, const double *inv_mass, int n);

  // Position corrections that make each fresh collision act at its moment of contact:
  // the velocity change of pair k has acted for its time 'since', so particle i moves
  // by P_k n_k since_k / m_i (exact for a binary collision with straight-line motion).
  // Added to dx (3 per particle) for indices < nowned. A particle that also took an
  // impulse from a persistent contact (since 0: pressed against a partner it already
  // overlapped) is not in free flight after its fresh collision and is not moved: the
  // correction would push it into that partner by up to the fresh overlap every step,
  // which the persistent impulse (acting at the end of the step) does not undo, so such
  // pairs would sink into each other step after step.
  void displacements(double *dx, const double *inv_mass, int nowned);

 private:
  // mu = mi mj / (mi + mj) and its square root; the last pair's masses are remembered, as
  // consecutive pairs (all of them, with one particle size) often have the same ones
  void reduced_mass(double mi, double mj, double &mu, double &root_mu)
  {
    if (mi != last_mi_ || mj != last_mj_) {
      last_mi_ = mi;
      last_mj_ = mj;
      last_mu_ = mi * mj / (mi + mj);
      last_root_mu_ = std::sqrt(last_mu_);
    }
    mu = last_mu_;
    root_mu = last_root_mu_;
  }
  double last_mi_ = -1.0, last_mj_ = -1.0, last_mu_ = 0.0, last_root_mu_ = 0.0;
  double relative_normal(int i, int j, const double *n, const double *const *v, const double *dv) const;
  double normal_velocity(const Contact &c, const double *const *v, const double *dv) const;
  static double violation(double impulse, double target, double g);
  std::vector<Contact> contacts_;
  std::vector<Contact> candidates_;  // overlapping, not approaching when added (records)
  std::size_t phase_start_ = 0;     // contacts of the current phase start here
  std::size_t next_phase_ = 0;
  std::vector<int> coupled_;        // pairs sharing a particle with another pair
  std::vector<double> change_;      // impulse changes of one sweep
  // impulses of the coupled pairs while the APGD iterations run and their last projected
  // step; the extrapolated impulses are ximp_ + beta_ step_, formed where they are read
  std::vector<double> ximp_, step_;
  double beta_ = 0.0;
  // One slot per pair of the step (made by add and add_candidate), as activate() reads it:
  // the entry that speaks for the pair (its newest in contacts_, not 'later'; or its record
  // in candidates_ while it is 'waiting', not collided yet) and the pair's place in the
  // order activate() visits them: the solved pairs by 'key' (the order their newest entries
  // were made: order_ maps it back to the slot), then the waiting ones by candidate index.
  struct Watch {
    int entry, i, j, key;
    bool network, waiting;
    double n[3];
    double allow;    // a candidate short of contact: the approach speed that closes its gap
                     // within a step (add_candidate); 0 for every other pair
  };
  std::vector<Watch> slots_;
  std::vector<int> order_;            // key -> slot, for the solved pairs (a key is used once)
  std::vector<int> candidate_slot_;   // candidate index -> slot
  std::vector<int> network_slots_;    // the slots of network pairs, ascending
  // set_skip_unmoved: the slots of each particle (built once per step, when activate() first
  // looks: the pairs do not change after that), and one bit per key and per candidate for
  // the slots to look at, so that a phase visits the pairs of its moved particles in the
  // order a scan of every pair would (the order sets how the next phase sums)
  void build_adjacency();
  void mark_slot(int s);
  // calls f(slot) for each slot of each particle marked as moved (a slot of two moved
  // particles twice), until f returns false
  template <class F> void for_moved_slots(F f) const
  {
    const int particles = static_cast<int>(adjacency_start_.size()) - 1;
    for (const int p : marked_)
      if (p < particles)
        for (int a = adjacency_start_[p]; a < adjacency_start_[p + 1]; ++a)
          if (!f(adjacency_[a])) return;
  }
  // calls f(slot) for the slots a look between phases must see, until f returns false: those
  // of the moved particles where the unmoved may be skipped (see set_skip_unmoved), else each
  // of 'every' (slot indices), or every slot if that is null
  template <class F> void for_slots_to_look(F f, const std::vector<int> *every = nullptr) const
  {
    if (skip_unmoved_ && looked_ && adjacency_built_) return for_moved_slots(f);
    const int n = every ? static_cast<int>(every->size()) : static_cast<int>(slots_.size());
    for (int q = 0; q < n; ++q)
      if (!f(every ? (*every)[q] : q)) return;
  }
  // a pair approaching beyond the threshold, or beyond its own 'allow' (a candidate short of
  // contact): activate() takes it into the next phase
  static bool pushed_beyond(const Watch &w, double g, double threshold)
  {
    return g < -std::max(threshold, w.allow);
  }
  bool adjacency_built_ = false;
  std::vector<int> adjacency_start_, adjacency_;
  std::vector<unsigned long long> key_bits_, candidate_bits_;
  std::vector<int> spare_;          // activate(): the entries it makes
  std::vector<int> joined_slots_;   // activate(): their slots
  std::vector<int> touched_;        // particles of the coupled pairs, each once, owned ones first (APGD)
  std::size_t owned_touched_ = 0;   // how many of them are owned
  std::vector<int> published_;      // the owned ones apgd_publish() writes back
  void publish_row(std::size_t t);
  std::vector<int> row_of_;         // apgd_begin(): a particle's place in touched_ (-1 between)
  std::vector<double> rows_x_, rows_y_;    // their rows of the increments and of the extrapolated ones
  double *full_dvx_ = nullptr;    // the caller's array (apgd_begin)
  std::vector<char> held_;          // owned particles with a persistent impulse (displacements)
  struct Hot {                      // a coupled pair as the APGD iterations read it
    int ri, rj;                     // where its particles' rows begin in rows_x_ and rows_y_
    double n[3], wmu;
    double base;                    // normal relative velocity at the step's start, less the target
    double inv_i, inv_j;
  };
  std::vector<Hot> hot_;
  std::vector<double> before_;      // advance(): rows_x_ before it
  template <int D>
  static double increment_normal(const Hot &h, const double *rows);
  // the iterations over D components: 2 where every normal has n[2] == 0 (planar_: 2D),
  // which skips terms that are exact zeros (the same arithmetic, bit for bit)
  template <int D> double gradient_step();
  template <int D> void advance(double restart_sum);
  bool planar_ = true;              // every entry and candidate since clear() lies in xy
  std::vector<double> warm_u_;      // warm_start(): M^-1 J^T h
  // set_skip_unmoved: the particles marked as moved since activate() last looked (moved_
  // per particle, marked_ the list, to clear them), whether it looked in this step at all
  void mark_phase_particles();
  void forget_moved()
  {
    for (const int p : marked_) moved_[p] = 0;
    marked_.clear();
  }
  bool skip_unmoved_ = false, looked_ = false;
  std::vector<char> moved_;
  std::vector<int> marked_;
  double theta_ = 1.0;
  bool warm_ = false;
  bool hot_current_ = false;        // between apgd_begin and apgd_end: ximp_ holds the impulses
};

}    // namespace wetagg

#endif
