#include "mesh/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <tuple>

#include "core/error.hpp"

namespace sg {

const char* bc_name(BcType t) {
  switch (t) {
    case BcType::Wall:
      return "wall";
    case BcType::Farfield:
      return "farfield";
    case BcType::Symmetry:
      return "symmetry";
  }
  return "?";
}

long Grid::cell_count() const {
  long n = 0;
  for (const auto& b : blocks) n += b.cell_count();
  return n;
}

FaceRange whole_face(const Block& b, Side s) {
  const int d = side_dir(s);
  FaceRange r{{0, 0, 0}, b.cells};
  if (side_high(s))
    r.begin[d] = b.cells[d];
  else
    r.end[d] = 0;
  return r;
}

Side FaceRange::side(const Block& b) const {
  for (int d = 0; d < 3; ++d) {
    if (begin[d] != end[d]) continue;
    if (begin[d] == 0) return make_side(d, false);
    if (begin[d] == b.cells[d]) return make_side(d, true);
  }
  input_error("block '{}': range ({},{},{})-({},{},{}) does not lie on a block face", b.name,
              begin.i, begin.j, begin.k, end.i, end.j, end.k);
}

// ---------------------------------------------------------------------------------------------
// Topology: connection maps, face views, connection search and validation.

namespace {

int transform_dir(int t) {
  return std::abs(t) - 1;
}
int transform_sign(int t) {
  return t > 0 ? 1 : -1;
}

bool valid_transform(const std::array<int, 3>& t) {
  bool seen[3] = {false, false, false};
  for (int x : t) {
    if (x == 0 || std::abs(x) > 3 || seen[std::abs(x) - 1]) return false;
    seen[std::abs(x) - 1] = true;
  }
  return true;
}

Index3 lower(const FaceRange& r) {
  return {std::min(r.begin.i, r.end.i), std::min(r.begin.j, r.end.j), std::min(r.begin.k, r.end.k)};
}
Index3 upper(const FaceRange& r) {
  return {std::max(r.begin.i, r.end.i), std::max(r.begin.j, r.end.j), std::max(r.begin.k, r.end.k)};
}

const Vec3& node_at(const Block& b, Index3 p) {
  return b.node(p.i, p.j, p.k);
}

std::string str(Index3 p) {
  return fmt::format("({},{},{})", p.i, p.j, p.k);
}
std::string str(const FaceRange& r) {
  return str(r.begin) + "-" + str(r.end);
}
std::string str(const std::array<int, 3>& t) {
  return fmt::format("[{},{},{}]", t[0], t[1], t[2]);
}

// The first node of b with a NaN or infinite coordinate, described; empty if there is none.
// Such a node would reach the float-to-integer bucket keys of the connection search.
std::string non_finite_node(const Block& b) {
  for (int k = 0; k <= b.cells.k; ++k)
    for (int j = 0; j <= b.cells.j; ++j)
      for (int i = 0; i <= b.cells.i; ++i)
        for (int d = 0; d < 3; ++d)
          if (const real x = b.node(i, j, k)[d]; !std::isfinite(x))
            return fmt::format("node {} has {} = {}, expected a finite coordinate",
                               str(Index3{i, j, k}), "xyz"[d], x);
  return {};
}

// Sign of the normal entry of a transform: stepping out of face sa of A must step into face sb
// of B (A imax -> B imin: +, A jmin -> B jmin: -).
int normal_sign(Side sa, Side sb) {
  return (side_high(sa) ? 1 : -1) * (side_high(sb) ? -1 : 1);
}

// Why r is not a usable face range of b (empty if it is): inside the block, exactly one index
// fixed, on a block face, so it covers at least one face cell. Sets `side` when usable.
std::string range_problem(const Block& b, const FaceRange& r, Side& side) {
  const Index3 lo = lower(r), hi = upper(r);
  for (int d = 0; d < 3; ++d)
    if (lo[d] < 0 || hi[d] > b.cells[d])
      return fmt::format("range {} lies outside the block (nodes 0..{} x 0..{} x 0..{})", str(r),
                         b.cells.i, b.cells.j, b.cells.k);
  int fixed = -1, nfixed = 0;
  for (int d = 0; d < 3; ++d)
    if (lo[d] == hi[d]) ++nfixed, fixed = d;
  if (nfixed != 1)
    return fmt::format("range {} is not a face range (expected exactly one fixed index)", str(r));
  if (lo[fixed] != 0 && lo[fixed] != b.cells[fixed])
    return fmt::format("range {} lies inside the block, not on a face", str(r));
  side = make_side(fixed, lo[fixed] != 0);
  return {};
}

// One block face as a 2D array of nodes (u, v) along the tangential directions t1 < t2.
struct FaceView {
  int block = 0;
  Side side = Side::IMin;
  int dir = 0, t1 = 1, t2 = 2;
  int fixed = 0;       // node index along dir
  int nu = 0, nv = 0;  // cells along t1, t2

