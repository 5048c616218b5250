// The exit status of bad command lines (README "Running cases"): a missing case, an unknown
// option or subcommand and a missing option value are bad input, exit status 1 with CLI11's
// message on stderr; --help is not an error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "../support/scratch.hpp"

namespace {

class CommandLine : public sg::testing::ScratchDirTest {
 protected:
  // Exit status of `stillgrid <args>`, its output in out_.
  int status(const std::string& args) {
    const std::string log = path("out.log");
    const int s =
        std::system((std::string(STILLGRID_EXE) + " " + args + " > " + log + " 2>&1").c_str());
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    out_ = ss.str();
    std::printf("  stillgrid %s -> %d: %s", args.c_str(), WEXITSTATUS(s),
                out_.substr(0, 120).c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  }
  std::string out_;
};

}  // namespace

TEST_F(CommandLine, BadCommandLinesExitWithStatus1) {
  const std::string steady = STILLGRID_SOURCE_DIR "/cases/naca0012_steady";
  EXPECT_EQ(status("run"), 1);  // no case
  EXPECT_NE(out_.find("case is required"), std::string::npos) << out_;
  EXPECT_EQ(status("run " + steady + " --no-such-option"), 1);
  EXPECT_NE(out_.find("--no-such-option"), std::string::npos) << out_;
  EXPECT_EQ(status("run " + steady + " --set"), 1);  // an option without its value
  EXPECT_EQ(status(""), 1);                          // no subcommand
  EXPECT_EQ(status("no-such-command"), 1);
  EXPECT_EQ(status("flutter"), 1);
  EXPECT_EQ(status("run " + path("no_such_case")), 1);  // an InputError, as before
  EXPECT_NE(out_.find("stillgrid: error: "), std::string::npos) << out_;
  // The boundary's wall methods, checked before anything is written.
  const std::string agard = STILLGRID_SOURCE_DIR "/cases/agard445";
  EXPECT_EQ(status("boundary " + agard + " --methods transpiration,slip -o " + path("b")), 1);
  EXPECT_NE(out_.find("'slip' is not a wall method"), std::string::npos) << out_;
  EXPECT_EQ(status("boundary " + agard +
                   " --methods transpiration2,moving-grid,transpiration2 -o " + path("b")),
            1);
  EXPECT_NE(out_.find("'transpiration2' is given twice"), std::string::npos) << out_;
  EXPECT_FALSE(std::ifstream(path("b")).good());
}

TEST_F(CommandLine, HelpIsNotAnError) {
  EXPECT_EQ(status("--help"), 0);
  EXPECT_NE(out_.find("run"), std::string::npos);
  EXPECT_EQ(status("run --help"), 0);
  EXPECT_NE(out_.find("--restart"), std::string::npos);
}
