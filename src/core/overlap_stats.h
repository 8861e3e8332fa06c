/* WETAGG: running statistics of the overlap at detection, which sets the time step. */

#ifndef WETAGG_CORE_OVERLAP_STATS_H
#define WETAGG_CORE_OVERLAP_STATS_H

namespace wetagg {

struct OverlapStats {
  double collisions = 0.0;    // impulses applied (all contacts, fresh or persistent)
  double fresh = 0.0;         // contacts detected for the first time
  double overlap_sum = 0.0;   // sum of fresh overlaps (fraction of contact distance)
  double overlap_max = 0.0;   // largest fresh overlap

  // weight: 1, or 1/2 for a pair seen twice (from each rank or periodic image)
  void add_collision(bool is_fresh, double overlap, double weight = 1.0)
  {
    collisions += weight;
    if (!is_fresh) return;
    fresh += weight;
    overlap_sum += weight * overlap;
    if (overlap > overlap_max) overlap_max = overlap;
  }
  void merge(const OverlapStats &o)
  {
    collisions += o.collisions;
    fresh += o.fresh;
    overlap_sum += o.overlap_sum;
    if (o.overlap_max > overlap_max) overlap_max = o.overlap_max;
  }
  double mean_overlap() const { return fresh > 0.0 ? overlap_sum / fresh : 0.0; }

  // Time step that brings the mean overlap at detection to the target fraction:
  // the overlap at detection grows linearly with dt (uniformly distributed phase of
  // the contact within the step), so the correction is a plain ratio. Returns dt
  // unchanged when nothing was detected.
  double dt_for_target(double dt, double target) const
  {
    const double m = mean_overlap();
    return m > 0.0 ? dt * target / m : dt;
  }
};

}    // namespace wetagg

#endif