  Index3 node(int u, int v) const {
    Index3 p;
    p[dir] = fixed;
    p[t1] = u;
    p[t2] = v;
    return p;
  }
  int cell_id(int u, int v) const { return u + nu * v; }
  // The interior cell whose face is face cell (u, v): what a user looks for in a viewer.
  Index3 cell(int u, int v) const {
    Index3 c = node(u, v);
    if (fixed > 0) c[dir] = fixed - 1;
    return c;
  }
};

FaceView face_view(const Grid& g, int block, Side s) {
  const Block& b = g.blocks[block];
  FaceView f;
  f.block = block;
  f.side = s;
  f.dir = side_dir(s);
  f.t1 = f.dir == 0 ? 1 : 0;
  f.t2 = f.dir == 2 ? 1 : 2;
  f.fixed = side_high(s) ? b.cells[f.dir] : 0;
  f.nu = b.cells[f.t1];
  f.nv = b.cells[f.t2];
  return f;
}

// All faces, face id = 6 * block + side.
std::vector<FaceView> all_faces(const Grid& g) {
  std::vector<FaceView> faces;
  for (int b = 0; b < int(g.blocks.size()); ++b)
    for (int s = 0; s < 6; ++s) faces.push_back(face_view(g, b, static_cast<Side>(s)));
  return faces;
}

int face_id(int block, Side s) {
  return 6 * block + static_cast<int>(s);
}

template <class F>
void for_each_face_cell(const FaceView& f, const FaceRange& r, F&& fn) {
  const Index3 lo = lower(r), hi = upper(r);
  for (int v = lo[f.t2]; v < hi[f.t2]; ++v)
    for (int u = lo[f.t1]; u < hi[f.t1]; ++u) fn(u, v);
}

// ---- find_connections ------------------------------------------------------------------------

struct NodeRef {
  int face = 0, u = 0, v = 0;
};

// Face nodes sorted by coordinate bucket. Buckets are at least 2·tol wide, so every node within
// tol of a point lies in one of at most 2 buckets per axis: a query is a few binary searches.
class NodeIndex {
 public:
  NodeIndex(real tol, real extent) : h_(std::max(2 * tol, 1e-14 * extent)), tol_(tol) {}
  void add(Vec3 p, NodeRef r) { entries_.push_back({key(p), r}); }
  void finish() {
    std::sort(entries_.begin(), entries_.end(),
              [](const Entry& a, const Entry& b) { return a.key < b.key; });
  }
  // Calls fn(ref) for every node whose bucket could hold a point within tol of p.
  template <class F>
  void near(Vec3 p, F&& fn) const {
    const Key lo = key(p - Vec3{tol_, tol_, tol_}), hi = key(p + Vec3{tol_, tol_, tol_});
    for (auto x = lo[0]; x <= hi[0]; ++x)
      for (auto y = lo[1]; y <= hi[1]; ++y)
        for (auto z = lo[2]; z <= hi[2]; ++z) visit({x, y, z}, fn);
  }

