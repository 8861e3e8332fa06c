/* WETAGG: implicit (backward-Euler) step of a network of viscous liquid bridges, no LAMMPS
   types.

   Bridge b joins particles i and j (discs moving in the xy plane and spinning about z in
   2D, spheres in 3D). With r = |x_j - x_i|, n = (x_j - x_i)/r and the lever arms
   a_i = r R_i/(R_i + R_j), a_j = r R_j/(R_i + R_j), the relative velocity of the bridge's
   contact point is

       g = v_i - v_j + (a_i w_i + a_j w_j) x n          (w: spin, angular velocity)

   and the bridge exerts F_j = C g = -F_i, C = c_n n n^T + c_t (I - n n^T), acting at the
   contact point x_i + a_i n = x_j - a_j n: torques a_i n x F_i on i and -a_j n x F_j on j.
   The arms sum to r, so these torques, together -(a_i + a_j) n x F_j, cancel the forces'
   orbital moment (x_j - x_i) x F_j exactly: total angular momentum (orbital plus spin) is
   conserved even when the particles do not touch (a gap) or overlap. A rigid motion
   (v = V + W x x, w = W) gives g = 0: v_i - v_j = -r W x n, and (a_i + a_j) W x n = r W x n.

   With u = (v, w) per particle, g = B u, the bridges are stiff (dt c/m ~ 40), and the step
   is backward Euler with the geometry fixed over the step: the impulses lambda (one
   3-vector per bridge, on j; -lambda on i) solve

       (C^{-1}/dt + B M^{-1} B^T) lambda = B u*,        u = u* - M^{-1} B^T lambda,

   u* the velocities before the solve. This is solved in bridge space rather than for u
   because the velocities then only ever change by equal and opposite impulses with
   balanced moments: linear and angular momentum are conserved to round-off for ANY
   lambda, however loose the tolerance or few the iterations. For an isolated pair,
   relaxation g -> g/(1 + dt/tau) per step; moving the particles with the end-of-step
   velocity then gives the exact total displacement g0 tau after a kick, for any dt/tau.

   The operator is symmetric positive definite on the active subspace of each bridge: the
   normal component always, the tangential ones only where c_t > 0 (in 2D only the
   in-plane tangent). Impulses are kept in each bridge's own frame (n, t1, t2), n x t1 = t2
   (in 2D t1 = z x n, t2 = z), so an inactive component is exactly zero rather than a
   projection's round-off: a bridge with c_t = 0 exerts no torque at all. The solver is
   preconditioned conjugate gradients, matrix free, with the exact 3x3 diagonal block of
   the operator per bridge as preconditioner (exact for an isolated bridge: one
   iteration). Started from lambda = 0, every CG iterate lowers the quadratic
   1/2 l.A l - l.B u* below 0, which makes the dissipation (below) positive: even a
   truncated solve never creates energy. A warm start (last step's impulses) usually
   saves iterations but carries no such guarantee until converged.

   Parallel use: particles 0..nowned-1 are owned here, nowned..nall-1 are copies (ghosts)
   of particles owned elsewhere or periodic images of owned ones; each bridge is held by
   exactly one process, and may reference ghosts. One application of the operator
   scatters B^T lambda onto the particles (width 6 per particle: impulse, angular
   impulse), lets BridgeExchange::reverse_add add the ghosts' rows into their owners,
   applies M^{-1} on the owned particles, lets BridgeExchange::forward copy the owners'
   velocity changes to the ghosts, and gathers B. Every dot product is reduced with
   BridgeExchange::sum, so all processes take the same decisions. Velocity changes (not
   velocities) are forwarded, so a ghost's velocity may differ from its owner's by a
   constant (Lees-Edwards images with remapped velocities) and stays consistent. A bridge
   may join a particle to a periodic image of itself (j a ghost of i); the solve is then
   still right, only its preconditioner block is not exact.

   Contacts (optional, per bridge): a bridge marked as a contact (its particles overlap)
   must not leave them approaching, as a collision with e = 0 would not: g_n <= 0 at the
   end of the step. Its normal impulse is then the bridge's viscous part plus a contact
   impulse mu >= 0, with mu g_n = 0:

       lambda_n = dt c_n g_n + mu,   mu >= 0,   g_n <= 0,   mu g_n = 0,

   the optimality conditions of the same quadratic with the constraints g_n <= 0 (convex,
   so the velocities are unique). In impulse space: minimise the dual
       f(x) = 1/2 x^T B M^{-1} B^T x - x^T B u* + sum_k h_k(x_k),
   h_k = x^2/(2 c dt) for a bridge component, for a contact's normal only where x < 0 (a
   pushing contact impulse costs nothing), for a contact alone 0 with x >= 0. f is
   piecewise quadratic and C^1: preconditioned nonlinear CG with an exact line search
   (contact_gradients). A contact is held where its normal impulse pushes. If that does
   not converge within maxit, an active set of linear CG solves finishes from its answer
   (hold contacts left approaching, let go of those that pull; at most 20 passes). Every impulse
   acts along bridges only, so momentum is conserved as before.

   Centripetal correction (optional, set_centripetal): with the geometry frozen over the
   step and the particles then moved in straight lines, a pair turning at omega is pulled
   apart by r (omega dt)^2 / 2 per step, which a viscous bridge cannot undo: 1 + dt/(2 tau)
   times the continuous-time centrifugal separation omega^2 r tau. With the correction a
   bridge resists the drift's change of separation instead of g_n alone, and a contact
   bounds it, g_n - s <= approach speed (a turning pair in contact stays in contact):
   lambda_n = c_n dt (g_n - s), s = (sqrt(r^2 + |g_t|^2 dt^2) - r)/dt, g_t the tangential
   part of v_i - v_j (no spins) before the solve. Only the right-hand side changes
   (B u* - s n); momentum, angular momentum and dissipation() stay exact.

   A contact without a bridge (cn = ct = 0, e.g. a wet particle overlapping a dry one) has
   no viscous part: its normal component exists only while it is held (lambda_n = mu), so
   it exerts nothing unless the solve would leave its pair approaching.

   Speculative contacts (optional, per contact): a contact may be given an approach speed
   a >= 0 and then only requires g_n <= a. With a = gap/dt for a pair a gap apart, the next
   drift (x + dt u) may close the gap but cannot overlap the pair: the distance after a
   straight-line drift is at least its projection on n, r + dt n.(v_j - v_i) >= R_i + R_j.
   The collision is then resolved in the same implicit step as the bridges, on the
   velocities the drift will use, instead of after a drift has let the particles sink into
   each other. The dual's terms become h_k(x) = x^2/(2 c dt) for x < c dt a and
   a x - c dt a^2/2 beyond (still C^1: the kink moved from 0 to c dt a), and a x with
   x >= 0 for a contact alone; a = 0 is the contact above. */

