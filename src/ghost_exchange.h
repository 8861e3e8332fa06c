/* WETAGG: the contact solver's exchanges of per-atom rows on several ranks, sent straight
   from owners to the ranks that hold their ghosts (core/ghost_owners.h says why).

   connect() runs once per step, after the owners are known: each rank tells the owners
   of its ghosts which atoms it holds. exchange() is then called by every rank at the same
   points (the solver's decisions to exchange are global): each rank sends every rank it
   holds ghosts for one message with the rows of the listed owned atoms (their places in
   that rank's request, then the rows), copies them to its own images, and stores what it
   receives. The same values reach every ghost as LAMMPS's forward communication of those
   rows gives them. */

#ifndef WETAGG_GHOST_EXCHANGE_H
#define WETAGG_GHOST_EXCHANGE_H

#include "core/ghost_owners.h"

#include <mpi.h>
#include <vector>

namespace wetagg {

class GhostExchange {
 public:
  GhostOwners owners;

  // collective: after owners.finish(), the requests go to the owners
  void connect(MPI_Comm world);

  // Whether this rank exchanges with every other rank both ways, so that a number each
  // rank puts on an exchange reaches every rank (after connect())
  bool complete() const
  {
    return owners.sources() == nprocs_ - 1 && owners.destinations() == nprocs_ - 1;
  }

  // rows: width numbers per atom, owned and ghost; changed: the owned atoms whose rows the
  // ghosts lack; store(ghost, row) for every ghost that copies one of them. With 'sum' (only
  // where complete()): each rank's *sum travels with its rows, and *sum becomes the sum
  // over the ranks in ascending rank order, the same number on every rank; on two ranks
  // the one addition that a reduction over them makes (the same bits), without a reduction.
  template <class Store>
  void exchange(MPI_Comm world, const double *rows, int width, const std::vector<int> &changed, Store store,
                double *sum = nullptr)
  {
    const int nd = owners.destinations(), ns = owners.sources();
    outbox_.resize(nd);
    // the count, the carried number, then (place, row) each
    for (auto &box : outbox_) box.assign({0.0, sum ? *sum : 0.0});
    for (const int p : changed) {
      const double *row = rows + static_cast<std::size_t>(width) * p;
      for (const int *g = owners.images_begin(p); g != owners.images_end(p); ++g) store(*g, row);
      for (const GhostOwners::Send *s = owners.sends_begin(p); s != owners.sends_end(p); ++s) {
        std::vector<double> &box = outbox_[s->destination];
        box.push_back(static_cast<double>(s->place));
        box.insert(box.end(), row, row + width);
        box[0] += 1.0;
      }
    }
    inbox_.resize(ns);
    requests_.resize(static_cast<std::size_t>(ns + nd));
    for (int s = 0; s < ns; ++s) {
      inbox_[s].resize(HEAD + static_cast<std::size_t>(owners.wanted(s)) * (1 + width));
      MPI_Irecv(inbox_[s].data(), static_cast<int>(inbox_[s].size()), MPI_DOUBLE, owners.source_rank(s), TAG,
                world, &requests_[s]);
    }
    for (int d = 0; d < nd; ++d)
      MPI_Isend(outbox_[d].data(), static_cast<int>(outbox_[d].size()), MPI_DOUBLE, owners.destination_rank(d),
                TAG, world, &requests_[ns + d]);
    MPI_Waitall(ns + nd, requests_.data(), MPI_STATUSES_IGNORE);
    for (int s = 0; s < ns; ++s) {
      const double *m = inbox_[s].data();
      const int count = static_cast<int>(m[0]);
      for (int c = 0; c < count; ++c) {
        const double *entry = m + HEAD + static_cast<std::size_t>(c) * (1 + width);
        store(owners.ghost_at(s, static_cast<int>(entry[0])), entry + 1);
      }
    }
    if (sum) *sum = sum_in_rank_order(*sum);
  }

 private:
  static constexpr int TAG = 20211;
  static constexpr std::size_t HEAD = 2;    // a message's count and carried number
  double sum_in_rank_order(double mine);
  int me_ = 0, nprocs_ = 1;    // this rank and the rank count, as connect() found them
  std::vector<double> parts_;
  std::vector<std::vector<double>> outbox_, inbox_;
  std::vector<MPI_Request> requests_;
};

}    // namespace wetagg

#endif
