// The checkpoint file: a bit-exact round trip of every field, and one-line errors naming the file
// for a missing, foreign, truncated, damaged, other-version or mismatched checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "../support/grids.hpp"
#include "../support/scratch.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "solver/multigrid.hpp"

using namespace sg;
using sg::testing::error_of;

namespace {

// Exactly representable values from a counter (no <random> distribution: the stored fixture must
// come out the same with any standard library).
class Values {
 public:
  real next() {
    ++n_;
    return real((n_ * 37) % 101 - 50) / 16 + std::ldexp(real(n_), -30);
  }
  std::vector<real> reals(std::size_t n) {
    std::vector<real> v(n);
    for (real& x : v) x = next();
    return v;
  }
  Field field(std::size_t n) {
    Field f;
    for (auto& a : f.c) a = reals(n);
    return f;
  }
  Vec3 vec() { return {next(), next(), next()}; }
  Forces forces() {
    Forces f;
    f.force = vec();
    f.moment = vec();
    f.CL = next(), f.CD = next(), f.CY = next(), f.CM = next();
    return f;
  }

 private:
  long n_ = 0;
};

// A checkpoint with every field set (none at its default), for blocks of `cells` whose arrays
// hold `size` values each (a level's layout, or any for a file that is only read back).
Checkpoint sample(const std::vector<Index3>& cells, const std::vector<std::size_t>& size,
                  bool unsteady) {
  Values u;
  Checkpoint ck;
  ck.settings = "flow.mach = 0.8\ngrid.ni = 64\n";
  ck.grid_hash = 0x0123456789abcdefull;
  for (std::size_t ib = 0; ib < cells.size(); ++ib) {
    ck.cells.push_back(cells[ib]);
    ck.W.push_back(u.field(size[ib]));
  }
  ck.circulation = u.next();
  for (int n = 1; n <= 5; ++n)
    ck.steady.history.push_back({n, u.next(), u.next(), u.forces(), u.next()});
  ck.steady.cycles = 5;
  ck.steady.drop = u.next();
  ck.steady.seconds = u.next();
  ck.steady.first_residual = u.next();
  ck.steady.converged = true;
  ck.unsteady = unsteady;
  if (!unsteady) return ck;
  UnsteadyState& s = ck.state;
  s.step = 3;
  for (std::size_t ib = 0; ib < cells.size(); ++ib) {
    const std::size_t n = size[ib];
    s.Wn.push_back(u.field(n));
    s.Wnm1.push_back(u.field(n));
    s.Vn.push_back(u.reals(n));
    s.Vnm1.push_back(u.reals(n));
    s.dV.push_back({u.reals(n + 1), u.reals(n + 2), u.reals(1)});
    const Index3 c = cells[ib];
    std::vector<Vec3> nodes(std::size_t(c.i + 1) * (c.j + 1) * (c.k + 1));
    for (Vec3& x : nodes) x = u.vec();
    s.nodes.push_back(nodes);
  }
  for (int n = 1; n <= 3; ++n) {
    StepRecord r;
    r.step = n;
    r.time = u.next(), r.alpha_deg = u.next(), r.plunge = u.next();
    r.forces = u.forces();
    r.inner = 10 + n;
    r.inner_drop = u.next();
    r.seconds = u.next();
    r.structure = u.reals(n + 1);
    s.steps.push_back(r);
  }
  s.periods = 1;
  s.periodic = true;
  for (int p = 0; p < 4; ++p)
    s.harmonics.points.push_back({u.vec(), u.vec(), u.next(), p % 2 ? "airfoil" : "flap"});
  s.harmonics.mean = u.reals(4);
  s.harmonics.re = u.reals(4);
  s.harmonics.im = u.reals(4);
  s.sum_mean = u.reals(4);
  s.sum_re = u.reals(4);
  s.sum_im = u.reals(4);
  s.structure = u.reals(9);  // CoupledStructure::save(): the version-2 field
  return ck;
}

Checkpoint sample(const Level& fine, bool unsteady) {
  std::vector<Index3> cells;
  std::vector<std::size_t> size;
  for (const auto& b : fine.blocks) {
    cells.push_back(b.lay().n);
    size.push_back(b.W.c[0].size());
  }
  return sample(cells, size, unsteady);
}

// The stored fixture: two small blocks, unsteady, every field set.
Checkpoint fixture_sample() {
  return sample({{2, 2, 1}, {1, 2, 1}}, {4, 3}, true);
}

class CheckpointFile : public sg::testing::ScratchDirTest {
 protected:
  std::string bytes(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }
  void put(const std::string& p, const std::string& b) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << b;
  }
};