 private:
  using Key = std::array<std::int64_t, 3>;
  struct Entry {
    Key key;
    NodeRef ref;
  };
  Key key(Vec3 p) const {
    return {std::int64_t(std::floor(p.x / h_)), std::int64_t(std::floor(p.y / h_)),
            std::int64_t(std::floor(p.z / h_))};
  }
  template <class F>
  void visit(const Key& k, F& fn) const {
    auto it = std::lower_bound(entries_.begin(), entries_.end(), k,
                               [](const Entry& e, const Key& key) { return e.key < key; });
    for (; it != entries_.end() && it->key == k; ++it) fn(it->ref);
  }
  real h_, tol_;
  std::vector<Entry> entries_;
};

// Per face, which face cells a patch or an existing connection already claims.
std::vector<std::vector<char>> claimed_cells(const Grid& g, const std::vector<FaceView>& faces) {
  std::vector<std::vector<char>> claimed(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    claimed[f].assign(std::size_t(faces[f].nu) * faces[f].nv, 0);
  auto claim = [&](int block, const FaceRange& r, const std::string& what) {
    if (block < 0 || block >= int(g.blocks.size()))
      input_error("find_connections: {} refers to block {} of {}", what, block, g.blocks.size());
    Side s{};
    const std::string problem = range_problem(g.blocks[block], r, s);
    if (!problem.empty())
      input_error("find_connections: block '{}' {}: {}", g.blocks[block].name, what, problem);
    const FaceView& f = faces[face_id(block, s)];
    for_each_face_cell(f, r,
                       [&](int u, int v) { claimed[face_id(block, s)][f.cell_id(u, v)] = 1; });
  };
  for (const auto& p : g.patches) claim(p.block, p.range, fmt::format("patch '{}'", p.name));
  for (const auto& c : g.connections)
    claim(c.block_a, c.range_a, fmt::format("connection '{}'", c.name));
  return claimed;
}

real coordinate_extent(const Grid& g) {
  real e = 0;
  for (const auto& b : g.blocks)
    for (const auto& p : b.nodes) e = std::max({e, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return e;
}

// Indexes the corner nodes of all unclaimed face cells.
NodeIndex index_free_nodes(const Grid& g, const std::vector<FaceView>& faces,
                           const std::vector<std::vector<char>>& claimed, real tol) {
  NodeIndex index(tol, coordinate_extent(g));
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const FaceView& f = faces[fi];
    const Block& b = g.blocks[f.block];
    auto free_cell = [&](int u, int v) {
      return u >= 0 && v >= 0 && u < f.nu && v < f.nv && !claimed[fi][f.cell_id(u, v)];
    };
    for (int v = 0; v <= f.nv; ++v)
      for (int u = 0; u <= f.nu; ++u)
        if (free_cell(u, v) || free_cell(u - 1, v) || free_cell(u, v - 1) ||
            free_cell(u - 1, v - 1))
          index.add(node_at(b, f.node(u, v)), {int(fi), u, v});
  }
  index.finish();
  return index;
}

// A face cell (u, v) of face fa that coincides with a face cell of face fb. Face nodes map as
// (u', v') = off + R (u, v), R's columns (rot[0], rot[1]) and (rot[2], rot[3]) being the images
// of A's +u and +v steps: one of the 8 signed permutations of the face plane.
struct CellMatch {
  int fa = 0, fb = 0;
  std::array<int, 4> rot{};
  int off_u = 0, off_v = 0;
  int u = 0, v = 0;

  auto group() const { return std::tie(fa, fb, rot, off_u, off_v); }
  int map_u(int a, int b) const { return off_u + rot[0] * a + rot[2] * b; }
  int map_v(int a, int b) const { return off_v + rot[1] * a + rot[3] * b; }
};

constexpr std::array<std::array<int, 4>, 8> kRotations{{{1, 0, 0, 1},
                                                        {1, 0, 0, -1},
                                                        {-1, 0, 0, 1},
                                                        {-1, 0, 0, -1},
                                                        {0, 1, 1, 0},
                                                        {0, 1, -1, 0},
                                                        {0, -1, 1, 0},
                                                        {0, -1, -1, 0}}};

struct Matcher {
  const Grid& g;
  const std::vector<FaceView>& faces;
  const std::vector<std::vector<char>>& claimed;
  const NodeIndex& index;
  real tol;

  const Vec3& at(int face, int u, int v) const {
    return node_at(g.blocks[faces[face].block], faces[face].node(u, v));
  }
  bool close(Vec3 a, Vec3 b) const { return norm(a - b) <= tol; }

  // Tries to lay face cell (u, v) of fa onto the cell of fb that has q as the image of (u, v).
  std::optional<CellMatch> try_node(int fa, int u, int v, const NodeRef& q) const {
    const FaceView& B = faces[q.face];
    for (const auto& r : kRotations) {
      const int u3 = q.u + r[0] + r[2], v3 = q.v + r[1] + r[3];
      if (u3 < 0 || v3 < 0 || u3 > B.nu || v3 > B.nv) continue;
      const int cu = std::min(q.u, u3), cv = std::min(q.v, v3);
      if (q.face == fa && cu == u && cv == v) continue;  // the cell itself
      if (claimed[q.face][B.cell_id(cu, cv)]) continue;
      if (!close(at(fa, u + 1, v), at(q.face, q.u + r[0], q.v + r[1])) ||
          !close(at(fa, u, v + 1), at(q.face, q.u + r[2], q.v + r[3])) ||
          !close(at(fa, u + 1, v + 1), at(q.face, u3, v3)))
        continue;
      CellMatch m{fa, q.face, r, 0, 0, u, v};
      m.off_u = q.u - r[0] * u - r[2] * v;
      m.off_v = q.v - r[1] * u - r[3] * v;
      return m;
    }
    return std::nullopt;
  }

  bool degenerate(int fa, int u, int v) const {
    const Vec3 &p00 = at(fa, u, v), &p10 = at(fa, u + 1, v), &p01 = at(fa, u, v + 1),
               &p11 = at(fa, u + 1, v + 1);
    return close(p00, p10) || close(p00, p01) || close(p10, p11) || close(p01, p11);
  }

  std::optional<CellMatch> match(int fa, int u, int v) const {
    // A collapsed face cell (a singular line) would match itself in several orientations.
    if (degenerate(fa, u, v)) return std::nullopt;
    const Vec3 p = at(fa, u, v);
    std::optional<CellMatch> found;
    index.near(p, [&](const NodeRef& q) {
      if (!found && close(p, at(q.face, q.u, q.v))) found = try_node(fa, u, v, q);
    });
    return found;
  }
};

// Each interface is found from both sides; keep the side with the smaller (face, cell) so that
// every interface yields one set of rectangles, then add each rectangle with its reverse.
std::vector<CellMatch> match_free_cells(const Matcher& m) {
  std::vector<CellMatch> matches;
  for (int fa = 0; fa < int(m.faces.size()); ++fa) {
    const FaceView& f = m.faces[fa];
    for (int v = 0; v < f.nv; ++v)
      for (int u = 0; u < f.nu; ++u) {
        if (m.claimed[fa][f.cell_id(u, v)]) continue;
        const auto c = m.match(fa, u, v);
        if (!c) continue;
        const FaceView& B = m.faces[c->fb];
        const int bu = std::min(c->map_u(u, v), c->map_u(u + 1, v + 1));
        const int bv = std::min(c->map_v(u, v), c->map_v(u + 1, v + 1));
        if (std::pair(fa, f.cell_id(u, v)) < std::pair(c->fb, B.cell_id(bu, bv)))
          matches.push_back(*c);
      }
  }
  return matches;
}

struct Rect {
  int u0, v0, u1, v1;  // node range
};

// Greedy cover of a set of face cells (sorted by v, then u) by maximal row-first rectangles.
std::vector<Rect> rectangles(const std::vector<CellMatch>& cells, std::size_t first,
                             std::size_t last) {
  int umin = cells[first].u, umax = umin, vmin = cells[first].v, vmax = vmin;
  for (std::size_t n = first; n < last; ++n) {
    umin = std::min(umin, cells[n].u), umax = std::max(umax, cells[n].u);
    vmin = std::min(vmin, cells[n].v), vmax = std::max(vmax, cells[n].v);
  }
  const int w = umax - umin + 1;
  std::vector<char> state(std::size_t(w) * (vmax - vmin + 1), 0);  // 0 out, 1 free, 2 used
  auto at = [&](int u, int v) -> char& { return state[(u - umin) + std::size_t(w) * (v - vmin)]; };
  for (std::size_t n = first; n < last; ++n) at(cells[n].u, cells[n].v) = 1;
  std::vector<Rect> rects;
  for (std::size_t n = first; n < last; ++n) {
    const int u0 = cells[n].u, v0 = cells[n].v;
    if (at(u0, v0) != 1) continue;
    int u1 = u0, v1 = v0;
    while (u1 < umax && at(u1 + 1, v0) == 1) ++u1;
    auto row_free = [&](int v) {
      for (int u = u0; u <= u1; ++u)
        if (at(u, v) != 1) return false;
      return true;
    };
    while (v1 < vmax && row_free(v1 + 1)) ++v1;
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) at(u, v) = 2;
    rects.push_back({u0, v0, u1 + 1, v1 + 1});
  }
  return rects;
}

Connection make_connection(const std::vector<FaceView>& faces, const CellMatch& m, const Rect& r) {
  const FaceView &A = faces[m.fa], &B = faces[m.fb];
  Connection c;
  c.block_a = A.block;
  c.block_b = B.block;
  c.range_a = {A.node(r.u0, r.v0), A.node(r.u1, r.v1)};
  c.range_b = {B.node(m.map_u(r.u0, r.v0), m.map_v(r.u0, r.v0)),
               B.node(m.map_u(r.u1, r.v1), m.map_v(r.u1, r.v1))};
  // A step (du, dv) on B's face runs along t1 if du != 0, else along t2.
  auto image = [&](int du, int dv) { return (du + dv) * (1 + (du != 0 ? B.t1 : B.t2)); };
  c.transform[A.t1] = image(m.rot[0], m.rot[1]);
  c.transform[A.t2] = image(m.rot[2], m.rot[3]);
  c.transform[A.dir] = normal_sign(A.side, B.side) * (1 + B.dir);
  return c;
}

void name_connection(Grid& g, Connection& c) {
  int n = 1;
  for (const auto& other : g.connections) n += other.block_a == c.block_a;
  c.name = fmt::format("{}_{}_{}", g.blocks[c.block_a].name,
                       side_name(c.range_a.side(g.blocks[c.block_a])), n);
}

}  // namespace

Index3 map_node(const Connection& c, Index3 a) {
  SG_ASSERT(valid_transform(c.transform));
  Index3 b = c.range_b.begin;
  for (int d = 0; d < 3; ++d) {
    const int t = c.transform[d];
    b[transform_dir(t)] += transform_sign(t) * (a[d] - c.range_a.begin[d]);
  }
  return b;
}

Connection reverse_connection(const Connection& c) {
  SG_ASSERT(valid_transform(c.transform));
  Connection r;
  r.block_a = c.block_b;
  r.block_b = c.block_a;
  r.name = c.name;
  for (int d = 0; d < 3; ++d) {
    const int t = c.transform[d];
    r.transform[transform_dir(t)] = transform_sign(t) * (d + 1);
  }
  // The inverse map anchored at the pair (b_begin, a_begin), evaluated at r's ascending corners.
  Connection inverse = r;
  inverse.range_a.begin = c.range_b.begin;
  inverse.range_b.begin = c.range_a.begin;
  r.range_a = {lower(c.range_b), upper(c.range_b)};
  r.range_b = {map_node(inverse, r.range_a.begin), map_node(inverse, r.range_a.end)};
  return r;
}

void find_connections(Grid& g, real tol) {
  for (const auto& b : g.blocks)
    if (const std::string bad = non_finite_node(b); !bad.empty())
      input_error("find_connections: block '{}': {}", b.name, bad);
  const std::vector<FaceView> faces = all_faces(g);
  const auto claimed = claimed_cells(g, faces);
  const NodeIndex index = index_free_nodes(g, faces, claimed, tol);
  std::vector<CellMatch> matches = match_free_cells(Matcher{g, faces, claimed, index, tol});
  std::sort(matches.begin(), matches.end(), [](const CellMatch& a, const CellMatch& b) {
    return std::tuple_cat(a.group(), std::tie(a.v, a.u)) <
           std::tuple_cat(b.group(), std::tie(b.v, b.u));
  });
  for (std::size_t first = 0, last = 0; first < matches.size(); first = last) {
    while (last < matches.size() && matches[last].group() == matches[first].group()) ++last;
    for (const Rect& r : rectangles(matches, first, last)) {
      Connection c = make_connection(faces, matches[first], r);
      Connection back = reverse_connection(c);
      name_connection(g, c);
      g.connections.push_back(c);
      name_connection(g, back);
      g.connections.push_back(back);
    }
  }
}

// ---- validate_topology -----------------------------------------------------------------------

namespace {

// Mapped nodes must agree to this fraction of the local cell size: far below any geometric
// effect on the fluxes, far above the round-off of coordinates written once per block.
constexpr real kCoincidenceTolerance = 1e-4;

struct Validator {
  const Grid& g;
  const std::string& source;

