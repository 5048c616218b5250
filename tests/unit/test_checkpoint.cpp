// The checkpoint file: a bit-exact round trip of every field, and one-line errors naming the file
// for a missing, foreign, truncated, damaged, other-version or mismatched checkpoint.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "../support/grids.hpp"
#include "../support/scratch.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "solver/multigrid.hpp"

using namespace sg;
using sg::testing::error_of;

namespace {

class CheckpointFile : public sg::testing::ScratchDirTest {
 protected:
  // A checkpoint with every field set (random values), of the shape of `mg`'s fine level.
  Checkpoint sample(const Level& fine, bool unsteady) {
    std::mt19937 gen(7);
    std::uniform_real_distribution<real> u(-2, 2);
    auto reals = [&](std::size_t n) {
      std::vector<real> v(n);
      for (real& x : v) x = u(gen);
      return v;
    };
    auto field = [&](std::size_t n) {
      Field f;
      for (auto& a : f.c) a = reals(n);
      return f;
    };
    auto forces = [&] {
      Forces f;
      f.force = {u(gen), u(gen), u(gen)};
      f.moment = {u(gen), u(gen), u(gen)};
      f.CL = u(gen), f.CD = u(gen), f.CY = u(gen), f.CM = u(gen);
      return f;
    };
    Checkpoint ck;
    ck.settings = "flow.mach = 0.8\ngrid.ni = 64\n";
    ck.grid_hash = 0x0123456789abcdefull;
    for (const auto& b : fine.blocks) {
      ck.cells.push_back(b.lay().n);
      ck.W.push_back(field(b.W.c[0].size()));
    }
    ck.circulation = u(gen);
    for (int n = 1; n <= 5; ++n)
      ck.steady.history.push_back({n, u(gen), u(gen), forces(), 0.1 * n});
    ck.steady.cycles = 5;
    ck.steady.drop = u(gen);
    ck.steady.seconds = 0.5;
    ck.steady.first_residual = u(gen);
    ck.steady.converged = true;
    ck.unsteady = unsteady;
    if (!unsteady) return ck;
    UnsteadyState& s = ck.state;
    s.step = 3;
    for (const auto& b : fine.blocks) {
      const std::size_t n = b.W.c[0].size();
      s.Wn.push_back(field(n));
      s.Wnm1.push_back(field(n));
      s.Vn.push_back(reals(n));
      s.Vnm1.push_back(reals(n));
      s.dV.push_back({reals(n + 1), reals(n + 2), {}});
      const Index3 c = b.lay().n;
      std::vector<Vec3> nodes(std::size_t(c.i + 1) * (c.j + 1) * (c.k + 1));
      for (Vec3& x : nodes) x = {u(gen), u(gen), u(gen)};
      s.nodes.push_back(nodes);
    }
    for (int n = 1; n <= 3; ++n) {
      StepRecord r;
      r.step = n;
      r.time = u(gen), r.alpha_deg = u(gen), r.plunge = u(gen);
      r.forces = forces();
      r.inner = 10 + n;
      r.inner_drop = u(gen);
      r.seconds = n;
      r.structure = reals(n - 1);
      s.steps.push_back(r);
    }
    s.periods = 1;
    s.periodic = false;
    for (int p = 0; p < 4; ++p)
      s.harmonics.points.push_back({{u(gen), u(gen), 0}, {u(gen), u(gen), 0}, u(gen), "airfoil"});
    s.harmonics.mean = reals(4);
    s.harmonics.re = reals(4);
    s.harmonics.im = reals(4);
    s.sum_mean = reals(4);
    s.sum_re = reals(4);
    s.sum_im = reals(4);
    return ck;
  }
  std::string bytes(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }
  void put(const std::string& p, const std::string& b) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << b;
  }
};

bool same(const std::vector<real>& a, const std::vector<real>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(real)) == 0);
}
bool same(const Field& a, const Field& b) {
  for (int q = 0; q < NVAR; ++q)
    if (!same(a.c[q], b.c[q])) return false;
  return true;
}
bool same(const Forces& a, const Forces& b) {
  return std::memcmp(&a, &b, sizeof(Forces)) == 0;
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
  const Checkpoint ck = sample(mg.fine(), true);
  write_checkpoint(path("checkpoint.bin"), ck);
  const Checkpoint r = read_checkpoint(path("checkpoint.bin"));
  EXPECT_EQ(r.settings, ck.settings);
  EXPECT_EQ(r.grid_hash, ck.grid_hash);
  ASSERT_EQ(r.W.size(), ck.W.size());
  for (std::size_t ib = 0; ib < ck.W.size(); ++ib) {
    EXPECT_TRUE(same(r.W[ib], ck.W[ib]));
    EXPECT_EQ(r.cells[ib].i, ck.cells[ib].i);
  }
  EXPECT_EQ(std::memcmp(&r.circulation, &ck.circulation, sizeof(real)), 0);
  ASSERT_EQ(r.steady.history.size(), ck.steady.history.size());
  for (std::size_t n = 0; n < ck.steady.history.size(); ++n) {
    EXPECT_EQ(r.steady.history[n].cycle, ck.steady.history[n].cycle);
    EXPECT_EQ(r.steady.history[n].residual, ck.steady.history[n].residual);
    EXPECT_TRUE(same(r.steady.history[n].forces, ck.steady.history[n].forces));
  }
  EXPECT_EQ(r.steady.first_residual, ck.steady.first_residual);
  EXPECT_EQ(r.steady.converged, ck.steady.converged);
  EXPECT_EQ(r.steady.cycles, ck.steady.cycles);
  ASSERT_TRUE(r.unsteady);
  const UnsteadyState &a = r.state, &b = ck.state;
  EXPECT_EQ(a.step, b.step);
  for (std::size_t ib = 0; ib < b.Wn.size(); ++ib) {
    EXPECT_TRUE(same(a.Wn[ib], b.Wn[ib]) && same(a.Wnm1[ib], b.Wnm1[ib]));
    EXPECT_TRUE(same(a.Vn[ib], b.Vn[ib]) && same(a.Vnm1[ib], b.Vnm1[ib]));
    for (int d = 0; d < 3; ++d) EXPECT_TRUE(same(a.dV[ib][d], b.dV[ib][d]));
    ASSERT_EQ(a.nodes[ib].size(), b.nodes[ib].size());
    EXPECT_EQ(std::memcmp(a.nodes[ib].data(), b.nodes[ib].data(), b.nodes[ib].size() * 24), 0);
  }
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t n = 0; n < b.steps.size(); ++n) {
    EXPECT_EQ(a.steps[n].step, b.steps[n].step);
    EXPECT_EQ(a.steps[n].time, b.steps[n].time);
    EXPECT_EQ(a.steps[n].inner, b.steps[n].inner);
    EXPECT_TRUE(same(a.steps[n].forces, b.steps[n].forces));
    EXPECT_TRUE(same(a.steps[n].structure, b.steps[n].structure));
  }
  EXPECT_EQ(a.periods, b.periods);
  ASSERT_EQ(a.harmonics.points.size(), b.harmonics.points.size());
  EXPECT_EQ(a.harmonics.points[2].patch, "airfoil");
  EXPECT_EQ(a.harmonics.points[2].cp, b.harmonics.points[2].cp);
  EXPECT_TRUE(same(a.harmonics.re, b.harmonics.re) && same(a.sum_im, b.sum_im));
  // It fits the level it was made for.
  check_checkpoint(r, path("checkpoint.bin"), ck.settings, ck.grid_hash, mg.fine());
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
