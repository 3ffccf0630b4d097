// Environment faults end to end: with no usable EGL, the EGL evaluators are
// skipped with the reason (exit 0 when nobody asked for them), and naming one is exit 3
// with a message naming it; the other evaluators still run.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <nlohmann/json.hpp>

#include "gl_skip.hpp"
#include "gl/selection.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using CliResult = test::CliRun;

CliResult glparity(const std::string& env, const std::string& args) { return test::glparity(args, env); }

// glvnd finds no EGL vendor library: EGL is there but can make no display.
const char* kNoEgl = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json";

TEST(CliFaults, NoEglSkipsTheEglEvaluatorsWithTheReasonAndTheRestRuns) {
  auto osmesa = selectBackends("ff-osmesa-llvmpipe");
  if (auto why = osmesa.backends.at(0)->unavailableReason()) GLP_SKIP_WITHOUT_GL("OSMesa: " << *why);
  const fs::path dir = fs::temp_directory_path() / ("glparity-faults-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path js = dir / "r.json";
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/directional.json";
  const CliResult r = glparity(kNoEgl, "run '" + scene + "' --no-images -q --json '" + js.string() + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream in(js);
  ASSERT_TRUE(in.good()) << r.out;
  const json j = json::parse(in);
  int egl = 0, osmesa_ran = 0;
  for (const json& b : j.at("backends")) {
    const std::string id = b.at("id");
    if (id.find("egl") != std::string::npos || id.rfind("glsl", 0) == 0) {
      ++egl;
      EXPECT_EQ(b.at("status"), "skip") << id;
      EXPECT_FALSE(b.at("reason").get<std::string>().empty()) << id;
    }
    if (id.rfind("ff-osmesa", 0) == 0) {
      EXPECT_EQ(b.at("status"), "pass") << id;
      ++osmesa_ran;
    }
  }
  EXPECT_GE(egl, 6);
  EXPECT_EQ(osmesa_ran, 2);
  fs::remove_all(dir);
}

TEST(CliFaults, NamingAnEglEvaluatorWithoutEglIsExitThree) {
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/directional.json";
  const CliResult r = glparity(kNoEgl, "run '" + scene + "' --no-images -q --backends glsl-vertex-llvmpipe");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("requested evaluator glsl-vertex-llvmpipe is unavailable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("EGL"), std::string::npos) << r.out;
}

// libOSMesa is opened on first use, from $GLP_OSMESA_LIBRARY when set: one that cannot
// be opened makes the OSMesa evaluators unavailable with dlopen's reason, and the others
// run.
TEST(CliFaults, AnOsmesaLibraryThatCannotBeOpenedMakesOnlyTheOsmesaEvaluatorsUnavailable) {
  const std::string env = "GLP_OSMESA_LIBRARY=/nonexistent/libOSMesa.so";
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/directional.json";
  const CliResult named = glparity(env, "run '" + scene + "' --no-images -q --backends ff-osmesa-llvmpipe");
  EXPECT_EQ(named.code, 3) << named.out;
  EXPECT_NE(named.out.find("/nonexistent/libOSMesa.so"), std::string::npos) << named.out;
  // Not named (the default set): skipped with the reason, and the run passes.
  const fs::path js = fs::temp_directory_path() / ("glparity-no-osmesa-" + std::to_string(::getpid()) + ".json");
  const CliResult rest = glparity(env, "run '" + scene + "' --no-images -q --json '" + js.string() + "'");
  EXPECT_EQ(rest.code, 0) << rest.out;
  std::ifstream in(js);
  ASSERT_TRUE(in.good()) << rest.out;
  int skipped = 0, passed = 0;
  const json report = json::parse(in);
  for (const json& b : report.at("backends")) {
    const std::string id = b.at("id");
    if (id.rfind("ff-osmesa", 0) == 0) {
      EXPECT_EQ(b.at("status"), "skip") << id;
      EXPECT_NE(b.at("reason").get<std::string>().find("/nonexistent/libOSMesa.so"), std::string::npos) << id;
      ++skipped;
    } else if (b.at("status") == "pass") {
      ++passed;
    }
  }
  EXPECT_EQ(skipped, 2);
  EXPECT_GE(passed, 1);
  fs::remove(js);
}

// OpenImageIO is loaded only to write an image (report/image_module.hpp): without its
// module, everything that writes no image runs, and a run that would write images is
// refused before it writes anything, naming the module's path.
TEST(CliFaults, WithoutTheImageModuleOnlyCommandsThatWriteImagesAreRefused) {
  const std::string env = "GLP_IMAGE_MODULE=/nonexistent/libglparity_oiio.so";
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/directional.json";
  const fs::path dir = fs::temp_directory_path() / ("glparity-no-image-module-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  EXPECT_EQ(glparity(env, "--version").code, 0);
  const CliResult backends = glparity(env, "backends --backends reference-float");
  EXPECT_EQ(backends.code, 0) << backends.out;
  const CliResult no_images = glparity(env, "run '" + scene + "' --backends reference-float --no-images -q");
  EXPECT_EQ(no_images.code, 0) << no_images.out;
  const CliResult state = glparity(env, "state '" + scene + "'");
  EXPECT_EQ(state.code, 0) << state.out;

  const CliResult images = glparity(env, "run '" + scene + "' --backends reference-float -q --out '" + dir.string() + "'");
  EXPECT_EQ(images.code, 2) << images.out;
  EXPECT_NE(images.out.find("/nonexistent/libglparity_oiio.so"), std::string::npos) << images.out;
  EXPECT_NE(images.out.find("image module"), std::string::npos) << images.out;
  size_t files = 0;
  std::error_code ec;
  if (fs::exists(dir, ec))
    for (auto& e : fs::recursive_directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 0u) << "nothing is written before the refusal";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace glp