  const Block& block(int b) const { return g.blocks[b]; }

  void check_blocks() const {
    for (const auto& b : g.blocks) {
      if (b.cells.i < 1 || b.cells.j < 1 || b.cells.k < 1)
        input_error("{}: block '{}': {} x {} x {} cells, expected at least one per direction",
                    source, b.name, b.cells.i, b.cells.j, b.cells.k);
      const auto n = std::size_t(b.cells.i + 1) * (b.cells.j + 1) * (b.cells.k + 1);
      if (b.nodes.size() != n)
        input_error("{}: block '{}': {} nodes stored, expected {}", source, b.name, b.nodes.size(),
                    n);
      if (const std::string bad = non_finite_node(b); !bad.empty())
        input_error("{}: block '{}': {}", source, b.name, bad);
    }
  }

  Side checked_side(int b, const FaceRange& r, const std::string& what) const {
    if (b < 0 || b >= int(g.blocks.size()))
      input_error("{}: {} refers to block {}, but the grid has {} blocks", source, what, b,
                  g.blocks.size());
    Side s{};
    const std::string problem = range_problem(block(b), r, s);
    if (!problem.empty())
      input_error("{}: block '{}' {}: {}", source, block(b).name, what, problem);
    return s;
  }

  std::string label(const Connection& c) const {
    return fmt::format("connection '{}' (block '{}' {} -> block '{}' {})", c.name,
                       block(c.block_a).name, side_name(c.range_a.side(block(c.block_a))),
                       block(c.block_b).name, side_name(c.range_b.side(block(c.block_b))));
  }

