// Case files: every kind of bad input is one InputError whose message names the file, the key or
// section and what was expected (malformed TOML, unknown keys, wrong types, out-of-range values,
// bad --set overrides, grid files, [[grid.bc]] entries, missing case files).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../support/scratch.hpp"
#include "core/error.hpp"
#include "io/case_setup.hpp"
#include "io/config.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

using testing::error_of;

std::string parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { parse_case(text, "case.toml", overrides); });
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

bool one_line(const std::string& s) {
  return s.find('\n') == std::string::npos;
}

TEST(Config, DefaultsAndAValidCase) {
  const CaseConfig c = parse_case(
      "name = \"x\"\n[flow]\nmach = 0.5\nalpha_deg = 2\n"
      "[reference]\nmoment_point = [0.25, 0, 0]\n",
      "case.toml");
  EXPECT_EQ(c.name, "x");
  EXPECT_EQ(c.flow.mach, 0.5);
  EXPECT_EQ(c.flow.alpha_deg, 2.0);  // an integer where a number is expected
  EXPECT_EQ(c.grid.type, "naca");
  // Integers and floats may be mixed in an array of numbers.
  EXPECT_EQ(c.reference.moment_point[0], 0.25);
  EXPECT_EQ(c.reference.moment_point[2], 0.0);
}

TEST(Config, MalformedTomlNamesFileLineAndColumn) {
  std::string msg = parse_error("[flow]\nmach = 0.8\nalpha_deg = = 1\n");
  EXPECT_TRUE(contains(msg, "case.toml:3:13: malformed TOML:")) << msg;
  msg = parse_error("[flow\nmach = 0.8\n");
  EXPECT_TRUE(contains(msg, "case.toml:1:6: malformed TOML:")) << msg;
  msg = parse_error("[flow]\nmach = 0.8\nmach = 0.9\n");
  EXPECT_TRUE(contains(msg, "case.toml:3:8: malformed TOML:")) << msg;
  EXPECT_TRUE(contains(msg, "cannot redefine existing floating-point 'mach'")) << msg;
  EXPECT_TRUE(one_line(msg)) << msg;
}

TEST(Config, UnknownKeyInEachSectionNamesSectionAndKey) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[grid]\nnii = 8\n", "unknown key 'grid.nii' (known keys in [grid]: "},
      {"[flow]\nmahc = 0.8\n", "unknown key 'flow.mahc' (known keys in [flow]: "},
      {"[numerics]\nk3 = 1\n", "unknown key 'numerics.k3' (known keys in [numerics]: "},
      {"[solver]\ncfl_max = 1\n", "unknown key 'solver.cfl_max' (known keys in [solver]: "},
      {"[multigrid]\nlevel = 2\n", "unknown key 'multigrid.level' (known keys in [multigrid]: "},
      {"[reference]\nchord = 1\n", "unknown key 'reference.chord' (known keys in [reference]: "},
      {"[output]\nplot = true\n", "unknown key 'output.plot' (known keys in [output]: "},
      {"[grid]\ntype = \"plot3d\"\nfile = \"g.x\"\n[[grid.bc]]\nface = \"imin\"\n"
       "type = \"wall\"\nkind = 1\n",
       "unknown key 'grid.bc[1].kind' (known keys in [grid.bc[1]]: "},
      {"[fluid]\nmach = 0.8\n", "unknown section [fluid] (known top-level names: "},
      {"nmae = \"x\"\n",
       "unknown top-level key 'nmae' (expected name, base or the sections grid, "},
  };
  for (const auto& [text, expected] : cases) {
    const std::string msg = parse_error(text);
    EXPECT_TRUE(contains(msg, "case.toml: " + expected)) << text << "\n" << msg;
    EXPECT_TRUE(one_line(msg)) << msg;
  }
  // The known keys are listed.
  const std::string flow = parse_error("[flow]\nmahc = 0.8\n");
  for (const char* key : {"alpha_deg", "beta_deg", "gamma", "mach"})
    EXPECT_TRUE(contains(flow.substr(flow.find("known keys")), key)) << flow;
}

