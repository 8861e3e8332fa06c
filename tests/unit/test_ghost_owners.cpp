// Unit tests of GhostOwners: which rank's atom each ghost copies, and where each owned
// particle's rows go, as the pair style learns it on several ranks from one forward
// communication of (rank, index) pairs and one exchange of requests.
#include "core/ghost_owners.h"

#include <gtest/gtest.h>

#include <vector>

using wetagg::GhostOwners;

namespace {
std::vector<int> images_of(const GhostOwners &owners, int p)
{
  return std::vector<int>(owners.images_begin(p), owners.images_end(p));
}

// the sends of owned particle p as (destination rank, place) pairs
std::vector<std::pair<int, int>> sends_of(const GhostOwners &owners, int p)
{
  std::vector<std::pair<int, int>> out;
  for (const GhostOwners::Send *s = owners.sends_begin(p); s != owners.sends_end(p); ++s)
    out.emplace_back(owners.destination_rank(s->destination), s->place);
  return out;
}

// the forward communication: the sender packs owner_of(p), the receiver records it
void fill(GhostOwners &to, int ghost, const GhostOwners &from, int p)
{
  int rank = -1, index = -1;
  from.owner_of(p, rank, index);
  to.set_owner(ghost, rank, index);
}
}    // namespace

// Rank 1 holds 3 owned particles and 4 ghosts: 3 and 4 from rank 0's particles 2 and 0,
// 5 a periodic image of its own particle 1, and 6 filled in a later swap from its ghost 3
// (a corner image of rank 0's particle 2), and 7 from rank 2's particle 5.
TEST(GhostOwners, GhostsResolveToTheirOwnersAcrossSwaps)
{
  GhostOwners rank0, rank1, rank2;
  rank0.begin(0, 3, 0);
  rank2.begin(2, 6, 0);
  rank1.begin(1, 3, 5);
  fill(rank1, 3, rank0, 2);
  fill(rank1, 4, rank0, 0);
  fill(rank1, 5, rank1, 1);
  fill(rank1, 6, rank1, 3);    // a ghost passes its owner on
  fill(rank1, 7, rank2, 5);
  rank1.finish();
  int rank = -1, index = -1;
  rank1.owner_of(6, rank, index);
  EXPECT_EQ(rank, 0);
  EXPECT_EQ(index, 2);
  rank1.owner_of(1, rank, index);    // an owned particle is its own
  EXPECT_EQ(rank, 1);
  EXPECT_EQ(index, 1);
  // its own images
  EXPECT_EQ(images_of(rank1, 1), (std::vector<int>{5}));
  EXPECT_TRUE(images_of(rank1, 0).empty());
  // the owners elsewhere, ascending, each with its request in ascending ghost order
  ASSERT_EQ(rank1.sources(), 2);
  EXPECT_EQ(rank1.source_rank(0), 0);
  EXPECT_EQ(rank1.source_rank(1), 2);
  ASSERT_EQ(rank1.wanted(0), 3);
  EXPECT_EQ(std::vector<int>(rank1.request(0), rank1.request(0) + 3), (std::vector<int>{2, 0, 2}));
  EXPECT_EQ(rank1.ghost_at(0, 0), 3);
  EXPECT_EQ(rank1.ghost_at(0, 1), 4);
  EXPECT_EQ(rank1.ghost_at(0, 2), 6);
  ASSERT_EQ(rank1.wanted(1), 1);
  EXPECT_EQ(rank1.request(1)[0], 5);
  EXPECT_EQ(rank1.ghost_at(1, 0), 7);
  // before the requests of others arrive, only the images count as copies
  EXPECT_TRUE(rank1.copied(1));
  EXPECT_FALSE(rank1.copied(0));
  EXPECT_EQ(rank1.destinations(), 0);
}

// The requests that reach rank 0 (from ranks 1 and 3) tell each owned particle where its
// row goes: the same particle may go twice to one rank (two images there).
TEST(GhostOwners, RequestsGiveEachParticleItsSends)
{
  GhostOwners rank0;
  rank0.begin(0, 3, 1);
  rank0.set_owner(3, 0, 1);    // an image of its own particle 1
  rank0.finish();
  rank0.set_requests({1, 3}, {{2, 0, 2}, {0}});
  ASSERT_EQ(rank0.destinations(), 2);
  EXPECT_EQ(sends_of(rank0, 0), (std::vector<std::pair<int, int>>{{1, 1}, {3, 0}}));
  EXPECT_TRUE(sends_of(rank0, 1).empty());
  EXPECT_EQ(sends_of(rank0, 2), (std::vector<std::pair<int, int>>{{1, 0}, {1, 2}}));
  EXPECT_TRUE(rank0.copied(0));
  EXPECT_TRUE(rank0.copied(1));    // by its image
  EXPECT_TRUE(rank0.copied(2));
  // the next step's ghosts and requests replace these
  rank0.begin(0, 3, 0);
  rank0.finish();
  EXPECT_FALSE(rank0.copied(0));
  EXPECT_FALSE(rank0.copied(1));
  EXPECT_EQ(rank0.destinations(), 0);
}

// One rank: four owned particles in a periodic square; ghosts 4-6 are edge images (filled
// from owned particles), ghost 7 a corner image filled from the edge image 5, as LAMMPS's
// second swap fills corners from the first swap's ghosts.
TEST(GhostOwners, OneRankCornerImagesResolveToTheirOwners)
{
  GhostOwners owners;
  owners.begin(0, 4, 4);
  fill(owners, 4, owners, 0);
  fill(owners, 5, owners, 3);
  fill(owners, 6, owners, 0);
  fill(owners, 7, owners, 5);
  owners.finish();
  EXPECT_EQ(owners.owner_index(4), 0);
  EXPECT_EQ(owners.owner_index(5), 3);
  EXPECT_EQ(owners.owner_index(6), 0);
  EXPECT_EQ(owners.owner_index(7), 3);
  EXPECT_EQ(images_of(owners, 0), (std::vector<int>{4, 6}));
  EXPECT_TRUE(images_of(owners, 1).empty());
  EXPECT_TRUE(images_of(owners, 2).empty());
  EXPECT_EQ(images_of(owners, 3), (std::vector<int>{5, 7}));
  EXPECT_TRUE(owners.has_images(0));
  EXPECT_FALSE(owners.has_images(1));
  EXPECT_TRUE(owners.has_images(3));
  EXPECT_EQ(owners.sources(), 0);    // nothing from other ranks
  EXPECT_TRUE(owners.copied(3));
  EXPECT_FALSE(owners.copied(2));
}

// A second step with other ghosts forgets the first's.
TEST(GhostOwners, OneRankBeginForgetsThePreviousGhosts)
{
  GhostOwners owners;
  owners.begin(0, 2, 3);
  for (int g = 2; g < 5; ++g) owners.set_owner(g, 0, 0);
  owners.finish();
  EXPECT_EQ(images_of(owners, 0), (std::vector<int>{2, 3, 4}));
  owners.begin(0, 3, 1);
  owners.set_owner(3, 0, 2);
  owners.finish();
  EXPECT_TRUE(images_of(owners, 0).empty());
  EXPECT_EQ(images_of(owners, 2), (std::vector<int>{3}));
  EXPECT_EQ(owners.owner_index(3), 2);
}