  void check_patches() const {
    for (const auto& p : g.patches)
      checked_side(p.block, p.range, fmt::format("patch '{}'", p.name));
  }

  void check_connection(const Connection& c) const {
    const std::string what = fmt::format("connection '{}'", c.name);
    const Side sa = checked_side(c.block_a, c.range_a, what);
    const Side sb = checked_side(c.block_b, c.range_b, what + " (donor range)");
    if (!valid_transform(c.transform))
      input_error("{}: {}: transform {} is not a signed permutation of 1,2,3", source, label(c),
                  str(c.transform));
    const int t = c.transform[side_dir(sa)];
    const int expected = normal_sign(sa, sb) * (1 + side_dir(sb));
    if (t != expected)
      input_error(
          "{}: {}: transform {} maps the face normal to {}, expected {} (out of one block "
          "is into the other)",
          source, label(c), str(c.transform), t, expected);
    const Index3 end = map_node(c, c.range_a.end);
    if (!(end == c.range_b.end))
      input_error(
          "{}: {}: donor range {} does not match range {} under transform {}, expected "
          "donor end {}",
          source, label(c), str(c.range_b), str(c.range_a), str(c.transform), str(end));
  }

  bool is_reverse(const Connection& c, const Connection& r) const {
    if (r.block_a != c.block_b || r.block_b != c.block_a) return false;
    if (!(lower(r.range_a) == lower(c.range_b)) || !(upper(r.range_a) == upper(c.range_b)))
      return false;
    const Connection expected = reverse_connection(c);
    return r.transform == expected.transform &&
           map_node(r, r.range_a.begin) == expected.range_b.begin;
  }