TEST(Config, WrongTypeNamesKeyAndExpectedType) {
  std::string msg = parse_error("[flow]\nmach = \"fast\"\n");
  EXPECT_TRUE(contains(msg, "case.toml: flow.mach = 'fast' has the wrong type; expected a number"))
      << msg;
  msg = parse_error("[grid]\nni = 96.5\n");
  EXPECT_TRUE(contains(msg, "case.toml: grid.ni = 96.5 has the wrong type; expected an integer"))
      << msg;
  msg = parse_error("[output]\ncgns = 1\n");
  EXPECT_TRUE(contains(msg, "case.toml: output.cgns = 1 has the wrong type; expected a boolean"))
      << msg;
  msg = parse_error("[grid]\nairfoil = 12\n");
  EXPECT_TRUE(contains(msg, "case.toml: grid.airfoil = 12 has the wrong type; expected a string"))
      << msg;
  msg = parse_error("[reference]\nmoment_point = [0.25, 0]\n");
  EXPECT_TRUE(contains(msg,
                       "case.toml: reference.moment_point = [ 0.25, 0 ] has the wrong type; "
                       "expected an array of three numbers"))
      << msg;
  msg = parse_error("name = 5\n");
  EXPECT_TRUE(contains(msg, "case.toml: name = 5 has the wrong type; expected a string")) << msg;
  msg = parse_error("flow = 0.8\n");
  EXPECT_TRUE(contains(msg, "case.toml: 'flow' must be a section [flow]")) << msg;
  // A long or multi-line value is shown on one line, shortened.
  msg = parse_error("[flow]\nmach = \"\"\"\nvery\nlong " + std::string(100, 'x') + "\"\"\"\n");
  EXPECT_TRUE(one_line(msg)) << msg;
  EXPECT_TRUE(contains(msg, "...")) << msg;
}

TEST(Config, OutOfRangeNamesKeyAndRange) {
  std::string msg = parse_error("[flow]\nmach = 12\n");
  EXPECT_TRUE(contains(msg,
                       "case.toml: flow.mach = 12 is out of range; expected a value in "
                       "[0.01, 10]"))
      << msg;
  msg = parse_error("[grid]\nwake_aspect = 0.5\n");
  EXPECT_TRUE(contains(msg, "case.toml: grid.wake_aspect = 0.5: expected 0")) << msg;
  msg = parse_error("[multigrid]\npost_smoothing = 7\n");
  EXPECT_TRUE(contains(msg, "case.toml: multigrid.post_smoothing = 7 is out of range")) << msg;
  msg = parse_error("[multigrid]\nlevels = 0\n");
  EXPECT_TRUE(contains(msg,
                       "case.toml: multigrid.levels = 0 is out of range; expected a value "
                       "in [1, 8]"))
      << msg;
  msg = parse_error("[flow]\nmach = nan\n");
  EXPECT_TRUE(contains(msg, "flow.mach = nan is out of range")) << msg;
  // Range checks see the value as written, not after narrowing to int: 2^32 + 96 is not 96.
  msg = parse_error("[grid]\nni = 4294967392\n");
  EXPECT_TRUE(contains(msg,
                       "case.toml: grid.ni = 4294967392 is out of range; expected a value in "
                       "[8, 65536]"))
      << msg;
  msg = parse_error("[numerics]\ndissipation = \"jst\"\n");
  EXPECT_TRUE(contains(msg,
                       "case.toml: numerics.dissipation = \"jst\" is not allowed; expected "
                       "one of \"matrix\", \"scalar\""))
      << msg;
  msg = parse_error("[grid]\nni = 96\nn_wake = 48\n");
  EXPECT_TRUE(contains(msg, "case.toml: grid.n_wake = 48 leaves no cells on the airfoil")) << msg;
}

