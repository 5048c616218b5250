// Running out of resources, through the stillgrid executable: a grid too large for the memory is
// refused in one line before anything is allocated; an allocation failure later (ulimit -v) ends
// with a message and exit 1; a file-size limit (ulimit -f, SIGXFSZ) or a full disk while an
// output or a checkpoint is written ends with a message naming the file, and the previous
// checkpoint stays as it was.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/child.hpp"
#include "../support/scratch.hpp"
#include "io/case_setup.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"

namespace {

namespace fs = std::filesystem;
using sg::testing::slurp;

const std::string kSteady = STILLGRID_SOURCE_DIR "/cases/naca0012_steady";

// About 0.5 s per run on one core: 30 cycles that do not converge (exit 2 when nothing fails).
const std::vector<std::string> kSmall = {"grid.ni=64",          "grid.nj=16",
                                         "grid.n_wake=8",       "multigrid.levels=2",
                                         "output.cgns=true",    "output.checkpoint_every=10",
                                         "solver.max_cycles=30"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// `stillgrid run <case> --set ... -q <extra>` with `limit` (if resource >= 0) on `resource`.
int run(const std::vector<std::string>& sets, const std::vector<std::string>& extra,
        const std::string& log, int resource = -1, rlim_t limit = 0) {
  std::vector<std::string> args = {"run", kSteady, "-q"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), extra.begin(), extra.end());
  return sg::testing::run_stillgrid(args, log, resource, limit);
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The files of a directory whose name ends in ".tmp" (left-over temporaries).
std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> t;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".tmp") t.push_back(e.path().filename().string());
  return t;
}

class Resources : public sg::testing::ScratchDirTest {};

// AddressSanitizer reserves terabytes of address space at start-up: an instrumented stillgrid
// (make sanitize) cannot start under an address-space limit, and its allocator reports a failed
// allocation itself instead of throwing std::bad_alloc.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif

}  // namespace

TEST_F(Resources, GridTooLargeForTheMemoryIsRefusedInOneLineBeforeAnyAllocation) {
  // The new user's command of issue 15. Under a 2 GB address-space limit: had the 3.6e9-cell grid
  // been allocated (its nodes alone are 86 GB), the run would end in an allocation failure.
  const std::string log = path("huge.log");
  EXPECT_EQ(run({"grid.ni=60000", "grid.nj=60000"}, {"-o", path("huge")}, log,
                kAsan ? -1 : RLIMIT_AS, rlim_t(2) << 30),
            1);
  const std::string text = slurp(log);
  std::printf("%s", text.c_str());
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_TRUE(has(text, "60000 x 60000 x 1 = 3.6e+09 cells needs about ")) << text;
  EXPECT_TRUE(has(text, "bytes per cell, memory_bytes_per_cell) but ")) << text;
  EXPECT_TRUE(has(text, " is available (")) << text;
  EXPECT_FALSE(has(text, "out of memory")) << text;
}