bool same(real a, real b) {
  return std::memcmp(&a, &b, sizeof(real)) == 0;
}
bool same(const std::vector<real>& a, const std::vector<real>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(real)) == 0);
}
bool same(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
}
bool same(const Field& a, const Field& b) {
  for (int q = 0; q < NVAR; ++q)
    if (!same(a.c[q], b.c[q])) return false;
  return true;
}
bool same(const Forces& a, const Forces& b) {
  return std::memcmp(&a, &b, sizeof(Forces)) == 0;
}

// Every field of two checkpoints, bit for bit.
void expect_same(const Checkpoint& r, const Checkpoint& ck) {
  EXPECT_EQ(r.settings, ck.settings);
  EXPECT_EQ(r.grid_hash, ck.grid_hash);
  ASSERT_EQ(r.cells.size(), ck.cells.size());
  ASSERT_EQ(r.W.size(), ck.W.size());
  for (std::size_t ib = 0; ib < ck.W.size(); ++ib) {
    EXPECT_TRUE(same(r.W[ib], ck.W[ib])) << "W of block " << ib;
    EXPECT_TRUE(r.cells[ib] == ck.cells[ib]) << "cells of block " << ib;
  }
  EXPECT_TRUE(same(r.circulation, ck.circulation));
  const SteadyResult &rs = r.steady, &cs = ck.steady;
  ASSERT_EQ(rs.history.size(), cs.history.size());
  for (std::size_t n = 0; n < cs.history.size(); ++n) {
    const CycleRecord &a = rs.history[n], &b = cs.history[n];
    EXPECT_EQ(a.cycle, b.cycle);
    EXPECT_TRUE(same(a.residual, b.residual) && same(a.drop, b.drop) &&
                same(a.seconds, b.seconds) && same(a.forces, b.forces))
        << "steady cycle record " << n;
  }
  EXPECT_EQ(rs.converged, cs.converged);
  EXPECT_EQ(rs.cycles, cs.cycles);
  EXPECT_TRUE(same(rs.drop, cs.drop) && same(rs.seconds, cs.seconds) &&
              same(rs.first_residual, cs.first_residual));
  ASSERT_EQ(r.unsteady, ck.unsteady);
  if (!ck.unsteady) return;
  const UnsteadyState &a = r.state, &b = ck.state;
  EXPECT_EQ(a.step, b.step);
  ASSERT_EQ(a.Wn.size(), b.Wn.size());
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t ib = 0; ib < b.Wn.size(); ++ib) {
    EXPECT_TRUE(same(a.Wn[ib], b.Wn[ib]) && same(a.Wnm1[ib], b.Wnm1[ib])) << ib;
    EXPECT_TRUE(same(a.Vn[ib], b.Vn[ib]) && same(a.Vnm1[ib], b.Vnm1[ib])) << ib;
    for (int d = 0; d < 3; ++d) EXPECT_TRUE(same(a.dV[ib][d], b.dV[ib][d])) << ib << " " << d;
  }
  for (std::size_t ib = 0; ib < b.nodes.size(); ++ib) EXPECT_TRUE(same(a.nodes[ib], b.nodes[ib]));
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t n = 0; n < b.steps.size(); ++n) {
    const StepRecord &x = a.steps[n], &y = b.steps[n];
    EXPECT_EQ(x.step, y.step);
    EXPECT_EQ(x.inner, y.inner);
    EXPECT_TRUE(same(x.time, y.time) && same(x.alpha_deg, y.alpha_deg) &&
                same(x.plunge, y.plunge) && same(x.inner_drop, y.inner_drop) &&
                same(x.seconds, y.seconds) && same(x.forces, y.forces) &&
                same(x.structure, y.structure))
        << "step record " << n;
  }
  EXPECT_EQ(a.periods, b.periods);
  EXPECT_EQ(a.periodic, b.periodic);
  ASSERT_EQ(a.harmonics.points.size(), b.harmonics.points.size());
  for (std::size_t n = 0; n < b.harmonics.points.size(); ++n) {
    const SurfacePoint &x = a.harmonics.points[n], &y = b.harmonics.points[n];
    EXPECT_TRUE(same(std::vector<Vec3>{x.x, x.normal}, std::vector<Vec3>{y.x, y.normal}) &&
                same(x.cp, y.cp))
        << "point " << n;
    EXPECT_EQ(x.patch, y.patch);
  }
  EXPECT_TRUE(same(a.harmonics.mean, b.harmonics.mean) && same(a.harmonics.re, b.harmonics.re) &&
              same(a.harmonics.im, b.harmonics.im));
  EXPECT_TRUE(same(a.sum_mean, b.sum_mean) && same(a.sum_re, b.sum_re) && same(a.sum_im, b.sum_im));
  EXPECT_FALSE(b.structure.empty());
  EXPECT_TRUE(same(a.structure, b.structure));
}