  void check_reverses() const {
    for (const auto& c : g.connections) {
      const bool found = std::any_of(g.connections.begin(), g.connections.end(),
                                     [&](const Connection& r) { return is_reverse(c, r); });
      if (!found) {
        const Connection r = reverse_connection(c);
        input_error(
            "{}: {}: no reverse connection, expected one from block '{}' nodes {} to "
            "block '{}' nodes {} with transform {}",
            source, label(c), block(r.block_a).name, str(r.range_a), block(r.block_b).name,
            str(r.range_b), str(r.transform));
      }
    }
  }

  // Shortest non-degenerate grid edge at node p: the scale a node mismatch is judged against.
  static real local_size(const Block& b, Index3 p) {
    real h = std::numeric_limits<real>::max();
    for (int d = 0; d < 3; ++d)
      for (int step : {-1, 1}) {
        Index3 q = p;
        q[d] += step;
        if (q[d] < 0 || q[d] > b.cells[d]) continue;
        const real e = norm(node_at(b, q) - node_at(b, p));
        if (e > 0) h = std::min(h, e);
      }
    return h == std::numeric_limits<real>::max() ? 0 : h;
  }

  void check_coincidence(const Connection& c) const {
    const Block &a = block(c.block_a), &b = block(c.block_b);
    const Index3 lo = lower(c.range_a), hi = upper(c.range_a);
    for (int k = lo.k; k <= hi.k; ++k)
      for (int j = lo.j; j <= hi.j; ++j)
        for (int i = lo.i; i <= hi.i; ++i) {
          const Index3 pa{i, j, k}, pb = map_node(c, pa);
          const Vec3 xa = node_at(a, pa);
          const real dist = norm(xa - node_at(b, pb));
          const real h = local_size(a, pa);
          const real allowed = kCoincidenceTolerance * h + 1e-14 * norm(xa);
          if (dist > allowed)
            input_error(
                "{}: {}: node {} of block '{}' and node {} of block '{}' are {:.3g} "
                "apart, expected coincident (within {:g} of the local cell size {:.3g})",
                source, label(c), str(pa), a.name, str(pb), b.name, dist, kCoincidenceTolerance, h);
        }
  }