#ifndef WETAGG_CORE_BRIDGE_NETWORK_H
#define WETAGG_CORE_BRIDGE_NETWORK_H

#include <vector>

namespace wetagg {

// Communication and reduction for the solve. data has width values per particle, nall
// particles.
class BridgeExchange {
 public:
  virtual ~BridgeExchange() = default;
  // adds each ghost's row into its owner's row (ghost rows may be left as they are)
  virtual void reverse_add(std::vector<double> &data, int width) = 0;
  // copies each owner's row onto its ghosts
  virtual void forward(std::vector<double> &data, int width) = 0;
  // global sum and maximum over all processes (the same value on every process)
  virtual double sum(double local) = 0;
  virtual double max(double local) = 0;
};

// One process without ghosts: nothing to communicate. Only for nall == nowned (a ghost row
// would keep its raw impulse where forward() should have put its owner's velocity change).
class SerialExchange : public BridgeExchange {
 public:
  void reverse_add(std::vector<double> &, int) override {}
  void forward(std::vector<double> &, int) override {}
  double sum(double local) override { return local; }
  double max(double local) override { return local; }
};

struct Bridge {
  int i, j;                   // particle indices (< nall), i != j
  double cn, ct;              // coefficients: cn > 0, ct >= 0 (0: no tangential part);
                              // cn = ct = 0: a contact without a bridge
  double n[3], t1[3], t2[3];  // frame: n from i to j, n x t1 = t2 (n_z = 0: t1 = z x n, t2 = z)
  double ai, aj;              // lever arms, ai + aj = r
  double r;                   // centre distance
  bool active[3];             // components of the impulse that are solved for
  bool contact;               // the end of the step may not approach faster than 'approach'
  double approach;            // a contact's largest end-of-step approach speed: g_n <= approach
                              // (0: the particles touch or overlap; gap/dt: a speculative
                              // contact, which the next drift may close but not overlap)
  bool held;                  // contact held at g_n = approach (its contact impulse pushes)
  double local[3];            // impulse on j in the frame (n, t1, t2); exactly 0 if inactive
  double lambda[3];           // the same in xyz: pass it back to add() as the next warm start
};

class BridgeNetwork {
 public:
  // dimension 2: positions and motion in the xy plane, spin about z only (z components of
  // positions are ignored; v_z, w_x and w_y are left untouched).
  explicit BridgeNetwork(int dimension = 3);
  int dimension() const { return dim_; }

