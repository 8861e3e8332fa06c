/* WETAGG: fragments of a bridge network (connected components), no LAMMPS types.

   Nodes are 0..n-1, edges pairs of node indices (self-loops and duplicates allowed). A
   union-find (disjoint sets with union by size and path halving, O(E alpha(N))) labels
   every node with the smallest node index of its component. The edges that joined two
   sets form a spanning forest; a breadth-first walk over it from each component's smallest
   node gives every other node a parent that is bridged to it, which is what an adapter
   needs to place each member at the periodic image next to its parent.

   Nodes given by IDs (e.g. LAMMPS atom tags, any order) are sorted once and each edge's
   IDs looked up by binary search (O((N + E) log N)); an edge with an ID that is not a
   node is dropped, not an error (a bridge to an atom outside the analysed group). */

#ifndef WETAGG_CORE_FRAGMENTS_H
#define WETAGG_CORE_FRAGMENTS_H

#include <cstdint>
#include <vector>

namespace wetagg {

class DisjointSets {
 public:
  explicit DisjointSets(int n = 0);
  int find(int a);              // representative of a's set
  bool unite(int a, int b);     // true if a and b were in different sets
  int size(int a);              // number of nodes in a's set
  int count() const { return sets; }    // number of sets

 private:
  std::vector<int> parent, weight;
  int sets;
};

struct Fragments {
  std::vector<int> label;     // per node: the smallest node index of its component
  std::vector<int> size;      // per node: the number of nodes of its component
  std::vector<int> order;     // all nodes, component after component (by smallest node),
                              // each breadth-first from its smallest node over tree edges
  std::vector<int> parent;    // per node: its predecessor on that walk (-1: first node)
  int components = 0;         // number of components (isolated nodes included)
};

// edges: flat pairs (a0, b0, a1, b1, ...) of node indices in [0, n); throws
// std::invalid_argument for an index outside that range or an odd-length list
Fragments find_fragments(int n, const std::vector<int> &edges);

// Maps pairs of IDs to pairs of node indices, node k having ID sorted_ids[k] (ascending,
// unique: throws std::invalid_argument otherwise). Pairs with an ID that is not a node are
// dropped and counted in *dropped (if given).
std::vector<int> edges_by_id(const std::vector<std::int64_t> &sorted_ids,
                             const std::vector<std::int64_t> &id_pairs, long *dropped = nullptr);

}    // namespace wetagg

#endif
