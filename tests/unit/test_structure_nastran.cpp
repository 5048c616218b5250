// NASTRAN normal modes: the .f06 and punch files of data/agard445_nastran (written from
// data/agard445_modes by scripts/write_nastran_modes.py) give the modal model of the directory,
// the bulk data's GRID cards in every field format, and one test per input error with its message.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "../support/scratch.hpp"
#include "structure/nastran.hpp"

namespace {

using namespace sg;
using namespace sg::structure;
namespace fs = std::filesystem;
using sg::testing::error_of;

const fs::path kData = fs::path(STILLGRID_DATA_DIR);
const fs::path kNastran = kData / "agard445_nastran";

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void put(const std::string& p, const std::string& text) {
  std::ofstream(p) << text;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The model of the modal directory against one read from NASTRAN files: the same nodes and shapes
// bit for bit (the files print 7 significant digits, the data have at most 6), frequencies to
// `freq_tol` relative (exact from the .f06's CYCLES; from the punch's eigenvalue, 8 digits).
void expect_same_model(const ModalModel& a, const ModalModel& b, double freq_tol) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(a.nodes[i][d], b.nodes[i][d]) << "node " << i + 1;
  for (std::size_t k = 0; k < a.modes.size(); ++k) {
    const Mode &m = a.modes[k], &n = b.modes[k];
    if (freq_tol == 0)
      EXPECT_EQ(m.freq_hz, n.freq_hz) << "mode " << k + 1;
    else
      EXPECT_NEAR(m.freq_hz, n.freq_hz, freq_tol * m.freq_hz) << "mode " << k + 1;
    EXPECT_EQ(m.gen_mass, n.gen_mass);
    EXPECT_EQ(m.damping, n.damping);
    for (std::size_t i = 0; i < m.shape.size(); ++i)
      for (int d = 0; d < 3; ++d)
        EXPECT_EQ(m.shape[i][d], n.shape[i][d]) << "mode " << k + 1 << ", node " << i + 1;
  }
}

class Nastran : public sg::testing::ScratchDirTest {
 protected:
  // The .f06 (or punch) with `edit` applied, read at the GRID points of model.bdf.
  std::string f06_error(const std::function<void(std::string&)>& edit,
                        const std::string& ext = ".f06") {
    std::string text = slurp(kNastran / ("modes" + ext));
    edit(text);
    put(path("bad" + ext), text);
    return error_of([&] { read_nastran_modes(path("bad" + ext), kNastran / "model.bdf"); });
  }
  std::string bdf_error(const std::string& text) {
    put(path("bad.bdf"), text);
    return error_of([&] { read_bulk_grids(path("bad.bdf")); });
  }
};

// The text with the first occurrence of `from` replaced by `to`.
void replace(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// The first `n` lines of the text.
std::string head(const std::string& text, int n) {
  std::size_t at = 0;
  for (int k = 0; k < n && at != std::string::npos; ++k) at = text.find('\n', at + 1);
  return text.substr(0, at == std::string::npos ? text.size() : at + 1);
}

}  // namespace

TEST_F(Nastran, F06GivesTheModelOfTheModalDirectory) {
  const ModalModel ref = read_modal(kData / "agard445_modes");
  expect_same_model(ref, read_nastran_modes(kNastran / "modes.f06", kNastran / "model.bdf"), 0);
  // The coordinates from a table instead of the bulk data.
  expect_same_model(
      ref, read_nastran_modes(kNastran / "modes.f06", kData / "agard445_modes" / "nodes.csv"), 0);
}

TEST_F(Nastran, PunchGivesTheModelOfTheModalDirectory) {
  const ModalModel ref = read_modal(kData / "agard445_modes");
  expect_same_model(ref, read_nastran_modes(kNastran / "modes.pch", kNastran / "model.bdf"), 1e-7);
}

TEST_F(Nastran, BulkDataInSmallLargeAndFreeField) {
  put(path("grids.bdf"),
      "SOL 103\nCEND\nBEGIN BULK\n"
      "$ comment\n"
      "GRID    1               0.      1.5-3   -2.+1\n"
      "GRID*   2                               .5              1.25D0          *\n"
      "*       3.0E-1          0\n"
      "grid,3,,1,,2.5\n"
      "CQUAD4  1       1       1       2       3       3\n"
      "GRID    4       0       1.0     2.0     3.0     0\n"
      "ENDDATA\n"
      "GRID    5               9.      9.      9.\n");
  const NodeTable t = read_bulk_grids(path("grids.bdf"));
  ASSERT_EQ(t.ids, (std::vector<long>{1, 2, 3, 4}));
  const std::vector<Vec3> want = {{0, 1.5e-3, -20}, {0.5, 1.25, 0.3}, {1, 0, 2.5}, {1, 2, 3}};
  for (std::size_t k = 0; k < want.size(); ++k)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(t.xyz[k][d], want[k][d]) << "GRID " << t.ids[k];
}

TEST_F(Nastran, BadBulkDataIsAnErrorNamingFileAndLine) {
  const std::string f = path("bad.bdf");
  EXPECT_EQ(bdf_error("BEGIN BULK\nGRID    1       5       0.      0.      0.\n"),
            f + ":2: GRID 1: CP = 5: only the basic coordinate system is read (leave CP blank or "
                "0; export the grid in basic coordinates)");
  EXPECT_TRUE(has(bdf_error("GRID    1               0.      0.      0.      2\n"),
                  f + ":1: GRID 1: CD = 2: only the basic"));
  EXPECT_EQ(bdf_error("GRID    1               0.      x.5     0.\n"),
            f + ":1: GRID 1: field X2: expected a real number, got 'x.5'");
  EXPECT_EQ(bdf_error("GRID    a               0.      0.      0.\n"),
            f + ":1: GRID: field 2 (ID): expected a positive integer, got 'a'");
  EXPECT_EQ(bdf_error("GRID,1,,0,0,0\nGRID,1,,1,0,0\n"),
            f + ":2: GRID 1 given twice (first at line 1)");
  EXPECT_TRUE(has(bdf_error("GRID*   1                               0.              0.\n"),
                  f + ":1: large-field GRID* card without its continuation line"));
  EXPECT_EQ(bdf_error("GRID\t1\t\t0.\t0.\t0.\n"),
            f + ":1: GRID card with a tab: write its fields with spaces or commas");
  EXPECT_EQ(bdf_error("BEGIN BULK\nINCLUDE 'grid.bdf'\nENDDATA\n"),
            f + ": no GRID cards after BEGIN BULK (INCLUDE statements are not followed: give the "
                "file with the GRID cards)");
  EXPECT_EQ(error_of([&] { read_bulk_grids(path("none.bdf")); }),
            path("none.bdf") + ": cannot open the bulk data file (missing file?)");
}

TEST_F(Nastran, TruncatedF06IsAnErrorNamingTheModeAndTheMissingPoint) {
  const std::string f = path("bad.f06");
  // Cut within the last page of mode 4 (after its grid point 110), at a line end and mid-line.
  const std::string full = slurp(kNastran / "modes.f06");
  const std::size_t at = full.rfind("\n           110      G ");
  ASSERT_NE(at, std::string::npos);
  const std::size_t eol = full.find('\n', at + 1);
  const std::string msg = f06_error([&](std::string& t) { t = full.substr(0, eol + 1); });
  EXPECT_TRUE(has(msg, ": mode 4: no eigenvector value for grid point 111 of "));
  EXPECT_TRUE(has(msg, "(the mode has 110 of its 121 grid points: a truncated file"));
  const std::string cut = f06_error([&](std::string& t) { t = full.substr(0, eol - 20); });
  EXPECT_TRUE(has(cut, "eigenvector row of mode 4: expected POINT ID, TYPE (G, S or E) and T1"))
      << cut;
  // Cut before mode 4 began: three modes, which is a valid model of 3 modes.
  const std::size_t m4 = full.find("R E A L   E I G E N V E C T O R   N O .          4");
  put(path("three.f06"), full.substr(0, full.rfind('\n', full.rfind('\n', m4) - 1) + 1));
  EXPECT_EQ(read_nastran_modes(path("three.f06"), kNastran / "model.bdf").modes.size(), 3u);
}

TEST_F(Nastran, BadF06IsAnErrorNamingFileAndLine) {
  const std::string f = path("bad.f06");
  EXPECT_TRUE(has(f06_error([](std::string& t) {
                    replace(t, "R E A L   E I G E N V A L U E S", "EIGENVALUES");
                  }),
                  f + ": no 'R E A L   E I G E N V A L U E S' table"));
  EXPECT_TRUE(has(
      f06_error([](std::string& t) { t = t.substr(0, t.find("R E A L   E I G E N V E C T O R")); }),
      f + ": no 'R E A L   E I G E N V E C T O R' block"));
  EXPECT_TRUE(
      has(f06_error([](std::string& t) { replace(t, "N O .          2", "N O .          7"); }),
          f + ":158: mode 7 has an eigenvector but no row in the eigenvalue table"));
  EXPECT_TRUE(has(f06_error([](std::string& t) {
                    replace(t, "        2         2         5.750297E+04",
                            "        9         2         5.750297E+04");
                  }),
                  ": mode 2 has an eigenvector but no row in the eigenvalue table"));
  EXPECT_TRUE(has(f06_error([](std::string& t) { replace(t, "9.599200E+00 ", "0.0          "); }),
                  ": mode 1: frequency 0 Hz: expected a positive frequency (a rigid-body mode?"));
  EXPECT_TRUE(has(f06_error([](std::string& t) {
                    replace(t, "             5      G ", "           555      G ");
                  }),
                  ": mode 1: grid point 555 is not in "));
  EXPECT_TRUE(has(f06_error([](std::string& t) {
                    replace(t, "             5      G ", "             4      G ");
                  }),
                  ": mode 1: grid point 4 given twice"));
  EXPECT_TRUE(has(f06_error([](std::string& t) { replace(t, "-3.060430E-03", "-3.06O430E-03"); }),
                  ": eigenvector row of mode 1: expected POINT ID, TYPE"));
  EXPECT_TRUE(has(f06_error([](std::string& t) { replace(t, "1.000000E+00", "1.000000E+0x"); }),
                  ": eigenvalue table row: expected MODE NO., EXTRACTION ORDER, EIGENVALUE"));
  EXPECT_EQ(error_of([&] { read_nastran_modes(path("modes.txt"), kNastran / "model.bdf"); }),
            path("modes.txt") + ": expected a NASTRAN .f06 or .pch (punch) file");
}

TEST_F(Nastran, BadPunchIsAnErrorNamingFileAndLine) {
  const std::string full = slurp(kNastran / "modes.pch");
  const std::string f = path("bad.pch");
  // Truncated: the last point without its -CONT- line, then a whole mode short of points.
  EXPECT_EQ(f06_error([&](std::string& t) { t = head(full, 20); }, ".pch"),
            f + ": ends without the -CONT- line of its last point");
  EXPECT_TRUE(has(f06_error([&](std::string& t) { t = head(full, 21); }, ".pch"),
                  ": mode 1: no eigenvector value for grid point 8 of "));
  EXPECT_TRUE(
      has(f06_error([](std::string& t) { replace(t, "  MODE =     1", "  MODE ==    1"); }, ".pch"),
          f + ":7: expected '$EIGENVALUE = <eigenvalue>  MODE = <n>'"));
  EXPECT_TRUE(
      has(f06_error([](std::string& t) { replace(t, "3.6377246E+03", "-1.000000E+00"); }, ".pch"),
          f + ":7: mode 1: eigenvalue -1: expected a positive eigenvalue"));
  EXPECT_TRUE(
      has(f06_error([](std::string& t) { replace(t, "MODE =     2", "MODE =     5"); }, ".pch"),
          f + ": eigenvector of mode 2 missing (the modes must be numbered 1..N without "
              "gaps; the file has 4 up to mode 5)"));
  // Without its $EIGENVALUE record (line 7), mode 1's points have no mode.
  EXPECT_EQ(
      f06_error([&](std::string& t) { t = head(full, 6) + full.substr(head(full, 7).size()); },
                ".pch"),
      f + ":7: eigenvector data before its '$EIGENVALUE = ... MODE = ...' record");
  EXPECT_EQ(f06_error([](std::string& t) { replace(t, "-CONT-", "-CONT "); }, ".pch"),
            f + ":9: expected the -CONT- line of the point above");
  EXPECT_TRUE(has(f06_error([](std::string& t) { replace(t, "       G ", "       Q "); }, ".pch"),
                  f + ":8: expected 'POINT-ID TYPE T1 T2 T3' (TYPE G, S or E)"));
}