  void clear()
  {
    bridges_.clear();
    solved_ = false;
  }
  // Adds a bridge between particles i and j at positions xi and xj (unwrapped or imaged
  // so that xj - xi is the true separation) with radii ri and rj; lambda0: warm start, an
  // impulse in xyz (last step's Bridge::lambda), projected onto the bridge's active
  // components, or nullptr for zero; contact: the particles overlap and may not be left
  // approaching (header comment); cn = ct = 0 with contact: a contact alone; approach: a
  // contact's largest end-of-step approach speed (header: "Speculative contacts"). Throws
  // std::invalid_argument if i == j, r == 0, ct < 0, cn <= 0 (but for a contact alone), a
  // contact alone has ct != 0, or approach is negative, not finite or set without contact.
  void add(int i, int j, const double *xi, const double *xj, double ri, double rj, double cn, double ct,
           const double *lambda0 = nullptr, bool contact = false, double approach = 0.0);

  struct Result {
    int iterations = 0;     // CG iterations (one operator application each)
    double residual = 0.0;  // final ||B u - C^{-1} lambda/dt|| / ||B u*|| (true, not recursive)
    bool converged = true;  // residual <= tol
    bool exhausted = false; // the last CG of the solve used up its maxit iterations
    int held = 0;           // contacts held at g_n = 0 at the end (all processes)
    bool settled = true;    // with contacts: the held set stopped changing (20 passes at most)
  };

  // One backward-Euler step of all bridges. inv_mass, inv_inertia (scalar moment): nall
  // values; 0 for a particle that does not move (fixed) or does not spin. v and w: 3 per
  // particle for all nall particles, ghosts current on entry; on return updated for owned
  // particles and ghosts alike. CG stops when ||residual|| <= tol ||B u*|| (2-norm over
  // all bridges of all processes) or after maxit iterations; if B u* = 0 it returns at
  // once with lambda = 0. With contacts the nonlinear CG of the header, to the same
  // tolerance and iteration budget. Collective: every process calls it, with its own bridges.
  Result solve(int nowned, int nall, const double *inv_mass, const double *inv_inertia, double *v,
               double *w, double dt, double tol, int maxit, BridgeExchange &exchange);

  const std::vector<Bridge> &bridges() const { return bridges_; }

  // Centripetal correction (off by default; header comment): every bridge resists the
  // change of separation of the next straight-line drift, g_n - s, and every contact bounds
  // it, s = (sqrt(r^2 + |g_t|^2 dt^2) - r)/dt from the velocities at the solve's start.
  void set_centripetal(bool on) { centripetal_ = on; }
  bool centripetal() const { return centripetal_; }