TEST(Config, SetOverrides) {
  const CaseConfig c = parse_case("[flow]\nmach = 0.8\n", "case.toml",
                                  {"flow.mach=0.5", "multigrid.cycle=V", "grid.airfoil=\"2412\""});
  EXPECT_EQ(c.flow.mach, 0.5);
  EXPECT_EQ(c.multigrid.cycle, "V");  // a bare word is a string
  EXPECT_EQ(c.grid.airfoil, "2412");

  // The value is TOML: 2412 is an integer, not the string the key needs.
  std::string msg = parse_error("", {"grid.airfoil=2412"});
  EXPECT_EQ(msg, "case.toml: grid.airfoil = 2412 has the wrong type; expected a string");
  msg = parse_error("", {"flow.mach"});
  EXPECT_EQ(msg, "--set flow.mach: expected section.key=value");
  msg = parse_error("", {"=0.5"});
  EXPECT_EQ(msg, "--set =0.5: expected section.key=value");
  msg = parse_error("", {"mach=0.5"});
  EXPECT_EQ(msg, "--set mach=0.5: expected a dotted key such as flow.mach");
  msg = parse_error("[flow]\nmach = 0.8\n", {"flow.mach.x=1"});
  EXPECT_EQ(msg, "--set flow.mach.x=1: 'mach' in case.toml is not a section");
  // An override is checked like the file: unknown keys, types and ranges.
  msg = parse_error("", {"flow.mahc=0.5"});
  EXPECT_TRUE(contains(msg, "case.toml: unknown key 'flow.mahc'")) << msg;
  msg = parse_error("", {"flow.mach=fast"});
  EXPECT_TRUE(contains(msg, "case.toml: flow.mach = 'fast' has the wrong type")) << msg;
  msg = parse_error("", {"flow.mach=20"});
  EXPECT_TRUE(contains(msg, "case.toml: flow.mach = 20 is out of range")) << msg;
}

TEST(Config, GridFileTypesNeedAFile) {
  std::string msg = parse_error("[grid]\ntype = \"plot3d\"\n");
  EXPECT_EQ(msg, "case.toml: grid.type = \"plot3d\" needs grid.file");
  msg = parse_error("[grid]\ntype = \"cgns\"\n");
  EXPECT_EQ(msg, "case.toml: grid.type = \"cgns\" needs grid.file");
  msg = parse_error("[grid]\ntype = \"su2\"\nfile = \"g.su2\"\n");
  EXPECT_TRUE(contains(msg,
                       "case.toml: grid.type = \"su2\" is not allowed; expected one of "
                       "\"naca\", \"wing\", \"plot3d\", \"cgns\""))
      << msg;
}

TEST(Config, GridBcEntries) {
  const std::string head = "[grid]\ntype = \"plot3d\"\nfile = \"g.x\"\n";
  const CaseConfig c = parse_case(head +
                                      "[[grid.bc]]\nblock = 2\nface = \"jmin\"\n"
                                      "type = \"wall\"\nname = \"airfoil\"\n"
                                      "[[grid.bc]]\nface = \"imax\"\ntype = \"farfield\"\n",
                                  "case.toml");
  ASSERT_EQ(c.grid.bc.size(), 2u);
  EXPECT_EQ(c.grid.bc[0].block, 2);
  EXPECT_EQ(c.grid.bc[0].face, "jmin");
  EXPECT_EQ(c.grid.bc[1].block, 1);  // the default

  std::string msg = parse_error(head +
                                "[[grid.bc]]\nface = \"imin\"\ntype = \"wall\"\n"
                                "[[grid.bc]]\nface = \"left\"\ntype = \"wall\"\n");
  EXPECT_EQ(msg,
            "case.toml: grid.bc[2].face = \"left\" is not allowed; expected one of \"imin\", "
            "\"imax\", \"jmin\", \"jmax\", \"kmin\", \"kmax\"");
  msg = parse_error(head + "[[grid.bc]]\nface = \"imin\"\ntype = \"inflow\"\n");
  EXPECT_TRUE(contains(msg,
                       "case.toml: grid.bc[1].type = \"inflow\" is not allowed; expected one "
                       "of \"wall\", \"farfield\", \"symmetry\""))
      << msg;
  msg = parse_error(head + "[[grid.bc]]\ntype = \"wall\"\n");
  EXPECT_TRUE(contains(msg, "case.toml: [[grid.bc]] entry 1 has no 'face'")) << msg;
  msg = parse_error(head + "[[grid.bc]]\nblock = 0\nface = \"imin\"\ntype = \"wall\"\n");
  EXPECT_TRUE(contains(msg, "case.toml: grid.bc[1].block = 0 is out of range")) << msg;
  msg = parse_error("[grid]\ntype = \"plot3d\"\nfile = \"g.x\"\nbc = \"walls\"\n");
  EXPECT_EQ(msg, "case.toml: grid.bc must be an array of tables [[grid.bc]]");
}

class CaseFiles : public testing::ScratchDirTest {};

