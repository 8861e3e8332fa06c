#include "ghost_owners.h"

#include "compressed_rows.h"

#include <algorithm>

namespace wetagg {

void GhostOwners::begin(int me, int nlocal, int nghost)
{
  me_ = me;
  nlocal_ = nlocal;
  owner_rank_.assign(static_cast<std::size_t>(nghost), -1);
  owner_index_.assign(static_cast<std::size_t>(nghost), -1);
}

void GhostOwners::owner_of(int p, int &rank, int &index) const
{
  if (p < nlocal_) {
    rank = me_;
    index = p;
  } else {
    rank = owner_rank_[p - nlocal_];
    index = owner_index_[p - nlocal_];
  }
}

void GhostOwners::set_owner(int ghost, int rank, int index)
{
  owner_rank_[ghost - nlocal_] = rank;
  owner_index_[ghost - nlocal_] = index;
}

void GhostOwners::finish()
{
  const int nghost = static_cast<int>(owner_rank_.size());
  compress_rows(nlocal_, nghost, [&](int g) { return owner_rank_[g] == me_ ? owner_index_[g] : -1; },
                [&](int g) { return nlocal_ + g; }, image_start_, images_);
  // the other owners' ranks, ascending, and each one's ghosts in ascending index
  source_rank_.clear();
  for (int g = 0; g < nghost; ++g)
    if (owner_rank_[g] != me_ && owner_rank_[g] >= 0) source_rank_.push_back(owner_rank_[g]);
  std::sort(source_rank_.begin(), source_rank_.end());
  source_rank_.erase(std::unique(source_rank_.begin(), source_rank_.end()), source_rank_.end());
  auto source_of = [&](int g) {
    if (owner_rank_[g] == me_ || owner_rank_[g] < 0) return -1;
    return static_cast<int>(std::lower_bound(source_rank_.begin(), source_rank_.end(), owner_rank_[g]) -
                            source_rank_.begin());
  };
  std::vector<int> source(static_cast<std::size_t>(nghost));
  for (int g = 0; g < nghost; ++g) source[g] = source_of(g);
  compress_rows(sources(), nghost, [&](int g) { return source[g]; }, [&](int g) { return nlocal_ + g; },
                source_start_, request_ghost_);
  request_.resize(request_ghost_.size());
  for (std::size_t k = 0; k < request_ghost_.size(); ++k) request_[k] = owner_index_[request_ghost_[k] - nlocal_];
  // no requests known yet: nothing goes anywhere
  set_requests({}, {});
}

void GhostOwners::set_requests(const std::vector<int> &ranks, const std::vector<std::vector<int>> &wanted)
{
  destination_rank_ = ranks;
  std::vector<int> offset(ranks.size() + 1, 0);
  for (std::size_t d = 0; d < ranks.size(); ++d) offset[d + 1] = offset[d] + static_cast<int>(wanted[d].size());
  const int entries = offset.back();
  auto destination_of = [&](int e) {
    return static_cast<int>(std::upper_bound(offset.begin(), offset.end(), e) - offset.begin()) - 1;
  };
  std::vector<int> item;
  compress_rows(nlocal_, entries, [&](int e) {
        const int d = destination_of(e);
        const int p = wanted[d][e - offset[d]];
        return p >= 0 && p < nlocal_ ? p : -1;
      },
      [](int e) { return e; }, send_start_, item);
  sends_.resize(item.size());
  for (std::size_t k = 0; k < item.size(); ++k) {
    const int d = destination_of(item[k]);
    sends_[k] = Send{d, item[k] - offset[d]};
  }
}

}    // namespace wetagg
