// Unit tests of the bridge network's fragments: union-find components, the spanning walk
// used to unwrap a fragment, and the ID lookup (core/fragments).
#include "core/fragments.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

using wetagg::DisjointSets;
using wetagg::Fragments;
using wetagg::find_fragments;

namespace {

// Checks the invariants of the walk: every node once in 'order', components contiguous and
// in order of their smallest node, each starting at it (parent -1), every other node after
// its parent, bridged to it by one of the input edges, and in the same component.
void expect_consistent_walk(const Fragments &f, const std::vector<int> &edges)
{
  const int n = static_cast<int>(f.label.size());
  ASSERT_EQ(f.order.size(), static_cast<size_t>(n));
  std::set<std::pair<int, int>> bridged;
  for (size_t e = 0; e < edges.size(); e += 2) {
    bridged.insert({edges[e], edges[e + 1]});
    bridged.insert({edges[e + 1], edges[e]});
  }
  std::vector<int> position(n, -1);
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(position[f.order[k]], -1) << "node " << f.order[k] << " twice";
    position[f.order[k]] = k;
  }
  int last_root = -1;
  for (int k = 0; k < n; ++k) {
    const int a = f.order[k];
    if (f.parent[a] < 0) {
      EXPECT_EQ(f.label[a], a) << "a walk starts at its component's smallest node";
      EXPECT_GT(a, last_root) << "components in order of their smallest node";
      last_root = a;
    } else {
      EXPECT_EQ(f.label[a], last_root) << "components contiguous in the walk";
      EXPECT_LT(position[f.parent[a]], k) << "parent of " << a << " comes first";
      EXPECT_EQ(f.label[f.parent[a]], f.label[a]);
      EXPECT_TRUE(bridged.count({a, f.parent[a]})) << a << " is not bridged to its parent";
    }
  }
}

// reference: breadth-first search on the full adjacency
std::vector<int> reference_labels(int n, const std::vector<int> &edges)
{
  std::vector<std::vector<int>> adj(n);
  for (size_t e = 0; e < edges.size(); e += 2) {
    adj[edges[e]].push_back(edges[e + 1]);
    adj[edges[e + 1]].push_back(edges[e]);
  }
  std::vector<int> label(n, -1);
  for (int s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    std::vector<int> queue{s};
    label[s] = s;
    for (size_t h = 0; h < queue.size(); ++h)
      for (int b : adj[queue[h]])
        if (label[b] < 0) {
          label[b] = s;
          queue.push_back(b);
        }
  }
  return label;
}

}    // namespace

TEST(DisjointSets, UniteFindSizeCount)
{
  DisjointSets s(6);
  EXPECT_EQ(s.count(), 6);
  EXPECT_TRUE(s.unite(0, 1));
  EXPECT_TRUE(s.unite(2, 3));
  EXPECT_FALSE(s.unite(1, 0));
  EXPECT_TRUE(s.unite(1, 3));
  EXPECT_FALSE(s.unite(0, 2));
  EXPECT_EQ(s.count(), 3);
  EXPECT_EQ(s.size(2), 4);
  EXPECT_EQ(s.size(4), 1);
  EXPECT_EQ(s.find(0), s.find(3));
  EXPECT_NE(s.find(0), s.find(5));
}

TEST(Fragments, IsolatedNodesAndEmptyGraph)
{
  const Fragments none = find_fragments(0, {});
  EXPECT_EQ(none.components, 0);
  EXPECT_TRUE(none.order.empty());
  const Fragments f = find_fragments(4, {});
  EXPECT_EQ(f.components, 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(f.label[i], i);
    EXPECT_EQ(f.size[i], 1);
    EXPECT_EQ(f.parent[i], -1);
  }
  expect_consistent_walk(f, {});
}

TEST(Fragments, ChainInAnyEdgeOrderIsOneComponentLabelledBySmallestNode)
{
  // chain 7-3-9-1-5-0-8 (nodes 2, 4, 6 isolated), edges in scrambled order and direction
  const std::vector<int> edges = {1, 9, 5, 1, 3, 7, 0, 5, 9, 3, 8, 0};
  const Fragments f = find_fragments(10, edges);
  EXPECT_EQ(f.components, 4);
  for (int i : {0, 1, 3, 5, 7, 8, 9}) {
    EXPECT_EQ(f.label[i], 0) << "node " << i;
    EXPECT_EQ(f.size[i], 7);
  }
  for (int i : {2, 4, 6}) {
    EXPECT_EQ(f.label[i], i);
    EXPECT_EQ(f.size[i], 1);
  }
  expect_consistent_walk(f, edges);
  // on a chain the walk from 0 follows the chain both ways: 0's parent is none, 7 is last
  // reached on its side
  EXPECT_EQ(f.parent[7], 3);
  EXPECT_EQ(f.parent[3], 9);
  EXPECT_EQ(f.parent[8], 0);
}