TEST(Config, WingClosureKeysReachTheGrid) {
  // A closure of 8 cells of half the automatic tip spacing is as wide as the default one of 4:
  // the study of the closure's resolution (docs/validation.md §5) refines it without widening it.
  const std::vector<std::string> coarse = {
      "grid.type=\"wing\"", "grid.ni=48",        "grid.n_wake=8",      "grid.nj=8",
      "grid.n_span=12",     "grid.n_outboard=4", "multigrid.levels=2", "grid.smoothing=0"};
  std::vector<std::string> fine = coarse;
  fine.push_back("grid.n_tip_closure=8");
  fine.push_back("grid.tip_spacing=0.0079375");
  const Grid a = make_case_grid(parse_case("", "case.toml", coarse));
  const Grid b = make_case_grid(parse_case("", "case.toml", fine));
  const Block &ba = a.blocks[0], &bb = b.blocks[0];
  const real semispan = 0.762, h = 0.25 * semispan / 12;
  // Node k = 12 (the last wing node, z_tip) is the same in both; b has 8 cells of h/2 after it.
  EXPECT_NEAR(ba.node(0, 0, 12).z, semispan - 4 * h, 1e-12);
  EXPECT_NEAR(bb.node(0, 0, 12).z, semispan - 4 * h, 1e-12);
  for (int k = 13; k <= 20; ++k)
    EXPECT_NEAR(bb.node(0, 0, k).z - bb.node(0, 0, k - 1).z, h / 2, 1e-12);
  EXPECT_NEAR(bb.node(0, 0, 20).z, semispan, 1e-12);
  const std::string msg = parse_error("[grid]\ntype = \"wing\"\n", {"grid.tip_spacing=-1"});
  EXPECT_TRUE(contains(msg, "grid.tip_spacing = -1 is out of range")) << msg;
}

TEST(Config, GeneratorErrorsNameTheCaseFileAndKey) {
  // The generators check their specs; the message names the case file and the [grid] key.
  const auto grid_error = [](const std::string& text, const std::vector<std::string>& sets) {
    return error_of([&] { make_case_grid(parse_case(text, "case.toml", sets)); });
  };
  std::string msg = grid_error("[grid]\ntype = \"wing\"\n", {"grid.tip_spacing=0.5"});
  EXPECT_TRUE(msg.starts_with("case.toml: grid.tip_spacing = 0.5: expected 0 (automatic)")) << msg;
  msg = grid_error("[grid]\ntype = \"wing\"\n", {"grid.sweep_deg=0", "grid.tip_chord=0.6"});
  EXPECT_TRUE(msg.starts_with("case.toml: grid.tip_chord = 0.6: expected")) << msg;
  msg = grid_error("[grid]\ntype = \"naca\"\n", {"grid.ni=21", "grid.n_wake=3"});
  EXPECT_TRUE(msg.starts_with("case.toml: grid.ni − 2 n_wake = 15: expected an even number"))
      << msg;
  EXPECT_TRUE(one_line(msg));
}

TEST_F(CaseFiles, MissingCaseFile) {
  const std::string none = (dir_ / "none").string();
  std::string msg = error_of([&] { load_case(none); });
  EXPECT_EQ(msg, none +
                     ": cannot open the case file (expected a case directory with case.toml "
                     "or a .toml file)");
  // A directory without case.toml names the file it looked for.
  msg = error_of([&] { load_case(dir_.string()); });
  EXPECT_TRUE(contains(msg, (dir_ / "case.toml").string() + ": cannot open the case file")) << msg;
}

TEST_F(CaseFiles, NameAndGridPathFollowTheCaseFile) {
  fs::create_directories(dir_ / "wing");
  std::ofstream(dir_ / "wing" / "case.toml") << "[grid]\ntype = \"plot3d\"\nfile = \"g.x\"\n";
  const CaseConfig c = load_case((dir_ / "wing").string());
  EXPECT_EQ(c.name, "wing");
  EXPECT_EQ(c.grid.file, (dir_ / "wing" / "g.x").string());
  // Errors in a loaded file name its path.
  std::ofstream(dir_ / "wing" / "case.toml") << "[flow]\nmach = -1\n";
  const std::string msg = error_of([&] { load_case((dir_ / "wing").string()); });
  EXPECT_TRUE(contains(msg, (dir_ / "wing" / "case.toml").string() + ": flow.mach = -1 is out of "
                                                                     "range"))
      << msg;
}

