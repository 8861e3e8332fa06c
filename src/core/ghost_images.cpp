#include "ghost_images.h"

#include "compressed_rows.h"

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
  compress_rows(nlocal_, static_cast<int>(owner_.size()), [&](int g) { return owner_[g]; },
                [&](int g) { return nlocal_ + g; }, start_, images_);
}

}    // namespace wetagg
