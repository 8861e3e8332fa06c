#include "ghost_exchange.h"

namespace wetagg {

void GhostExchange::connect(MPI_Comm world)
{
  MPI_Comm_rank(world, &me_);
  MPI_Comm_size(world, &nprocs_);
  // how many atoms each rank wants from each: one all-to-all of counts
  std::vector<int> want(nprocs_, 0), asked(nprocs_, 0);
  for (int s = 0; s < owners.sources(); ++s) want[owners.source_rank(s)] = owners.wanted(s);
  MPI_Alltoall(want.data(), 1, MPI_INT, asked.data(), 1, MPI_INT, world);
  std::vector<int> ranks;
  std::vector<std::vector<int>> wanted;
  for (int r = 0; r < nprocs_; ++r)
    if (asked[r] > 0 && r != me_) {
      ranks.push_back(r);
      wanted.emplace_back(asked[r]);
    }
  std::vector<MPI_Request> requests(ranks.size() + owners.sources());
  for (std::size_t d = 0; d < ranks.size(); ++d)
    MPI_Irecv(wanted[d].data(), asked[ranks[d]], MPI_INT, ranks[d], TAG, world, &requests[d]);
  for (int s = 0; s < owners.sources(); ++s)
    MPI_Isend(const_cast<int *>(owners.request(s)), owners.wanted(s), MPI_INT, owners.source_rank(s), TAG, world,
              &requests[ranks.size() + s]);
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  owners.set_requests(ranks, wanted);
}

double GhostExchange::sum_in_rank_order(double mine)
{
  parts_.assign(nprocs_, 0.0);
  parts_[me_] = mine;
  for (int s = 0; s < owners.sources(); ++s) parts_[owners.source_rank(s)] = inbox_[s][1];
  double total = parts_[0];
  for (int r = 1; r < nprocs_; ++r) total += parts_[r];
  return total;
}

}    // namespace wetagg