TEST_F(CaseFiles, ACaseStartsFromItsBaseAndOverridesIt) {
  fs::create_directories(dir_ / "coarse");
  fs::create_directories(dir_ / "fine");
  std::ofstream(dir_ / "coarse" / "case.toml")
      << "name = \"coarse\"\n[grid]\ntype = \"plot3d\"\nfile = \"g.x\"\n"
         "[flow]\nmach = 0.7\nalpha_deg = 1.5\n[solver]\ncfl = 4.0\n";
  std::ofstream(dir_ / "fine" / "case.toml")
      << "base = \"../coarse\"\n[flow]\nmach = 0.8\n[solver]\nmax_cycles = 77\n";
  const CaseConfig c = load_case((dir_ / "fine").string(), {"solver.cfl=3.0"});
  EXPECT_EQ(c.name, "fine");  // the base's name is its own
  EXPECT_DOUBLE_EQ(c.flow.mach, 0.8);
  EXPECT_DOUBLE_EQ(c.flow.alpha_deg, 1.5);
  EXPECT_DOUBLE_EQ(c.rk.cfl, 3.0);  // --set over both files
  EXPECT_EQ(c.steady.max_cycles, 77);
  // The base's grid file stays where the base put it, not beside the derived case.
  EXPECT_EQ(fs::path(c.grid.file), fs::absolute(dir_ / "coarse" / "g.x").lexically_normal());

  // A missing base, a base that is not a path and a loop name the file and the key.
  const std::string fine = (dir_ / "fine" / "case.toml").string();
  std::ofstream(dir_ / "fine" / "case.toml") << "base = \"../none\"\n";
  std::string msg = error_of([&] { load_case((dir_ / "fine").string()); });
  EXPECT_TRUE(msg.starts_with(fine + ": base = \"../none\": ")) << msg;
  EXPECT_TRUE(contains(msg, "cannot open the case file")) << msg;
  std::ofstream(dir_ / "fine" / "case.toml") << "base = 3\n";
  msg = error_of([&] { load_case((dir_ / "fine").string()); });
  EXPECT_TRUE(msg.starts_with(fine + ": base must be the path of another case")) << msg;
  std::ofstream(dir_ / "fine" / "case.toml") << "base = \"../coarse\"\n";
  std::ofstream(dir_ / "coarse" / "case.toml") << "base = \"../fine/case.toml\"\n";
  msg = error_of([&] { load_case((dir_ / "fine").string()); });
  EXPECT_TRUE(contains(msg, "the cases' bases form a loop")) << msg;
  EXPECT_TRUE(one_line(msg));
}

TEST(Config, TheFineAgardCaseIsTheDefaultOnRefinementFour) {
  // cases/agard445_fine names only what differs; every other key is the default case's.
  const std::string dir = std::string(STILLGRID_SOURCE_DIR) + "/cases/";
  const CaseConfig fine = load_case(dir + "agard445_fine");
  const CaseConfig ref = load_case(
      dir + "agard445", {"grid.refinement=4", "grid.span_relax=true", "solver.max_cycles=1200"});
  EXPECT_EQ(fine.name, "agard445_fine");
  for (const auto& [key, value] : ref.resolved)
    if (key != "name") {
      EXPECT_EQ(fine.resolved.at(key), value) << key;
    }
  EXPECT_EQ(fine.resolved.size(), ref.resolved.size());
  EXPECT_EQ(fine.aeroelastic.modes, ref.aeroelastic.modes);
  EXPECT_EQ(fine.grid.refinement, 4);
}

TEST(Config, AeroelasticSection) {
  const std::string base = "[grid]\ntype = \"wing\"\n[time]\ninner_cycles = 10\n";
  const CaseConfig c =
      parse_case(base + "[aeroelastic]\nvf = 0.31\nmass_ratio = 100\n", "case.toml");
  EXPECT_TRUE(c.aeroelastic.enabled);
  EXPECT_DOUBLE_EQ(c.aeroelastic.vf, 0.31);
  EXPECT_EQ(c.resolved.at("aeroelastic.axes"), "[0, 2, 1]");
  EXPECT_EQ(parse_error("[grid]\ntype = \"wing\"\n[aeroelastic]\nvf = 0.3\n"),
            "case.toml: [aeroelastic] needs a [time] section (inner iterations)");
  EXPECT_TRUE(contains(parse_error(base + "[aeroelastic]\naxes = [0, 0, 1]\n"),
                       "aeroelastic.axes: expected a permutation of [0, 1, 2]"));
  EXPECT_TRUE(contains(parse_error(base + "[aeroelastic]\nvf = -1\n"), "aeroelastic.vf"));
  EXPECT_TRUE(contains(parse_error(base + "[aeroelastic]\ninitial_mode = 5\nn_modes = 4\n"),
                       "aeroelastic.initial_mode = 5: expected at most aeroelastic.n_modes = 4"));
}

