#include "fragments.h"

#include "compressed_rows.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace wetagg {

DisjointSets::DisjointSets(int n) : parent(n), weight(n, 1), sets(n)
{
  for (int i = 0; i < n; ++i) parent[i] = i;
}

int DisjointSets::find(int a)
{
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];    // path halving
    a = parent[a];
  }
  return a;
}

bool DisjointSets::unite(int a, int b)
{
  a = find(a);
  b = find(b);
  if (a == b) return false;
  if (weight[a] < weight[b]) std::swap(a, b);
  parent[b] = a;
  weight[a] += weight[b];
  --sets;
  return true;
}

int DisjointSets::size(int a)
{
  return weight[find(a)];
}

Fragments find_fragments(int n, const std::vector<int> &edges)
{
  if (n < 0) throw std::invalid_argument("negative node count " + std::to_string(n));
  if (edges.size() % 2 != 0)
    throw std::invalid_argument("edge list of odd length " + std::to_string(edges.size()));
  for (int e : edges)
    if (e < 0 || e >= n)
      throw std::invalid_argument("edge end " + std::to_string(e) + " is not a node (0.." +
                                  std::to_string(n - 1) + ")");

  DisjointSets sets(n);
  std::vector<int> tree;    // edges that joined two sets: a spanning forest
  tree.reserve(2 * static_cast<size_t>(std::max(0, n - 1)));
  for (size_t e = 0; e < edges.size(); e += 2)
    if (sets.unite(edges[e], edges[e + 1])) tree.insert(tree.end(), {edges[e], edges[e + 1]});

  Fragments f;
  f.components = sets.count();
  f.label.assign(n, -1);
  f.size.resize(n);
  std::vector<int> smallest(n, -1);    // per representative: its set's smallest node
  for (int i = 0; i < n; ++i) {        // ascending: the first node met is the smallest
    const int r = sets.find(i);
    if (smallest[r] < 0) smallest[r] = i;
    f.label[i] = smallest[r];
    f.size[i] = sets.size(r);
  }

  // the forest as adjacency lists (compressed rows), walked breadth-first from each
  // component's smallest node
  // (tree holds each edge's two ends in turn: entry e puts the other end in its own row)
  std::vector<int> start, adj;
  compress_rows(n, static_cast<int>(tree.size()), [&](int e) { return tree[e]; }, [&](int e) { return tree[e ^ 1]; },
                start, adj);
  f.order.clear();
  f.order.reserve(n);
  f.parent.assign(n, -1);
  std::vector<char> seen(n, 0);
  for (int root = 0; root < n; ++root) {
    if (f.label[root] != root) continue;
    size_t head = f.order.size();
    f.order.push_back(root);
    seen[root] = 1;
    while (head < f.order.size()) {
      const int a = f.order[head++];
      for (int k = start[a]; k < start[a + 1]; ++k) {
        const int b = adj[k];
        if (seen[b]) continue;
        seen[b] = 1;
        f.parent[b] = a;
        f.order.push_back(b);
      }
    }
  }
  return f;
}

std::vector<int> edges_by_id(const std::vector<std::int64_t> &sorted_ids,
                             const std::vector<std::int64_t> &id_pairs, long *dropped)
{
  for (size_t k = 1; k < sorted_ids.size(); ++k)
    if (!(sorted_ids[k - 1] < sorted_ids[k]))
      throw std::invalid_argument("node IDs not ascending and unique at ID " +
                                  std::to_string(sorted_ids[k]));
  if (id_pairs.size() % 2 != 0)
    throw std::invalid_argument("ID pair list of odd length " + std::to_string(id_pairs.size()));
  auto index = [&](std::int64_t id) {
    auto it = std::lower_bound(sorted_ids.begin(), sorted_ids.end(), id);
    return it != sorted_ids.end() && *it == id ? static_cast<int>(it - sorted_ids.begin()) : -1;
  };
  std::vector<int> edges;
  edges.reserve(id_pairs.size());
  long lost = 0;
  for (size_t e = 0; e < id_pairs.size(); e += 2) {
    const int a = index(id_pairs[e]), b = index(id_pairs[e + 1]);
    if (a < 0 || b < 0) {
      ++lost;
      continue;
    }
    edges.insert(edges.end(), {a, b});
  }
  if (dropped) *dropped = lost;
  return edges;
}

}    // namespace wetagg
