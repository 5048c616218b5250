// The spatial operator on grids built here: free-stream preservation on a perturbed curvilinear
// multi-block grid with connections, one BC giving identical results on all six faces, a 2D slab
// giving the same residual whichever index direction is the thin one, and the same bits for any
// number of threads.
#include <gtest/gtest.h>

#include <array>

#include "../support/grids.hpp"
#include "solver/operator.hpp"

using namespace sg;
using namespace sg::testing;

namespace {

FlowParams params(DissipationParams::Kind kind, real alpha = 3.0) {
  FlowParams fp;
  fp.inf = freestream(0.7, alpha, 2.0, fp.gas);
  fp.diss.kind = kind;
  return fp;
}

// Two curved, randomly perturbed blocks: block 0 covers s in [0, ½], block 1 s in [½, 1],
// joined by a connection on the shared face (both sides), far field elsewhere.
Grid two_block_grid() {
  return split_pair({8, 7, 6}, curved_map, 0.2, 11);
}

}  // namespace

TEST(Operator, FreeStreamPreservedOnPerturbedMultiBlockGrid) {
  const Grid g = two_block_grid();
  for (auto kind : {DissipationParams::Kind::Scalar, DissipationParams::Kind::Matrix}) {
    const FlowParams fp = params(kind);
    Level lv = make_fine_level(g, "test", fp.inf, fp.gas);
    for (const auto& b : lv.blocks) EXPECT_LT(max_closure_error(b.geo), 1e-13);
    evaluate(lv, fp);
    real worst = 0;
    for (std::size_t ib = 0; ib < lv.blocks.size(); ++ib) {
      const FlowBlock& b = lv.blocks[ib];
      const OperatorWork& o = lv.op[ib];
      const Layout& L = b.lay();
      for (int k = 0; k < L.n.k; ++k)
        for (int j = 0; j < L.n.j; ++j)
          for (int i = 0; i < L.n.i; ++i) {
            const long c = L.idx(i, j, k);
            for (int q = 0; q < NVAR; ++q)
              worst = std::max(worst, std::abs(o.Rc.c[q][c] - o.Rd.c[q][c]) / b.geo.vol[c]);
          }
    }
    EXPECT_LE(worst, 1e-12);
  }
}

TEST(Operator, ConnectionGhostsCopyNeighbourCells) {
  const Grid g = two_block_grid();
  const FlowParams fp = params(DissipationParams::Kind::Matrix);
  Level lv = make_fine_level(g, "test", fp.inf, fp.gas);
  // A state that differs per cell: ρ = 1 + flat index / 1e4 of the owning block.
  for (int b = 0; b < 2; ++b) {
    const Layout& L = lv.blocks[b].lay();
    for (int k = 0; k < L.n.k; ++k)
      for (int j = 0; j < L.n.j; ++j)
        for (int i = 0; i < L.n.i; ++i)
          lv.blocks[b].W.c[0][L.idx(i, j, k)] = 1 + b + 1e-3 * i + 1e-5 * j;
  }
  fill_ghosts(lv, fp);
  const Layout& L = lv.blocks[0].lay();
  // Ghost (nA + g − 1) of block 0 is cell g − 1 of block 1.
  for (int g2 = 0; g2 < NG; ++g2)
    EXPECT_EQ(lv.blocks[0].W.c[0][L.idx(L.n.i + g2, 3, 2)], lv.blocks[1].W.c[0][L.idx(g2, 3, 2)]);
  EXPECT_EQ(lv.blocks[1].W.c[0][L.idx(-1, 4, 1)], lv.blocks[0].W.c[0][L.idx(L.n.i - 1, 4, 1)]);
  EXPECT_EQ(lv.blocks[1].W.c[0][L.idx(-2, 4, 1)], lv.blocks[0].W.c[0][L.idx(L.n.i - 2, 4, 1)]);
}

