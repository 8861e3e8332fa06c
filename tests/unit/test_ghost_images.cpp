// Unit tests of GhostImages: which owned particle each ghost of a single rank copies, as the
// pair style learns it from one forward communication of indices.
#include "core/ghost_images.h"

#include <gtest/gtest.h>

#include <vector>

using wetagg::GhostImages;

namespace {
std::vector<int> images_of(const GhostImages &images, int p)
{
  return std::vector<int>(images.images_begin(p), images.images_end(p));
}
}    // namespace

// Four owned particles in a periodic square; ghosts 4-6 are edge images (filled from owned
// particles), ghost 7 a corner image filled from the edge image 5, as LAMMPS's second swap
// fills corners from the first swap's ghosts.
TEST(GhostImages, CornerImagesResolveToTheirOwners)
{
  GhostImages images;
  images.begin(4, 4);
  images.set_source(4, 0);
  images.set_source(5, 3);
  images.set_source(6, 0);
  images.set_source(7, 5);
  images.finish();
  EXPECT_EQ(images.owner(4), 0);
  EXPECT_EQ(images.owner(5), 3);
  EXPECT_EQ(images.owner(6), 0);
  EXPECT_EQ(images.owner(7), 3);
  EXPECT_EQ(images_of(images, 0), (std::vector<int>{4, 6}));
  EXPECT_TRUE(images_of(images, 1).empty());
  EXPECT_TRUE(images_of(images, 2).empty());
  EXPECT_EQ(images_of(images, 3), (std::vector<int>{5, 7}));
  EXPECT_TRUE(images.has_images(0));
  EXPECT_FALSE(images.has_images(1));
  EXPECT_TRUE(images.has_images(3));
  // a ghost index is never an owner
  EXPECT_FALSE(images.has_images(5));
}

// A second step with other ghosts forgets the first's.
TEST(GhostImages, BeginForgetsThePreviousGhosts)
{
  GhostImages images;
  images.begin(2, 3);
  for (int g = 2; g < 5; ++g) images.set_source(g, 0);
  images.finish();
  EXPECT_EQ(images_of(images, 0), (std::vector<int>{2, 3, 4}));
  images.begin(3, 1);
  images.set_source(3, 2);
  images.finish();
  EXPECT_TRUE(images_of(images, 0).empty());
  EXPECT_EQ(images_of(images, 2), (std::vector<int>{3}));
  EXPECT_EQ(images.owner(3), 2);
}
