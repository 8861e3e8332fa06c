/* WETAGG: which owned particle each ghost of a single rank copies, no LAMMPS types.

   On one rank every ghost is a periodic image of an owned particle, and LAMMPS's forward
   communication only copies rows from owners to images, every ghost's every time. The
   contact solver's phases exchange increments between its iterations, hundreds of times
   per step, and a phase usually holds a handful of ghosts, often none that matters. Knowing
   whose image each ghost is, a caller copies the rows it needs and no others, with the
   same values the communication would give them. */

#ifndef WETAGG_CORE_GHOST_IMAGES_H
#define WETAGG_CORE_GHOST_IMAGES_H

#include <vector>

namespace wetagg {

class GhostImages {
 public:
  // ghosts are the indices nlocal .. nlocal + nghost - 1
  void begin(int nlocal, int nghost);
  // the ghost is filled from 'source': an owned particle, or a ghost filled before it (a
  // corner image copies an edge image), in the order the communication fills them
  void set_source(int ghost, int source);
  // once every ghost has its source: the images of each owned particle
  void finish();
  int owner(int ghost) const { return owner_[ghost - nlocal_]; }
  bool has_images(int p) const { return p < nlocal_ && start_[p + 1] > start_[p]; }
  const int *images_begin(int p) const { return images_.data() + start_[p]; }
  const int *images_end(int p) const { return images_.data() + start_[p + 1]; }

 private:
  int nlocal_ = 0;
  std::vector<int> owner_;            // per ghost
  std::vector<int> start_, images_;   // per owned particle, its images (ghost indices)
};

}    // namespace wetagg

#endif