namespace {

// A proper rotation of index space: new direction perm[e] with sign sgn[e] for old direction e.
struct IndexRotation {
  std::array<int, 3> perm, sgn;
};

std::vector<IndexRotation> proper_rotations() {
  std::vector<IndexRotation> r;
  const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  for (int p = 0; p < 6; ++p)
    for (int s = 0; s < 8; ++s) {
      IndexRotation q;
      for (int e = 0; e < 3; ++e) {
        q.perm[e] = perms[p][e];
        q.sgn[e] = (s >> e) & 1 ? -1 : 1;
      }
      const int parity = p < 3 ? 1 : -1;
      if (parity * q.sgn[0] * q.sgn[1] * q.sgn[2] == 1) r.push_back(q);
    }
  return r;
}

Index3 rotate_index(const IndexRotation& q, Index3 old, Index3 count) {
  Index3 n;
  for (int e = 0; e < 3; ++e) n[q.perm[e]] = q.sgn[e] > 0 ? old[e] : count[e] - 1 - old[e];
  return n;
}

Block rotate_block(const Block& b, const IndexRotation& q) {
  Block r;
  r.name = b.name;
  for (int e = 0; e < 3; ++e) r.cells[q.perm[e]] = b.cells[e];
  r.nodes.resize(b.nodes.size());
  const Index3 nn = b.node_dims();
  for (int k = 0; k < nn.k; ++k)
    for (int j = 0; j < nn.j; ++j)
      for (int i = 0; i < nn.i; ++i) {
        const Index3 t = rotate_index(q, {i, j, k}, nn);
        r.node(t.i, t.j, t.k) = b.node(i, j, k);
      }
  return r;
}

Side rotate_side(const IndexRotation& q, Side s) {
  const int e = side_dir(s);
  return make_side(q.perm[e], side_high(s) != (q.sgn[e] < 0));
}

State smooth_state(Vec3 x, const Gas& gas) {
  Primitive p;
  p.rho = 1 + 0.1 * std::sin(2 * x.x + x.y);
  p.q = {0.6 + 0.1 * x.y, 0.1 * std::cos(3 * x.z), -0.05 + 0.1 * x.x * x.y};
  p.p = 0.7 + 0.05 * std::cos(x.x + 2 * x.z);
  return to_conservative(p, gas);
}

// The grid `base` (one block) with its block and patches rotated by q, from the smooth state at
// the cell centres: the residual Rc − Rd of every cell of `base`, in base's cell order, and the
// rotated block's active directions.
struct RotatedResidual {
  std::vector<State> r;
  std::array<bool, 3> active;
};

RotatedResidual rotated_residual(const Grid& base, const IndexRotation& q, const FlowParams& fp) {
  const Block& b0 = base.blocks[0];
  Grid g;
  g.blocks.push_back(rotate_block(b0, q));
  for (const auto& p : base.patches)
    g.patches.push_back(
        {0, whole_face(g.blocks[0], rotate_side(q, p.range.side(b0))), p.type, p.name});
  Level lv = make_fine_level(g, "test", fp.inf, fp.gas);
  FlowBlock& b = lv.blocks[0];
  const Layout& L = b.lay();
  for (int k = 0; k < L.n.k; ++k)
    for (int j = 0; j < L.n.j; ++j)
      for (int i = 0; i < L.n.i; ++i)
        b.W.set(L.idx(i, j, k), smooth_state(b.geo.centre[b.interior_index(i, j, k)], fp.gas));
  evaluate(lv, fp);
  RotatedResidual out{{}, b.geo.active};
  for (int k = 0; k < b0.cells.k; ++k)
    for (int j = 0; j < b0.cells.j; ++j)
      for (int i = 0; i < b0.cells.i; ++i) {
        const long c = L.idx(rotate_index(q, {i, j, k}, b0.cells));
        out.r.push_back(lv.op[0].Rc.at(c) - lv.op[0].Rd.at(c));
      }
  return out;
}

// Every result equal to the first, cell by cell, to round-off.
void expect_all_equal(const std::vector<std::vector<State>>& results, const char* what) {
  for (std::size_t t = 1; t < results.size(); ++t)
    for (std::size_t c = 0; c < results[0].size(); ++c)
      for (int v = 0; v < NVAR; ++v)
        EXPECT_NEAR(results[t][c][v], results[0][c][v], 1e-13) << what << " " << t << " cell " << c;
}

}  // namespace

