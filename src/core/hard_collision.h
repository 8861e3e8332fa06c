/* WETAGG: hard-particle overlap collision (Hopkins & Louge 1990), no LAMMPS types.

   Two smooth rigid particles i and j that overlap after a ballistic step receive a
   binary normal impulse if and only if they approach each other along the line of
   centres. The impulse reverses the normal relative velocity and scales it by the
   restitution e; tangential velocities are untouched (no friction). Positions are
   not corrected: the overlap is the price of a fixed time step. */

#ifndef WETAGG_CORE_HARD_COLLISION_H
#define WETAGG_CORE_HARD_COLLISION_H

namespace wetagg {

struct PairContact {
  double delta[3];     // x_i - x_j (minimum image), any dimension: z = 0 in 2D
  double dv[3];        // v_i - v_j
  double rsq;          // |delta|^2
  double contact;      // contact distance (d_i + d_j)/2
};

struct CollisionOutcome {
  bool collides;       // overlapping and approaching
  double impulse_i[3]; // impulse on i; the impulse on j is its negative
  double scale;        // impulse_i = scale * delta; handy for virial tallies (scale/dt)
  double overlap;      // (contact - r)/contact at detection, 0 if not overlapping
};

// Binary outcome for masses mi, mj and restitution e (0 <= e <= 1).
CollisionOutcome hard_collision(const PairContact &c, double mi, double mj, double e);

// When, within the last step of length dt, the overlapping pair first touched, found by
// moving it back ballistically with its pre-collision relative velocity. A pair that was
// already overlapping at the start of the step (a persistent contact) is not fresh.
struct ContactTiming {
  bool fresh;          // surfaces met during the step
  double since;        // time from that contact to now (0 if not fresh)
  double normal[3];    // unit normal from j to i at contact (now, if not fresh)
};
ContactTiming contact_timing(const PairContact &c, double dt);
// the same with the centre distance r = sqrt(c.rsq) already taken by the caller
ContactTiming contact_timing(const PairContact &c, double dt, double r);

// True if the pair was not yet in contact at the start of the step of length dt,
// judged by moving it back ballistically with its pre-collision relative velocity.
// Persistent contacts (e = 0 pairs that stay overlapped) are thereby kept out of
// the overlap-at-detection statistics that set the time step.
bool fresh_contact(const PairContact &c, double dt);

}    // namespace wetagg

#endif
