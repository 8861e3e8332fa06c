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
  if (c.rsq >= c.contact * c.contact) return false;
  return contact_timing(c, dt).fresh;
}

ContactTiming contact_timing(const PairContact &c, double dt)
{
  return contact_timing(c, dt, std::sqrt(c.rsq));
}

ContactTiming contact_timing(const PairContact &c, double dt, double r)
{
  ContactTiming t{false, 0.0, {0.0, 0.0, 0.0}};
  // |delta - g s| = contact: a s^2 - 2 b s + (r^2 - contact^2) = 0, positive root
  const double a = c.dv[0] * c.dv[0] + c.dv[1] * c.dv[1] + c.dv[2] * c.dv[2];
  const double b = c.delta[0] * c.dv[0] + c.delta[1] * c.dv[1] + c.delta[2] * c.dv[2];
  const double q = c.rsq - c.contact * c.contact;    // < 0 while overlapping
  if (a > 0.0 && q < 0.0) {
    const double s = (b + std::sqrt(b * b - a * q)) / a;
    if (s <= dt) {
      t.fresh = true;
      t.since = s;
      for (int k = 0; k < 3; ++k) t.normal[k] = (c.delta[k] - c.dv[k] * s) / c.contact;
      return t;
    }
  }
  // (a NaN root is not fresh either) the normal of the current positions
  for (int k = 0; k < 3; ++k) t.normal[k] = c.delta[k] / r;
  return t;
}

}    // namespace wetagg