TEST_F(Resources, EstimateMatchesTheMemoryTheSolverReports) {
  // The estimate made before the grid exists against memory_bytes_per_cell of the run: at most
  // 10 % high (the probe's coarse levels carry relatively more ghost layers), never low.
  ASSERT_EQ(run(with(kSmall, {"grid.ni=256", "grid.nj=64", "grid.n_wake=32", "solver.max_cycles=1",
                              "multigrid.levels=4"}),
                {"-o", path("est")}, path("est.log")),
            2)
      << slurp(path("est.log"));
  std::ifstream in(path("est") + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  const sg::CaseConfig c = sg::load_case(kSteady, {"multigrid.levels=4"});
  const sg::MemoryEstimate e = sg::estimate_memory(c, {{256, 64, 1}}, true);
  const double reported = s["memory_bytes_per_cell"].get<double>();
  std::printf("  estimate %.1f bytes per cell, reported %.1f\n", e.bytes / e.cells, reported);
  EXPECT_EQ(e.cells, 256.0 * 64);
  EXPECT_GE(e.bytes / e.cells, reported);
  EXPECT_LE(e.bytes / e.cells, 1.10 * reported);
}

TEST_F(Resources, AnAllocationFailureLaterEndsWithAMessageAndExit1) {
  if (kAsan) GTEST_SKIP() << "ASan: no address-space limit, no std::bad_alloc";
  // About 0.6 GB for the solver passes the check (where that much is available) but not a 256 MB
  // address-space limit: the allocation fails after the check.
  const std::vector<std::string> sets = {"grid.ni=2048", "grid.nj=512", "grid.n_wake=256",
                                         "grid.smoothing=0", "multigrid.levels=2"};
  const sg::CaseConfig c = sg::load_case(kSteady, sets);
  const double need = sg::estimate_memory(c, {{2048, 512, 1}}, true).bytes;
  ASSERT_LT(need, sg::available_memory().bytes) << "this machine has too little memory";
  const std::string log = path("oom.log");
  EXPECT_EQ(run(sets, {"-o", path("oom")}, log, RLIMIT_AS, rlim_t(256) << 20), 1);
  const std::string text = slurp(log);
  std::printf("%s", text.c_str());
  EXPECT_TRUE(has(text, "stillgrid: error: out of memory: an allocation failed")) << text;
  EXPECT_FALSE(has(text, "terminate called")) << text;
}

TEST_F(Resources, FileSizeLimitWhileWritingTheSolutionKeepsTheCheckpoint) {
  // The sizes without a limit, then a limit between the checkpoint's and the CGNS file's: every
  // checkpoint is written, solution.cgns (HDF5) is not.
  const std::string ref = path("ref"), dir = path("run");
  ASSERT_EQ(run(kSmall, {"-o", ref}, path("ref.log")), 2) << slurp(path("ref.log"));
  const auto ck_size = fs::file_size(ref + "/checkpoint.bin");
  const auto cgns_size = fs::file_size(ref + "/solution.cgns");
  std::printf("  checkpoint %zu bytes, solution.cgns %zu bytes\n", std::size_t(ck_size),
              std::size_t(cgns_size));
  ASSERT_GT(cgns_size, ck_size + 4096);
  const std::string log = path("fsize.log");
  EXPECT_EQ(run(kSmall, {"-o", dir}, log, RLIMIT_FSIZE, (ck_size + cgns_size) / 2), 1);
  const std::string text = slurp(log);
  std::printf("%s", text.c_str());
  EXPECT_TRUE(has(text, "stillgrid: error: " + dir +
                            "/solution.cgns: closing (a full disk, or "
                            "a file-size limit, ulimit -f?): "))
      << text;
  EXPECT_TRUE(has(text, "the previous solution.cgns (if any) is kept")) << text;
  EXPECT_FALSE(fs::exists(dir + "/solution.cgns"));
  EXPECT_TRUE(temporaries(dir).empty());
  // The checkpoint of the end of the stage, intact (read_checkpoint checks size and checksum).
  EXPECT_EQ(sg::read_checkpoint(dir + "/checkpoint.bin").steady.cycles, 30);
}

TEST_F(Resources, FullDiskWhileWritingACheckpointKeepsThePreviousOne) {
  const std::string dir = path("disk");
  fs::create_directories(dir);
  // A run of 10 cycles: the size of the first checkpoint tells how small the disk must be.
  ASSERT_EQ(run(with(kSmall, {"solver.max_cycles=10"}), {"-o", path("ref")}, path("ref.log")), 2)
      << slurp(path("ref.log"));
  const auto ck_size = fs::file_size(path("ref") + "/checkpoint.bin");
  // A tmpfs in a mount namespace of this test process (its children see it; it goes when the
  // process ends) with room for one checkpoint and the history but not for a second checkpoint
  // beside the first. Where no tmpfs can be mounted (no CAP_SYS_ADMIN), /dev/full stands in for
  // the checkpoint's temporary file of a restart.
  const std::size_t disk = 3 * ck_size / 2 + 8192;
  const bool tmpfs =
      unshare(CLONE_NEWNS) == 0 && mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0 &&
      mount("tmpfs", dir.c_str(), "tmpfs", 0, fmt::format("size={}", disk).c_str()) == 0;
  std::printf("  full disk: %s\n", tmpfs ? fmt::format("tmpfs of {} bytes", disk).c_str()
                                         : "/dev/full as checkpoint.bin.tmp of a restart");
  const std::string log = path("disk.log");
  if (tmpfs) {
    EXPECT_EQ(run(kSmall, {"-o", dir}, log), 1);
  } else {
    ASSERT_EQ(run(with(kSmall, {"solver.max_cycles=10"}), {"-o", dir}, path("first.log")), 2);
    fs::create_symlink("/dev/full", dir + "/checkpoint.bin.tmp");
    EXPECT_EQ(run(kSmall, {"--restart", dir}, log), 1);
  }
  const std::string text = slurp(log);
  std::printf("%s", text.c_str());
  EXPECT_TRUE(has(text, "stillgrid: error: " + dir +
                            "/checkpoint.bin: write failed: No space "
                            "left on device; the previous checkpoint.bin (if any) is kept"))
      << text;
  EXPECT_TRUE(temporaries(dir).empty());
  // The checkpoint of cycle 10 stays, intact (read_checkpoint checks size and checksum).
  EXPECT_EQ(sg::read_checkpoint(dir + "/checkpoint.bin").steady.cycles, 10);
  if (tmpfs) umount(dir.c_str());
}
