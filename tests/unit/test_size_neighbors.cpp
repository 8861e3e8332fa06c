// Unit tests of SizeNeighborList (core/size_neighbors.h): the pairs LAMMPS's half list with
// radius-sized cutoffs and newton off holds, checked against all pairs tried one by one, in
// the plane and in space, with ghosts, at the cutoff itself and with a particle far away.
#include "core/size_neighbors.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

using wetagg::SizeNeighborList;

namespace {
struct Particles {
  std::vector<double> xyz, radius;
  std::vector<const double *> rows;
  void add(double x, double y, double z, double r)
  {
    xyz.insert(xyz.end(), {x, y, z});
    radius.push_back(r);
  }
  const double *const *x()
  {
    rows.clear();
    for (std::size_t p = 0; p < radius.size(); ++p) rows.push_back(&xyz[3 * p]);
    return rows.data();
  }
  int size() const { return static_cast<int>(radius.size()); }
};

Particles random_particles(int n, double box, double rmin, double rmax, bool plane, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> at(0.0, box), size(rmin, rmax);
  Particles p;
  for (int k = 0; k < n; ++k) p.add(at(gen), at(gen), plane ? 0.0 : at(gen), size(gen));
  return p;
}

using PairSet = std::set<std::pair<int, int>>;

// what the half/size/newtoff list holds: (i, j) for owned i, j > i within r_i + r_j + skin
PairSet every_pair(Particles &p, int nowned, double skin)
{
  PairSet pairs;
  const double *const *x = p.x();
  for (int i = 0; i < nowned; ++i)
    for (int j = i + 1; j < p.size(); ++j) {
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz <= cut * cut) pairs.insert({i, j});
    }
  return pairs;
}

// the list's pairs; each particle's neighbors must come in ascending index
PairSet listed_pairs(SizeNeighborList &list)
{
  PairSet pairs;
  for (int ii = 0; ii < list.owned(); ++ii) {
    const int i = list.ilist()[ii];
    EXPECT_EQ(i, ii);
    EXPECT_EQ(list.numneigh()[i], list.count(i));
    EXPECT_EQ(list.firstneigh()[i], list.neighbors(i));
    for (int k = 0; k < list.count(i); ++k) {
      if (k > 0) EXPECT_LT(list.neighbors(i)[k - 1], list.neighbors(i)[k]) << "particle " << i;
      pairs.insert({i, list.neighbors(i)[k]});
    }
  }
  return pairs;
}
}    // namespace

// the first nowned of p owned, the rest ghosts: the list against every pair; its cells
void expect_every_pair(Particles &p, int nowned, double skin, SizeNeighborList &list)
{
  list.build(p.x(), p.radius.data(), nowned, p.size(), skin);
  const PairSet expected = every_pair(p, nowned, skin);
  EXPECT_GT(expected.size(), 3000u);
  EXPECT_EQ(listed_pairs(list), expected);
}

TEST(SizeNeighborList, HoldsThePairsWithinTheirCutoffInThePlane)
{
  Particles p = random_particles(3000, 40.0, 0.3, 0.7, true, 11);
  SizeNeighborList list;
  expect_every_pair(p, 2500, 0.3, list);
  EXPECT_EQ(list.cells()[2], 1);
  EXPECT_GT(list.cells()[0], 10);
}

TEST(SizeNeighborList, HoldsThePairsWithinTheirCutoffInSpace)
{
  Particles p = random_particles(4000, 14.0, 0.25, 0.5, false, 12);
  SizeNeighborList list;
  expect_every_pair(p, 3000, 0.2, list);
  EXPECT_GT(list.cells()[2], 5);
}

TEST(SizeNeighborList, NeverPairsTwoGhosts)
{
  Particles p;
  p.add(0.0, 0.0, 0.0, 0.5);    // owned
  p.add(5.0, 0.0, 0.0, 0.5);    // ghost
  p.add(5.5, 0.0, 0.0, 0.5);    // ghost, overlapping the other ghost
  p.add(0.9, 0.0, 0.0, 0.5);    // ghost touching the owned particle
  SizeNeighborList list;
  list.build(p.x(), p.radius.data(), 1, p.size(), 0.1);
  ASSERT_EQ(list.owned(), 1);
  ASSERT_EQ(list.count(0), 1);
  EXPECT_EQ(list.neighbors(0)[0], 3);
}

TEST(SizeNeighborList, TakesAPairAtItsCutoffAndNoneBeyond)
{
  // centres 1.5 apart, radii 0.5 each, skin 0.5: exactly at the cutoff (all exact in binary)
  Particles p;
  p.add(0.0, 0.0, 0.0, 0.5);
  p.add(1.5, 0.0, 0.0, 0.5);
  p.add(0.0, 1.5000001, 0.0, 0.5);
  SizeNeighborList list;
  list.build(p.x(), p.radius.data(), 3, 3, 0.5);
  EXPECT_EQ(listed_pairs(list), (PairSet{{0, 1}}));
}

TEST(SizeNeighborList, AParticleFarAwayWidensTheCellsInsteadOfMultiplyingThem)
{
  Particles p = random_particles(500, 20.0, 0.4, 0.5, true, 13);
  SizeNeighborList near;
  near.build(p.x(), p.radius.data(), p.size(), p.size(), 0.3);
  p.add(1e7, -1e7, 0.0, 0.5);
  SizeNeighborList far;
  far.build(p.x(), p.radius.data(), p.size(), p.size(), 0.3);
  EXPECT_LE(static_cast<long long>(far.cells()[0]) * far.cells()[1] * far.cells()[2], 2LL * p.size() + 64);
  EXPECT_EQ(listed_pairs(far), every_pair(p, p.size(), 0.3));
  // the same lists for the others, in the same order, whatever the cells
  for (int i = 0; i < near.owned(); ++i) {
    ASSERT_EQ(near.count(i), far.count(i)) << i;
    for (int k = 0; k < near.count(i); ++k) EXPECT_EQ(near.neighbors(i)[k], far.neighbors(i)[k]);
  }
}

TEST(SizeNeighborList, BuildsAgainFromScratch)
{
  Particles a = random_particles(800, 15.0, 0.4, 0.6, true, 14);
  Particles b = random_particles(200, 5.0, 0.4, 0.6, false, 15);
  SizeNeighborList list;
  list.build(a.x(), a.radius.data(), 700, a.size(), 0.3);
  list.build(b.x(), b.radius.data(), 150, b.size(), 0.3);
  EXPECT_EQ(list.owned(), 150);
  EXPECT_EQ(listed_pairs(list), every_pair(b, 150, 0.3));
  Particles none;
  list.build(none.x(), none.radius.data(), 0, 0, 0.3);
  EXPECT_EQ(list.owned(), 0);
}

TEST(SizeNeighborList, ANonFinitePositionPairsWithNothingAndBreaksNothing)
{
  // (the pair style stops the run with an error for such an atom; the list must not crash
  // before that, nor lose the other pairs)
  Particles p = random_particles(300, 10.0, 0.4, 0.5, true, 16);
  p.add(std::numeric_limits<double>::quiet_NaN(), 1.0, 0.0, 0.5);
  p.add(std::numeric_limits<double>::infinity(), 1.0, 0.0, 0.5);
  p.add(-1e300, 1e300, 0.0, 0.5);
  SizeNeighborList list;
  list.build(p.x(), p.radius.data(), p.size(), p.size(), 0.3);
  const PairSet pairs = listed_pairs(list);
  EXPECT_EQ(pairs, every_pair(p, p.size(), 0.3));
  for (const auto &ij : pairs) EXPECT_LT(ij.second, 300);
}