TEST(Config, AeroelasticModalDataErrors) {
  const std::string base = "[grid]\ntype = \"wing\"\n[time]\ninner_cycles = 10\n";
  const CaseConfig missing =
      parse_case(base + "[aeroelastic]\nmodes = \"/nonexistent/modes\"\n", "case.toml");
  EXPECT_TRUE(contains(error_of([&] { make_aeroelastic(missing); }), "/nonexistent/modes"));
  const CaseConfig many = parse_case(
      base + "[aeroelastic]\nmodes = \"@data/agard445_modes\"\nn_modes = 6\n", "case.toml");
  EXPECT_EQ(error_of([&] { make_aeroelastic(many); }),
            "aeroelastic.n_modes = 6: the modal data @data/agard445_modes has only 4 modes");
  // The flutter parameters give the free stream: U∞ = V_f b_s ω_α √μ, ρ∞ = ρμ/μ, a∞ = U∞/M.
  const CaseConfig ok =
      parse_case(base +
                     "[flow]\nmach = 0.96\n[aeroelastic]\nmodes = \"@data/agard445_modes\"\n"
                     "vf = 0.3095\nmass_ratio = 225.82\n",
                 "case.toml");
  const AeroelasticSetup ae = make_aeroelastic(ok);
  EXPECT_NEAR(ae.speed, 0.3095 * 0.27935 * 239.3 * std::sqrt(225.82), 1e-9);
  EXPECT_NEAR(ae.speed, 310.96, 0.1);  // the measured flutter speed at M = 0.96 (V_f rounded)
  EXPECT_NEAR(ae.scales.rho, 14.315 / 225.82, 1e-12);
  EXPECT_EQ(ae.model.modes.size(), 4u);
}

TEST(Config, AeroelasticNastranModes) {
  // NASTRAN modes need the GRID points; a modal directory takes none; both give the same model.
  const std::string base = "[grid]\ntype = \"wing\"\n[time]\ninner_cycles = 10\n[aeroelastic]\n";
  const CaseConfig no_nodes =
      parse_case(base + "modes = \"@data/agard445_nastran/modes.f06\"\n", "case.toml");
  EXPECT_EQ(error_of([&] { make_aeroelastic(no_nodes); }),
            "case.toml: aeroelastic.modes = @data/agard445_nastran/modes.f06 (NASTRAN modes) needs "
            "aeroelastic.nodes: the bulk data file with the GRID cards, or a nodes.csv coordinates "
            "table");
  const CaseConfig extra =
      parse_case(base + "modes = \"@data/agard445_modes\"\nnodes = \"model.bdf\"\n", "case.toml");
  EXPECT_EQ(error_of([&] { make_aeroelastic(extra); }),
            "case.toml: aeroelastic.nodes = model.bdf: only NASTRAN modes (a .f06 or .pch file) "
            "take it; the modal directory @data/agard445_modes has its own nodes.csv");
  const CaseConfig f06 = parse_case(base +
                                        "modes = \"@data/agard445_nastran/modes.f06\"\n"
                                        "nodes = \"@data/agard445_nastran/model.bdf\"\n",
                                    "case.toml");
  const CaseConfig dir = parse_case(base + "modes = \"@data/agard445_modes\"\n", "case.toml");
  const AeroelasticSetup a = make_aeroelastic(f06), b = make_aeroelastic(dir);
  ASSERT_EQ(a.model.modes.size(), b.model.modes.size());
  for (std::size_t k = 0; k < a.model.modes.size(); ++k) {
    EXPECT_EQ(a.model.modes[k].freq_hz, b.model.modes[k].freq_hz);
    EXPECT_EQ(a.model.modes[k].shape.back().y, b.model.modes[k].shape.back().y);
  }
}

}  // namespace
}  // namespace sg