TEST(Fragments, RingsAndDuplicateEdgesAndSelfLoops)
{
  // ring 0-1-2-3-0, ring 4-5-6-4 with every edge twice (both directions), node 7 with a
  // self-loop only, and ring 8..11 closed through a duplicate chord
  std::vector<int> edges = {0, 1, 1, 2, 2, 3, 3, 0,
                            4, 5, 5, 4, 5, 6, 6, 5, 6, 4, 4, 6,
                            7, 7,
                            8, 9, 9, 10, 10, 11, 11, 8, 8, 10, 10, 8};
  const Fragments f = find_fragments(12, edges);
  EXPECT_EQ(f.components, 4);
  const int expect_label[12] = {0, 0, 0, 0, 4, 4, 4, 7, 8, 8, 8, 8};
  const int expect_size[12] = {4, 4, 4, 4, 3, 3, 3, 1, 4, 4, 4, 4};
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(f.label[i], expect_label[i]) << "node " << i;
    EXPECT_EQ(f.size[i], expect_size[i]) << "node " << i;
  }
  EXPECT_EQ(f.parent[7], -1) << "a self-loop is no bridge to anyone";
  expect_consistent_walk(f, edges);
}

TEST(Fragments, RandomGraphsMatchBreadthFirstSearch)
{
  std::mt19937 gen(2024);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + static_cast<int>(gen() % 300);
    const int m = static_cast<int>(gen() % (n + n / 2 + 1));    // around the percolation threshold
    std::uniform_int_distribution<int> node(0, n - 1);
    std::vector<int> edges;
    for (int e = 0; e < m; ++e) edges.insert(edges.end(), {node(gen), node(gen)});
    const Fragments f = find_fragments(n, edges);
    const std::vector<int> ref = reference_labels(n, edges);
    ASSERT_EQ(f.label, ref) << "trial " << trial;
    std::set<int> roots(ref.begin(), ref.end());
    EXPECT_EQ(f.components, static_cast<int>(roots.size()));
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(f.size[i], std::count(ref.begin(), ref.end(), ref[i])) << "trial " << trial;
    expect_consistent_walk(f, edges);
  }
}

TEST(Fragments, LongChainDoesNotRecurse)
{
  // a million-node chain given from its far end: union by size keeps the trees flat and
  // the walk is iterative
  const int n = 1000000;
  std::vector<int> edges;
  edges.reserve(2 * static_cast<size_t>(n));
  for (int i = n - 1; i > 0; --i) edges.insert(edges.end(), {i, i - 1});
  const Fragments f = find_fragments(n, edges);
  EXPECT_EQ(f.components, 1);
  EXPECT_EQ(f.label[n - 1], 0);
  EXPECT_EQ(f.size[n / 2], n);
  EXPECT_EQ(f.order.back(), n - 1);
  EXPECT_EQ(f.parent[n - 1], n - 2);
}

TEST(Fragments, BadEdgesThrow)
{
  EXPECT_THROW(find_fragments(3, {0, 3}), std::invalid_argument);
  EXPECT_THROW(find_fragments(3, {-1, 0}), std::invalid_argument);
  EXPECT_THROW(find_fragments(3, {0, 1, 2}), std::invalid_argument);
}

TEST(EdgesById, LooksUpIdsAndDropsPairsWithAnUnknownId)
{
  const std::vector<std::int64_t> ids = {3, 10, 11, 40, 1000000000000LL};
  const std::vector<std::int64_t> pairs = {10, 3, 11, 7, 40, 1000000000000LL, 2, 5, 11, 11};
  long dropped = -1;
  const std::vector<int> edges = wetagg::edges_by_id(ids, pairs, &dropped);
  EXPECT_EQ(dropped, 2);
  EXPECT_EQ(edges, (std::vector<int>{1, 0, 3, 4, 2, 2}));
  const Fragments f = find_fragments(5, edges);
  EXPECT_EQ(f.components, 3);
  EXPECT_EQ(f.label[1], 0);
  EXPECT_EQ(f.label[4], 3);
  EXPECT_EQ(f.label[2], 2);
}

TEST(EdgesById, UnsortedOrDuplicateIdsThrow)
{
  EXPECT_THROW(wetagg::edges_by_id({1, 3, 2}, {}), std::invalid_argument);
  EXPECT_THROW(wetagg::edges_by_id({1, 2, 2}, {}), std::invalid_argument);
  EXPECT_THROW(wetagg::edges_by_id({1, 2}, {1}), std::invalid_argument);
}