TEST(Operator, BoundaryConditionIdenticalOnAllSixFaces) {
  Grid base;
  base.blocks.push_back(mapped_block({6, 5, 4}, curved_map, "b"));
  perturb(base.blocks[0], 0.15, 7);
  const auto rots = proper_rotations();
  ASSERT_EQ(rots.size(), 24u);
  for (BcType wall : {BcType::Wall, BcType::Farfield}) {
    // The BC under test on j = 0, far field elsewhere; rotated onto each of the six faces.
    base.patches.clear();
    for (int s = 0; s < 6; ++s)
      base.patches.push_back({0, whole_face(base.blocks[0], Side(s)),
                              Side(s) == Side::JMin ? wall : BcType::Farfield, "p"});
    const FlowParams fp = params(DissipationParams::Kind::Matrix);
    std::vector<std::vector<State>> results;  // per face the residual of every original cell
    std::array<bool, 6> seen{};
    for (const auto& q : rots) {
      const Side target = rotate_side(q, Side::JMin);
      if (seen[int(target)]) continue;
      seen[int(target)] = true;
      results.push_back(rotated_residual(base, q, fp).r);
    }
    ASSERT_EQ(results.size(), 6u);
    expect_all_equal(results, "face");
  }
}

// A 2D slab (one cell between two symmetry planes) gives the same residual whichever index
// direction is the thin one: the residual marches skip the inactive direction, be it i, j or k.
TEST(Operator, SlabSameWhicheverDirectionIsInactive) {
  const Grid base = bump_channel(12, 6);
  for (auto kind : {DissipationParams::Kind::Scalar, DissipationParams::Kind::Matrix}) {
    const FlowParams fp = params(kind, 1.0);
    std::vector<std::vector<State>> results;  // per thin direction the residual of every cell
    std::array<bool, 3> seen{};
    for (const auto& q : proper_rotations()) {
      const int thin = q.perm[2];
      if (seen[thin]) continue;
      seen[thin] = true;
      const RotatedResidual rr = rotated_residual(base, q, fp);
      for (int d = 0; d < 3; ++d) EXPECT_EQ(rr.active[d], d != thin);
      results.push_back(rr.r);
    }
    ASSERT_EQ(results.size(), 3u);
    expect_all_equal(results, "thin direction");
  }
}

// The residual of a block large enough to be split between threads (more than
// par::kMinParallelPoints cells) is the same to the last bit with 1 to 4 threads: the march splits
// the k planes into one run per thread and recomputes the k faces under each run's first plane,
// and a block of fewer than 8 planes is split along i as well. Both dissipations, and β < 1 (the
// dissipation blended on the last direction).
TEST(Operator, ResidualSameBitsForAnyThreadCount) {
  const int threads_before = par::threads();
  for (const Index3 n : {Index3{24, 20, 18}, Index3{80, 16, 4}}) {
    Grid g;
    g.blocks.push_back(mapped_block(n, curved_map));
    perturb(g.blocks[0], 0.2, 5);
    all_faces(g, 0, BcType::Farfield);
    g.patches[0].type = BcType::Wall;
    for (auto kind : {DissipationParams::Kind::Scalar, DissipationParams::Kind::Matrix})
      for (real beta : {1.0, 0.56}) {
        const FlowParams fp = params(kind);
        std::vector<std::array<Field, 2>> results;
        for (int threads = 1; threads <= 4; ++threads) {
          par::set_threads(threads);
          Level lv = make_fine_level(g, "test", fp.inf, fp.gas);
          FlowBlock& b = lv.blocks[0];
          const Layout& L = b.lay();
          // A smooth non-uniform state, so that the pressure switch and the limiters act.
          for (int k = 0; k < L.n.k; ++k)
            for (int j = 0; j < L.n.j; ++j)
              for (int i = 0; i < L.n.i; ++i) {
                const long c = L.idx(i, j, k);
                const real f = 1 + 0.2 * std::sin(0.7 * i + 0.3 * j) * std::cos(0.5 * k - 0.2 * i);
                Primitive s = fp.inf;
                s.rho *= f;
                s.p *= f * f;
                s.q.y += 0.1 * (f - 1);
                b.W.set(c, to_conservative(s, fp.gas));
              }
          Field& Rd = lv.op[0].Rd;
          for (int q = 0; q < NVAR; ++q) std::fill(Rd.c[q].begin(), Rd.c[q].end(), 0.25);
          evaluate(lv, fp, {.beta = beta});
          results.push_back({lv.op[0].Rc, Rd});
        }
        for (std::size_t t = 1; t < results.size(); ++t)
          for (int part = 0; part < 2; ++part)
            for (int q = 0; q < NVAR; ++q)
              EXPECT_TRUE(results[t][part].c[q] == results[0][part].c[q])
                  << n.i << "x" << n.j << "x" << n.k << ", " << t + 1 << " threads, "
                  << (part ? "Rd" : "Rc") << " component " << q << ", beta " << beta;
      }
  }
  par::set_threads(threads_before);
}
