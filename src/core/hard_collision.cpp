#include "hard_collision.h"

#include <cmath>

namespace wetagg {

CollisionOutcome hard_collision(const PairContact &c, double mi, double mj, double e)
{
  CollisionOutcome out{false, {0.0, 0.0, 0.0}, 0.0, 0.0};
  const double csq = c.contact * c.contact;
  if (c.rsq >= csq || c.rsq <= 0.0) return out;    // apart, or coincident (no normal)

  const double r = std::sqrt(c.rsq);
  out.overlap = (c.contact - r) / c.contact;

  // normal relative velocity along n = delta/r (from j to i); approaching if < 0
  const double vn = (c.dv[0] * c.delta[0] + c.dv[1] * c.delta[1] + c.dv[2] * c.delta[2]) / r;
  if (vn >= 0.0) return out;

  const double reduced_mass = mi * mj / (mi + mj);
  out.collides = true;
  out.scale = -(1.0 + e) * reduced_mass * vn / r;    // > 0: pushes i away from j
  for (int k = 0; k < 3; ++k) out.impulse_i[k] = out.scale * c.delta[k];
  return out;
}

bool fresh_contact(const PairContact &c, double dt)
{
  double before_sq = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = c.delta[k] - c.dv[k] * dt;
    before_sq += d * d;
  }
  return before_sq >= c.contact * c.contact;
}

}    // namespace wetagg
