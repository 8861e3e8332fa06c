/* WETAGG: rigid-body motion of a set of particles, no LAMMPS types.

   From the particles' masses, positions (unwrapped) and velocities: the centre of mass,
   its velocity V and the angular velocity omega that carry the set's linear and angular
   momentum, so that U_A = V + omega x (x - x_cm) and the remainder U_R = U - U_A has zero
   momentum and zero angular momentum. In 2D (motion in the xy plane) the inertia is a
   scalar sum m r^2 and omega points along z; in 3D it is the inertia tensor (solved
   with Eigen; a degenerate tensor, e.g. collinear particles, is pseudo-inverted).

   The sums are accumulated per rank with add() and combined with merge() (the caller
   reduces the raw array sums() over ranks), so the frame is rank-independent. */

#ifndef WETAGG_CORE_RIGID_FRAME_H
#define WETAGG_CORE_RIGID_FRAME_H

namespace wetagg {

class RigidFrame {
 public:
  // raw sums: mass, m x (3), m v (3), m x x^T (6: xx yy zz xy xz yz), m x cross v (3)
  static constexpr int NSUMS = 16;

  RigidFrame() { clear(); }
  void clear();
  void add(double m, const double *x, const double *v);
  double *sums() { return s_; }
  const double *sums() const { return s_; }

  // Solves for the frame after all sums are in. dimension 2 or 3.
  void solve(int dimension);

  double mass() const { return s_[0]; }
  const double *com() const { return com_; }
  const double *velocity() const { return vcm_; }
  const double *omega() const { return omega_; }
  // rigid-body velocity at position x
  void velocity_at(const double *x, double *u) const;

 private:
  double s_[NSUMS];
  double com_[3], vcm_[3], omega_[3];
};

// Exact relaxation of a velocity U = U_A + U_R towards the rigid motion U_A over a step
// dt with relaxation time tau: dU_R/dt = -U_R/tau, U_A constant over the step.
struct StokesStep {
  double decay;     // exp(-dt/tau): U_R(t+dt) = decay * U_R(t)
  double reach;     // tau (1 - exp(-dt/tau)): displacement due to U_R = reach * U_R(t)
  static StokesStep make(double dt, double tau);
};

}    // namespace wetagg

#endif
