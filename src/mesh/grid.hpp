// A multi-block structured grid as it is read or generated: node coordinates per block, boundary
// patches and 1-to-1 block connections. Everything is 0-based; node indices run 0..n (n cells).
// Patches and connections use node point ranges with CGNS semantics (one index fixed on a face).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace sg {

enum class BcType { Wall, Farfield, Symmetry };
const char* bc_name(BcType t);

struct Block {
  std::string name;
  Index3 cells;             // number of cells per direction (nodes = cells + 1)
  std::vector<Vec3> nodes;  // (ni+1)(nj+1)(nk+1), i fastest
  // A sub-block (mesh/split.hpp): the block of the uncut grid it was cut from, and the node of
  // that block at its (0, 0, 0); parent −1 for a block as the grid came.
  int parent = -1;
  Index3 origin{0, 0, 0};

  Index3 node_dims() const { return {cells.i + 1, cells.j + 1, cells.k + 1}; }
  std::size_t node_index(int i, int j, int k) const {
    return std::size_t(i) +
           std::size_t(cells.i + 1) * (std::size_t(j) + std::size_t(cells.j + 1) * k);
  }
  Vec3& node(int i, int j, int k) { return nodes[node_index(i, j, k)]; }
  const Vec3& node(int i, int j, int k) const { return nodes[node_index(i, j, k)]; }
  long cell_count() const { return long(cells.i) * cells.j * cells.k; }
};

// Node point range [begin, end] inclusive on one block face (CGNS PointRange, 0-based).
struct FaceRange {
  Index3 begin, end;
  Side side(const Block& b) const;  // which face of b it lies on (throws if none)
};

struct BoundaryPatch {
  int block = 0;
  FaceRange range;
  BcType type = BcType::Wall;
  std::string name;  // family name, e.g. "airfoil", "farfield"
};

// 1-to-1 abutting connection. Node (a_begin + Δ) of block_a coincides with node
// (b_begin + T·Δ) of block_b, T the signed permutation given by `transform` (CGNS convention:
// transform[d] = ±(1 + d') means a's direction d runs along ±d' of b). A block may connect to
// itself (the wake cut of a C grid). Each connection is stored once per side, as in CGNS.
struct Connection {
  int block_a = 0, block_b = 0;
  FaceRange range_a, range_b;
  std::array<int, 3> transform{1, 2, 3};
  std::string name;
};

struct Grid {
  std::vector<Block> blocks;
  std::vector<BoundaryPatch> patches;
  std::vector<Connection> connections;
  // The grid before it was cut into sub-blocks (null if it never was): the deformer moves the
  // uncut blocks, whose walls and arc lengths a cut would change.
  std::shared_ptr<const Grid> whole;

  long cell_count() const;
};

// Face range covering the whole face `s` of block b.
FaceRange whole_face(const Block& b, Side s);

// Node of block_b that coincides with node `a` of block_a: b_begin + T·(a − a_begin).
Index3 map_node(const Connection& c, Index3 a);

// The same interface seen from block_b (range_a ascending, inverse transform, same name).
Connection reverse_connection(const Connection& c);

// Finds 1-to-1 connections between coincident faces (or face segments along one tangential
// direction, as a C-grid wake cut) by matching node coordinates within `tol`. Adds both sides.
void find_connections(Grid& g, real tol = 1e-9);

// Checks that every face cell of every block is covered by exactly one patch or connection, that
// connections match node by node, and that ranges lie inside their blocks. Throws InputError
// naming the block and face otherwise. `source` names the file or generator in messages.
void validate_topology(const Grid& g, const std::string& source);

}  // namespace sg