  void check_coverage() const {
    const std::vector<FaceView> faces = all_faces(g);
    std::vector<std::vector<int>> owner(faces.size());
    for (std::size_t f = 0; f < faces.size(); ++f)
      owner[f].assign(std::size_t(faces[f].nu) * faces[f].nv, -1);
    const int npatch = int(g.patches.size());
    auto owner_label = [&](int o) {
      if (o < npatch)
        return fmt::format("patch '{}' ({})", g.patches[o].name, bc_name(g.patches[o].type));
      return fmt::format("connection '{}'", g.connections[o - npatch].name);
    };
    auto claim = [&](int b, const FaceRange& r, int who) {
      const int fi = face_id(b, r.side(block(b)));
      const FaceView& f = faces[fi];
      for_each_face_cell(f, r, [&](int u, int v) {
        int& o = owner[fi][f.cell_id(u, v)];
        if (o >= 0)
          input_error(
              "{}: block '{}' face {}: the face of cell {} is covered by {} and by {}, "
              "expected exactly one patch or connection",
              source, block(b).name, side_name(f.side), str(f.cell(u, v)), owner_label(o),
              owner_label(who));
        o = who;
      });
    };
    for (int p = 0; p < npatch; ++p) claim(g.patches[p].block, g.patches[p].range, p);
    for (int c = 0; c < int(g.connections.size()); ++c)
      claim(g.connections[c].block_a, g.connections[c].range_a, npatch + c);
    for (std::size_t fi = 0; fi < faces.size(); ++fi) {
      const FaceView& f = faces[fi];
      for (int v = 0; v < f.nv; ++v)
        for (int u = 0; u < f.nu; ++u)
          if (owner[fi][f.cell_id(u, v)] < 0)
            input_error(
                "{}: block '{}' face {}: the face of cell {} is not covered, expected a "
                "boundary patch or connection",
                source, block(f.block).name, side_name(f.side), str(f.cell(u, v)));
    }
  }
};

}  // namespace

void validate_topology(const Grid& g, const std::string& source) {
  const Validator v{g, source};
  v.check_blocks();
  v.check_patches();
  for (const auto& c : g.connections) v.check_connection(c);
  // Reverses before coincidence and coverage: a missing reverse otherwise shows up as a hole.
  v.check_reverses();
  for (const auto& c : g.connections) v.check_coincidence(c);
  v.check_coverage();
}

}  // namespace sg
