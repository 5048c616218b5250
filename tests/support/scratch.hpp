// Test helpers shared by the I/O tests: a per-test scratch directory and the message of an
// expected InputError.
#pragma once
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace sg::testing {

// A scratch directory per test, named after suite, test and process (tests may run in
// parallel), removed afterwards.
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           fmt::format("sg_{}_{}_{}", info->test_suite_name(), info->name(), getpid());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

// The message of the InputError that f throws (printed, so that the test log shows every message
// checked), or a marker that none was thrown.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    std::printf("  message: %s\n", e.what());
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace sg::testing
