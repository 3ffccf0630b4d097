// Bad input end to end: every file of tests/bad_scenes/expected.json given to
// the glparity executable ends with its documented exit code and a message on stderr
// naming the file, the place and the reason, writes no report and leaves an existing
// report alone. test_bad_input.cpp checks the same files through the library.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <cctype>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "core/shell_word.hpp"
#include <nlohmann/json.hpp>

namespace glp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CliResult {
  int code = -1;  // exit status; -1 for a signal
  int signal = 0;
  std::string err;  // stderr
  std::string out;  // stdout
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs glparity with `args`, stdout and stderr kept apart (stderr through a file).
CliResult glparity(const std::string& args, const fs::path& err_file) {
  const std::string cmd = shellWord(GLP_CLI_PATH) + " " + args + " 2>" + shellWord(err_file.string());
  CliResult r;
  const test::CliRun s = test::runShell(cmd);  // a signal shows as the shell's exit 128 + N
  r.code = s.code;
  r.signal = s.signal;
  r.out = s.out;
  r.err = slurp(err_file);
  return r;
}

class CliBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("glparity-cli-bad-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

json corpusList() {
  return json::parse(slurp(fs::path(GLP_TEST_DIR) / "bad_scenes" / "expected.json"));
}

/// The files of expected.json (one ctest entry each, so they run in parallel).
std::vector<std::string> corpusFiles() {
  std::vector<std::string> files;
  const json list = corpusList();
  for (const json& e : list.at("files")) files.push_back(e.at("file").get<std::string>());
  return files;
}

class CliBadFile : public CliBadInput, public ::testing::WithParamInterface<std::string> {};

TEST_P(CliBadFile, ExitsWithItsCodeAndMessageAndWritesNothing) {
  const std::string file = GetParam();
  json entry;
  const json list = corpusList();
  for (const json& e : list.at("files"))
    if (e.at("file") == file) entry = e;
  ASSERT_FALSE(entry.is_null());
  const fs::path bad = fs::path(GLP_TEST_DIR) / "bad_scenes";
  const fs::path report = dir_ / "report.json";
  const std::string old_report = "{\"old\": true}\n";
  std::ofstream(report, std::ios::binary) << old_report;
  const fs::path images = dir_ / "images";
  // --backends reference-float: nothing may reach an evaluator anyway; this keeps a
  // wrongly accepted file from spending minutes in the GL evaluators.
  const CliResult r = glparity("run " + shellWord((bad / file).string()) + " --backends reference-float --json " +
                                   shellWord(report.string()) + " --out " + shellWord(images.string()) + " -q",
                               dir_ / "stderr.txt");
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "\n" << r.err;
  EXPECT_EQ(r.code, entry.at("exit").get<int>()) << r.err;
  for (const json& c : entry.at("contains"))
    EXPECT_NE(r.err.find(c.get<std::string>()), std::string::npos)
        << "stderr: " << r.err << "\nlacks: " << c.get<std::string>();
  // One message, no stack trace or sanitizer noise.
  EXPECT_LT(r.err.size(), 2000u) << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout of a refused run: " << r.out;
  EXPECT_EQ(slurp(report), old_report) << "the refused run touched the existing report";
  EXPECT_FALSE(fs::exists(images)) << "the refused run wrote images";
  for (const auto& de : fs::directory_iterator(dir_)) {
    const std::string name = de.path().filename().string();
    EXPECT_TRUE(name == "report.json" || name == "stderr.txt") << "left behind: " << name;
  }
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n;
  for (char c : info.param) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, CliBadFile, ::testing::ValuesIn(corpusFiles()), testName);

TEST(CliBadInputCorpus, HasAtLeastFortyFiles) { EXPECT_GE(corpusFiles().size(), 40u); }

}  // namespace
}  // namespace glp