Multigrid small_multigrid() {
  static const Grid g = sg::testing::bump_channel(16, 8, 0.1);
  FlowParams fp;
  fp.inf = freestream(0.5, 0, 0, fp.gas);
  return Multigrid(g, "bump", fp, RkParams{}, {1, 2});
}

}  // namespace

TEST_F(CheckpointFile, RoundTripIsBitExact) {
  Multigrid mg = small_multigrid();
  for (bool unsteady : {false, true}) {
    const Checkpoint ck = sample(mg.fine(), unsteady);
    write_checkpoint(path("checkpoint.bin"), ck);
    const Checkpoint r = read_checkpoint(path("checkpoint.bin"));
    expect_same(r, ck);
    // It fits the level it was made for.
    check_checkpoint(r, path("checkpoint.bin"), ck.settings, ck.grid_hash, mg.fine());
  }
}

// tests/fixtures/checkpoint_v2.bin was written by write_checkpoint(fixture_sample()) at format
// version 2 (set SG_WRITE_CHECKPOINT_FIXTURE=<file> to write it again). A change of the layout
// without a new version fails here; a new version needs a new fixture, and so a decision on
// what becomes of the old files.
TEST_F(CheckpointFile, StoredFixtureReadsAndWritesTheSameBytes) {
  if (const char* out = std::getenv("SG_WRITE_CHECKPOINT_FIXTURE"))
    write_checkpoint(out, fixture_sample());
  const std::string stored = STILLGRID_SOURCE_DIR "/tests/fixtures/checkpoint_v2.bin";
  ASSERT_EQ(kCheckpointVersion, 2u)
      << "a new checkpoint version: store a fixture for it beside " << stored;
  expect_same(read_checkpoint(stored), fixture_sample());
  write_checkpoint(path("checkpoint.bin"), fixture_sample());
  EXPECT_TRUE(bytes(path("checkpoint.bin")) == bytes(stored))
      << "write_checkpoint no longer writes the stored version-2 bytes";
}

