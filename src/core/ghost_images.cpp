#include "ghost_images.h"

namespace wetagg {

void GhostImages::begin(int nlocal, int nghost)
{
  nlocal_ = nlocal;
  owner_.assign(static_cast<std::size_t>(nghost), -1);
}

void GhostImages::set_source(int ghost, int source)
{
  owner_[ghost - nlocal_] = source < nlocal_ ? source : owner_[source - nlocal_];
}

void GhostImages::finish()
{
  start_.assign(static_cast<std::size_t>(nlocal_) + 1, 0);
  for (const int o : owner_)
    if (o >= 0) ++start_[o + 1];
  for (int p = 0; p < nlocal_; ++p) start_[p + 1] += start_[p];
  images_.resize(start_[nlocal_]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int g = 0; g < static_cast<int>(owner_.size()); ++g)
    if (owner_[g] >= 0) images_[fill[owner_[g]]++] = nlocal_ + g;
}

}    // namespace wetagg
