// Helpers of the sweep tests that run the glparity executable.
#pragma once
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

#include "selection.hpp"

namespace glp::sweep_test {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out;  // stdout + stderr
};

/// Runs `glparity ARGS` (the shell sees ARGS), with `env` assignments in front.
inline CliRun glparity(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + (env.empty() ? "" : " ") + "'" + std::string(GLP_CLI_PATH) + "' " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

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
