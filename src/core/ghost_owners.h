/* WETAGG: on any number of ranks, which rank's atom each ghost copies, and where each
   owned particle's rows go as ghosts; no LAMMPS types, no MPI.

   On one rank every ghost is a periodic image of an owned particle: the pair style copies
   the rows a phase needs from their owners (images_begin, owner_index) instead of
   communicating every ghost's, with the same values the communication would give.

   LAMMPS's forward communication passes rows from swap to swap along its border lists. The
   contact solver exchanges increments between its iterations, hundreds of times per step,
   and each such exchange scanned every border atom of every swap for the few dozen rows the
   phase changed, with a message to the neighbour on each side along each dimension (two to
   the same rank on two ranks). Knowing each ghost's owner (its rank and index there, found
   once per step by one forward communication), a rank sends the changed rows straight to
   the ranks that hold them, one message to each: the same values in every ghost. */

#ifndef WETAGG_CORE_GHOST_OWNERS_H
#define WETAGG_CORE_GHOST_OWNERS_H

#include <vector>

namespace wetagg {

class GhostOwners {
 public:
  // ghosts are the indices nlocal .. nlocal + nghost - 1 of rank 'me'
  void begin(int me, int nlocal, int nghost);
  // what a forward communication sends for atom p so that its receiver learns the owner:
  // p itself if owned, else the owner recorded for the ghost p (filled in an earlier swap)
  void owner_of(int p, int &rank, int &index) const;
  // the ghost copies atom 'index' of rank 'rank' (as owner_of packed it on the sender)
  void set_owner(int ghost, int rank, int index);
  // once every ghost has its owner: the ghosts grouped by their owners' ranks
  void finish();

  // the owner's index of a ghost whose owner is 'me' (an image on this rank)
  int owner_index(int ghost) const { return owner_index_[ghost - nlocal_]; }
  // images on this rank (ghosts whose owner is 'me'): per owned particle
  bool has_images(int p) const { return image_start_[p + 1] > image_start_[p]; }
  const int *images_begin(int p) const { return images_.data() + image_start_[p]; }
  const int *images_end(int p) const { return images_.data() + image_start_[p + 1]; }

  // other ranks that own ghosts here ("sources"), ascending; for each, the indices of the
  // atoms wanted from it (its request) and, at the same places, the ghosts they fill
  int sources() const { return static_cast<int>(source_rank_.size()); }
  int source_rank(int s) const { return source_rank_[s]; }
  int wanted(int s) const { return source_start_[s + 1] - source_start_[s]; }
  const int *request(int s) const { return request_.data() + source_start_[s]; }
  int ghost_at(int s, int k) const { return request_ghost_[source_start_[s] + k]; }

  // the requests of the ranks that hold this rank's atoms as ghosts ("destinations"),
  // each a list of owned indices: then, per owned atom, where its row goes
  void set_requests(const std::vector<int> &ranks, const std::vector<std::vector<int>> &wanted);
  struct Send {
    int destination;    // index into the destinations
    int place;          // position in that destination's request
  };
  int destinations() const { return static_cast<int>(destination_rank_.size()); }
  int destination_rank(int d) const { return destination_rank_[d]; }
  const Send *sends_begin(int p) const { return sends_.data() + send_start_[p]; }
  const Send *sends_end(int p) const { return sends_.data() + send_start_[p + 1]; }

  // whether any ghost, here or on another rank, copies owned particle p
  bool copied(int p) const
  {
    return image_start_[p + 1] > image_start_[p] || send_start_[p + 1] > send_start_[p];
  }

 private:
  int me_ = 0, nlocal_ = 0;
  std::vector<int> owner_rank_, owner_index_;    // per ghost
  std::vector<int> image_start_, images_;        // per owned particle, its images here
  std::vector<int> source_rank_, source_start_, request_, request_ghost_;
  std::vector<int> destination_rank_, send_start_;
  std::vector<Send> sends_;
};

}    // namespace wetagg

#endif