  // Sum over this process's bridges of lambda . (g* + g)/2, g* and g the bridge's relative
  // velocities before and after the last solve (0 if the bridges changed since). Summed
  // over processes it is exactly minus the change of kinetic energy (translational plus
  // spin) of the solve, for any lambda: dKE = (u + u*)^T M (u - u*)/2 = -(u + u*)^T B^T
  // lambda/2 = -lambda . (g + g*)/2. A fixed particle (inverse mass 0) at rest adds
  // nothing; one that moves with u_p puts in the work u_p . (B^T lambda)_p, which this sum
  // then contains as well (dissipation = -dKE + that work). The caller reduces it.
  double dissipation() const;

 private:
  void scatter(const std::vector<double> &lam);
  void find_rows(int nall, BridgeExchange &ex);
  void find_stretch(const double *v, double dt);
  void apply_inverse_mass(int nowned, const double *inv_mass, const double *inv_inertia);
  void gather(const double *dv, int stride, const double *dw, std::vector<double> &g) const;
  void apply(const std::vector<double> &p, std::vector<double> &q, int nowned,
             const double *inv_mass, const double *inv_inertia, double dt, BridgeExchange &ex);
  void precondition(const std::vector<double> &r, std::vector<double> &z) const;
  void invert_diagonal_blocks(const double *inv_mass, const double *inv_inertia, double dt);
  int conjugate_gradients(int nowned, const double *inv_mass, const double *inv_inertia,
                          double dt, double stop, int maxit, BridgeExchange &ex);
  void held_rhs(std::size_t b);
  int update_held_contacts(int nowned, const double *inv_mass, const double *inv_inertia,
                           double threshold, BridgeExchange &ex);
  int contact_gradients(int nowned, const double *inv_mass, const double *inv_inertia,
                        double dt, double stop, int maxit, BridgeExchange &ex);
  void velocity_changes(const std::vector<double> &lam, int nowned, const double *inv_mass,
                        const double *inv_inertia, BridgeExchange &ex);
  void apply_network(const std::vector<double> &p, std::vector<double> &q, int nowned,
                     const double *inv_mass, const double *inv_inertia, BridgeExchange &ex);
  // component k of the bridge has its own resistance term C^{-1}/dt = 1/(c dt) (not a held
  // contact's normal), with coefficient c
  static bool resists(const Bridge &br, int k) { return br.active[k] && !(k == 0 && br.held); }
  static double coefficient(const Bridge &br, int k) { return k == 0 ? br.cn : br.ct; }
  double dot(const std::vector<double> &a, const std::vector<double> &b, BridgeExchange &ex) const;

  int dim_;
  bool solved_ = false;  // dissipation() refers to the current bridges
  std::vector<Bridge> bridges_;
  std::vector<double> work_;               // 6 per particle: impulses, then velocity changes
  std::vector<int> rows_;                  // the particles whose rows of work_ the solve uses (ascending)
  std::vector<double> block_;              // 9 per bridge: inverse of the diagonal block
  std::vector<double> gstar_, gend_;       // 3 per bridge: the right-hand side B u* - s n, g after
  std::vector<double> gn_star_;            // 1 per bridge: g_n before the solve (contacts)
  std::vector<double> kink_;               // 1 per bridge: a contact's normal impulse at which
                                           // it is held (c_n dt approach; 0 for a contact alone)
  std::vector<double> stretch_;            // 1 per bridge: the centripetal rate s (or 0)
  bool centripetal_ = false;
  std::vector<double> soft_, soft_normal_; // contact solve: resistances 1/(c dt) (below)
  std::vector<std::size_t> kinked_;        // contact solve: the contact normals' indices
  std::vector<double> x_, r_, z_, p_, q_;  // CG vectors, 3 per bridge
};

}    // namespace wetagg

#endif
