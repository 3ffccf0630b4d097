// Every machine-readable output says where it came from: run --json carries the schema
// version, the tool version (the one --version prints), a UTC timestamp, the command
// line and the host.
#include <cstdio>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace glp {
namespace {

using test::CliRun;
using test::glparity;

TEST(CliProvenance, RunJsonSaysWhichVersionMadeItWhenWhereAndHow) {
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/directional.json";
  const std::string json_path = testing::TempDir() + "glparity-provenance.json";
  const CliRun r = glparity("run '" + scene + "' --backends reference-float --no-images -q --json '" + json_path + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(json_path);
  const nlohmann::json j = nlohmann::json::parse(f);
  std::remove(json_path.c_str());
  EXPECT_EQ(j.at("schema_version"), 1);
  const std::string version = j.at("tool_version");
  EXPECT_EQ(version.rfind("0.1.0", 0), 0u) << version;
  const CliRun v = glparity("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("glparity " + version), std::string::npos) << v.out << " vs " << version;
  EXPECT_TRUE(std::regex_match(j.at("timestamp").get<std::string>(),
                               std::regex(R"(20[0-9]{2}-[01][0-9]-[0-3][0-9]T[0-2][0-9]:[0-5][0-9]:[0-6][0-9]Z)")))
      << j.at("timestamp");
  const std::string command = j.at("command");
  EXPECT_NE(command.find(" run "), std::string::npos) << command;
  EXPECT_NE(command.find("directional.json"), std::string::npos) << command;
  EXPECT_NE(command.find("--backends reference-float"), std::string::npos) << command;
  EXPECT_FALSE(j.at("host").get<std::string>().empty());
}

}  // namespace
}  // namespace glp