TEST_F(CheckpointFile, DamagedFilesNameTheFileAndTheFault) {
  Multigrid mg = small_multigrid();
  const std::string p = path("checkpoint.bin");
  EXPECT_EQ(error_of([&] { read_checkpoint(p); }),
            p + ": no checkpoint to restart from (no such file)");
  write_checkpoint(p, sample(mg.fine(), false));
  const std::string good = bytes(p);

  put(p, "name = \"x\"\n");
  EXPECT_EQ(error_of([&] { read_checkpoint(p); }),
            p + ": not a stillgrid checkpoint (bad magic number)");
  put(p, good.substr(0, 20));
  EXPECT_NE(error_of([&] {
              read_checkpoint(p);
            }).find(": truncated checkpoint (20 bytes, shorter than its 32-byte header)"),
            std::string::npos);
  put(p, good.substr(0, good.size() - 1));
  EXPECT_EQ(error_of([&] { read_checkpoint(p); }),
            fmt::format("{}: truncated checkpoint ({} bytes, expected {})", p, good.size() - 1,
                        good.size()));
  put(p, good + "x");
  EXPECT_EQ(error_of([&] { read_checkpoint(p); }),
            fmt::format("{}: damaged checkpoint ({} bytes, expected {})", p, good.size() + 1,
                        good.size()));
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  put(p, flipped);
  const std::string m = error_of([&] { read_checkpoint(p); });
  EXPECT_TRUE(m.starts_with(p + ": bad checksum (stored ")) << m;
  EXPECT_NE(m.find("the checkpoint is damaged"), std::string::npos);
  std::string other = good;
  other[8] = 9;  // version 9
  put(p, other);
  EXPECT_EQ(error_of([&] { read_checkpoint(p); }),
            fmt::format("{}: checkpoint format version 9, expected version {} (written by another "
                        "stillgrid)",
                        p, kCheckpointVersion));
  // A leftover temporary file of a write that was killed does not matter.
  put(p, good);
  put(p + ".tmp", good.substr(0, 100));
  EXPECT_NO_THROW(read_checkpoint(p));
  write_checkpoint(p, sample(mg.fine(), true));
  EXPECT_TRUE(read_checkpoint(p).unsteady);
}

TEST_F(CheckpointFile, MismatchedCaseOrGridIsRefused) {
  Multigrid mg = small_multigrid();
  const std::string p = path("checkpoint.bin");
  const Checkpoint ck = sample(mg.fine(), true);
  EXPECT_EQ(error_of([&] {
              check_checkpoint(ck, p, "flow.mach = 0.85\ngrid.ni = 64\n", ck.grid_hash, mg.fine());
            }),
            p + ": the checkpoint was written with other case settings: flow.mach = 0.8 there, "
                "0.85 here (a restart may change only output.*, solver.max_cycles and "
                "time.periods)");
  EXPECT_NE(error_of([&] {
              check_checkpoint(ck, p, ck.settings + "time = present\n", ck.grid_hash, mg.fine());
            }).find("time = present here, not a setting there"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { check_checkpoint(ck, p, ck.settings, 42, mg.fine()); }),
            p + ": the grid's node coordinates differ from those of the grid the checkpoint was "
                "written on (was the grid file changed?)");
  const Grid g2 = sg::testing::bump_channel(32, 8, 0.1);
  FlowParams fp;
  fp.inf = freestream(0.5, 0, 0, fp.gas);
  Multigrid other(g2, "bump", fp, RkParams{}, {1, 2});
  const Index3 n = other.fine().blocks[0].lay().n;
  EXPECT_EQ(error_of([&] { check_checkpoint(ck, p, ck.settings, ck.grid_hash, other.fine()); }),
            fmt::format("{}: the checkpoint is for a grid whose block 1 has {} x {} x {} cells, "
                        "this case's has {} x {} x {}",
                        p, ck.cells[0].i, ck.cells[0].j, ck.cells[0].k, n.i, n.j, n.k));
}

TEST(CheckpointSettings, OutputAndRunLengthKeysMayChange) {
  const CaseConfig a = parse_case("[flow]\nmach = 0.8\n", "case.toml");
  const CaseConfig b = parse_case(
      "[flow]\nmach = 0.80\n[output]\nmonitor_every = 3\ncheckpoint_every = 7\n[solver]\n"
      "max_cycles = 9\n",
      "case.toml");
  EXPECT_EQ(restart_settings(a), restart_settings(b));
  EXPECT_NE(restart_settings(a).find("flow.mach = 0.8\n"), std::string::npos);
  EXPECT_NE(restart_settings(a).find("solver.cfl = 5\n"), std::string::npos);  // a default
  EXPECT_EQ(restart_settings(a).find("output."), std::string::npos);
  const CaseConfig c = parse_case("[flow]\nmach = 0.8\n", "case.toml", {"solver.cfl=4"});
  EXPECT_NE(restart_settings(a), restart_settings(c));
  // A [time] section with its defaults differs from none.
  const std::string moving = "[motion]\nreduced_frequency = 0.1\n";
  EXPECT_NE(restart_settings(parse_case(moving, "case.toml")),
            restart_settings(parse_case(moving + "[time]\n", "case.toml")));
}
