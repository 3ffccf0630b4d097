// Helpers of the sweep tests that run the glparity executable.
#pragma once
#include "cli_run.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "gl/selection.hpp"

namespace glp::sweep_test {

namespace fs = std::filesystem;

using test::CliRun;
using test::glparity;  // stdout + stderr

inline std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::string userGlsl(const std::string& name) { return std::string(GLP_TEST_DIR) + "/user_glsl/" + name + ".vert"; }

/// Why evaluator `id` cannot run here, or nullopt.
inline std::optional<std::string> unavailable(const std::string& id) {
  auto sel = selectBackends(id);
  return sel.backends.at(0)->unavailableReason();
}

/// A fresh temporary directory per test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("glparity-sweep-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

}  // namespace glp::sweep_test
