// --implementation NAME=KIND:PATH: another libOSMesa / libEGL / glvnd vendor file, given by
// path, checked beside the system's (gl/implementations.hpp, docs/implementations.md), and
// a libEGL for OpenGL ES 1.1 with the libGLESv1_CM beside it.
// Mesa's own libraries loaded again by explicit path must render bit for bit what the
// system evaluators render; a file that is no such library, or lacks an entry point, is a
// skip with dlopen's error or the symbol's name.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "core/errors.hpp"
#include "core/scene.hpp"
#include "gl/common_worker.hpp"
#include "gl/implementations.hpp"
#include "gl/selection.hpp"
#include "gl_skip.hpp"
#include "reference/samples.hpp"
#include "reference/terms.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::glparity;

std::string defaultScene() { return std::string(GLP_SOURCE_DIR) + "/scenes/default.json"; }
std::string testScene(const std::string& name) { return std::string(GLP_TEST_DIR) + "/scenes/" + name; }

/// The real path of the library the dynamic linker finds for `soname` (ldconfig's cache),
/// or "" when there is none.
std::string systemLibrary(const std::string& soname) {
  const CliRun r = test::runShell("/sbin/ldconfig -p 2>/dev/null || ldconfig -p 2>/dev/null");
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    const size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos || line.compare(a, soname.size() + 1, soname + " ") != 0) continue;
    const size_t arrow = line.find("=> ");
    if (arrow == std::string::npos) continue;
    std::error_code ec;
    const fs::path p = fs::canonical(line.substr(arrow + 3), ec);
    if (!ec) return p.string();
  }
  return "";
}

/// A scratch directory of the test, removed after it.
class Implementations : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("glparity-impl-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    gl::setPersistentWorkers(false);
    gl::stopWorkers();
    fs::remove_all(dir_);
  }
  /// A file that exists and is no shared library.
  std::string junkFile() {
    const fs::path p = dir_ / "junk.so";
    std::ofstream(p) << std::string(4096, 'x');
    return p.string();
  }
  fs::path dir_;
};

std::vector<std::string> ids(const EvaluatorSelection& sel) {
  std::vector<std::string> v;
  for (auto& b : sel.backends) v.push_back(b->id());
  return v;
}

bool has(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// ---- the argument ---------------------------------------------------------------------

TEST_F(Implementations, ArgumentIsNameKindPath) {
  const std::string file = junkFile();
  const gl::Implementation a = gl::parseImplementation("mesa-branch_2=osmesa:" + file);
  EXPECT_EQ(a.name, "mesa-branch_2");
  EXPECT_EQ(a.kind, gl::Implementation::Kind::Osmesa);
  EXPECT_EQ(a.path, file);
  ASSERT_EQ(a.childEnvironment().size(), 1u);
  EXPECT_EQ(a.childEnvironment()[0].first, "GLP_OSMESA_LIBRARY");
  EXPECT_EQ(a.childEnvironment()[0].second, file);
  EXPECT_EQ(gl::parseImplementation("v=egl:" + file).childEnvironment()[0].first, "GLP_EGL_LIBRARY");
  EXPECT_EQ(gl::parseImplementation("v=egl-vendor:" + file).childEnvironment()[0].first,
            "__EGL_VENDOR_LIBRARY_FILENAMES");
  // egl-gles1: the libEGL, and the GLES 1.1 library beside it ("" unsets: none there).
  std::vector<std::pair<std::string, std::string>> gles1 = gl::parseImplementation("g=egl-gles1:" + file).childEnvironment();
  ASSERT_EQ(gles1.size(), 2u);
  EXPECT_EQ(gles1[0], (std::pair<std::string, std::string>{"GLP_EGL_LIBRARY", file}));
  EXPECT_EQ(gles1[1], (std::pair<std::string, std::string>{"GLP_GLES1_LIBRARY", ""}));
  const fs::path beside = dir_ / "libGLESv1_CM.so";
  std::ofstream(beside) << "x";
  EXPECT_EQ(gl::parseImplementation("g=egl-gles1:" + file).gles1Library(), beside.string());
  const fs::path versioned = dir_ / "libGLESv1_CM.so.1";
  std::ofstream(versioned) << "x";
  EXPECT_EQ(gl::parseImplementation("g=egl-gles1:" + file).childEnvironment()[1].second, versioned.string())
      << "the soname first";
  // The path may hold ':' and '=' itself: only the first of each separates.
  const fs::path odd = dir_ / "a=b:c.so";
  std::ofstream(odd) << "x";
  EXPECT_EQ(gl::parseImplementation("o=egl:" + odd.string()).path, odd.string());
}

TEST_F(Implementations, BadArgumentsAreInputErrorsNamingTheOptionAndTheReason) {
  const std::string file = junkFile();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"osmesa:" + file, "no '='"},
      {"=osmesa:" + file, "name before '=' is empty"},
      {"Mesa=osmesa:" + file, "holds 'M'"},
      {"a.b=osmesa:" + file, "holds '.'"},
      {"a=" + file, "no ':'"},
      {"a=glx:" + file, "unknown KIND \"glx\""},
      {"a=egl-gles2:" + file, "known: osmesa, egl, egl-vendor, egl-gles1"},
      {"a=osmesa:", "PATH after \"osmesa:\" is empty"},
  };
  for (const auto& [arg, reason] : bad) {
    try {
      gl::parseImplementation(arg);
      ADD_FAILURE() << arg << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file, "--implementation") << arg;
      EXPECT_EQ(e.where, arg);
      EXPECT_NE(e.reason.find(reason), std::string::npos) << arg << ": " << e.what();
    }
  }
  // A path that does not exist: the file is named.
  const std::string missing = (dir_ / "no-such-lib.so").string();
  try {
    gl::parseImplementation("a=osmesa:" + missing);
    ADD_FAILURE() << "a missing path was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, missing);
    EXPECT_NE(e.reason.find("no such file"), std::string::npos) << e.what();
  }
  // A name given twice.
  try {
    gl::ImplementationEvaluators twice({"a=osmesa:" + file, "a=egl:" + file});
    ADD_FAILURE() << "a name given twice was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason.find("given twice"), std::string::npos) << e.what();
  }
}

// ---- the selection ----------------------------------------------------------------------

#if defined(GLP_HAVE_OSMESA) && defined(GLP_HAVE_EGL)

TEST_F(Implementations, SelectionAddsTheirEvaluatorsAsNamedOnes) {
  const std::string file = junkFile();  // selecting opens nothing
  const std::vector<std::string> impl = {"x=osmesa:" + file, "v=egl:" + file};
  // Every system evaluator (not named), then each implementation's, named.
  const EvaluatorSelection all = selectEvaluators("", {}, "all", impl);
  const std::vector<std::string> got = ids(all);
  for (const char* id : {"ff-osmesa-llvmpipe", "ff-egl-softpipe", "glsl-vertex-llvmpipe"}) EXPECT_TRUE(has(got, id)) << id;
  const std::vector<std::string> added = {"ff-osmesa-llvmpipe@x",     "ff-osmesa-softpipe@x",     "ff-egl-llvmpipe@v",
                                          "ff-egl-softpipe@v",        "glsl-vertex-llvmpipe@v",   "glsl-fragment-llvmpipe@v",
                                          "glsl-vertex-softpipe@v",   "glsl-fragment-softpipe@v"};
  for (const std::string& id : added) EXPECT_TRUE(has(got, id)) << id;
  for (size_t i = 0; i < all.backends.size(); ++i)
    EXPECT_EQ(all.requested[i], all.backends[i]->id().find('@') != std::string::npos) << all.backends[i]->id();
  EXPECT_FALSE(has(got, "ff-osmesa-llvmpipe-rgba8@x")) << "the 8-bit ones only by a name with rgba8";

  // Globs without '@' never take them; an unnamed implementation's evaluators come anyway.
  const std::vector<std::string> ff = ids(selectEvaluators("ff-*", {}, "all", {"x=osmesa:" + file}));
  EXPECT_EQ(ff, (std::vector<std::string>{"ff-osmesa-llvmpipe", "ff-osmesa-softpipe", "ff-egl-llvmpipe", "ff-egl-softpipe",
                                          "ff-osmesa-llvmpipe@x", "ff-osmesa-softpipe@x"}));
  // Naming one of an implementation takes only what is named of it.
  EXPECT_EQ(ids(selectEvaluators("reference-float,ff-osmesa-softpipe@x", {}, "all", impl)),
            (std::vector<std::string>{"reference-float", "ff-osmesa-softpipe@x", "ff-egl-llvmpipe@v", "ff-egl-softpipe@v",
                                      "glsl-vertex-llvmpipe@v", "glsl-fragment-llvmpipe@v", "glsl-vertex-softpipe@v",
                                      "glsl-fragment-softpipe@v"}));
  EXPECT_EQ(ids(selectEvaluators("glsl-*@v", {}, "all", impl)),
            (std::vector<std::string>{"glsl-vertex-llvmpipe@v", "glsl-fragment-llvmpipe@v", "glsl-vertex-softpipe@v",
                                      "glsl-fragment-softpipe@v", "ff-osmesa-llvmpipe@x", "ff-osmesa-softpipe@x"}));
  EXPECT_EQ(ids(selectEvaluators("*-rgba8@x", {}, "all", {"x=osmesa:" + file})),
            (std::vector<std::string>{"ff-osmesa-llvmpipe-rgba8@x", "ff-osmesa-softpipe-rgba8@x"}));
  // The sweep's grammar is the same one.
  EXPECT_EQ(ids(selectEvaluators("ff-osmesa-llvmpipe@x", {}, "ff-osmesa-llvmpipe", {"x=osmesa:" + file})),
            (std::vector<std::string>{"ff-osmesa-llvmpipe@x"}));

  // Items that name no evaluator of an implementation.
  for (const std::string& item : {std::string("ff-osmesa-llvmpipe@y"), std::string("glsl-vertex-llvmpipe@x"),
                                  std::string("ff-nothing@x")}) {
    try {
      selectEvaluators(item, {}, "all", {"x=osmesa:" + file});
      ADD_FAILURE() << item << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file, "--backends");
      EXPECT_EQ(e.where, item);
    }
  }
  EXPECT_THROW(selectEvaluators("ff-osmesa-llvmpipe@x"), InputError) << "no --implementation given";
}

// egl-gles1 adds the four GLES 1.1 evaluators; every EGL kind also has the ones that take
// the library's own renderer (no driver in the id), taken by their id. A library that
// makes no context (this file) counts as Mesa's: its unnamed evaluators and globs are the
// driver-pinned ones, which then report why they cannot run.
TEST_F(Implementations, EglGles1AndTheDriverFreeEvaluatorsAreSelected) {
  const std::string file = junkFile();
  const std::vector<std::string> impl = {"g=egl-gles1:" + file, "v=egl:" + file};
  EXPECT_EQ(ids(selectEvaluators("reference-float", {}, "all", impl)),
            (std::vector<std::string>{"reference-float", "ff-gles1-llvmpipe@g", "ff-gles1-softpipe@g",
                                      "ff-gles1-fixed-llvmpipe@g", "ff-gles1-fixed-softpipe@g", "ff-egl-llvmpipe@v",
                                      "ff-egl-softpipe@v", "glsl-vertex-llvmpipe@v", "glsl-fragment-llvmpipe@v",
                                      "glsl-vertex-softpipe@v", "glsl-fragment-softpipe@v"}));
  EXPECT_EQ(ids(selectEvaluators("ff-gles1-fixed@g,ff-egl@v,glsl-vertex@v,glsl-fragment@v,ff-egl-rgba8@v,ff-gles1@g",
                                 {}, "all", impl)),
            (std::vector<std::string>{"ff-gles1-fixed@g", "ff-egl@v", "glsl-vertex@v", "glsl-fragment@v",
                                      "ff-egl-rgba8@v", "ff-gles1@g"}));
  EXPECT_EQ(ids(selectEvaluators("*-fixed*@g", {}, "all", impl)),
            (std::vector<std::string>{"ff-gles1-fixed-llvmpipe@g", "ff-gles1-fixed-softpipe@g", "ff-egl-llvmpipe@v",
                                      "ff-egl-softpipe@v", "glsl-vertex-llvmpipe@v", "glsl-fragment-llvmpipe@v",
                                      "glsl-vertex-softpipe@v", "glsl-fragment-softpipe@v"}));
  // No 8-bit variants of the GLES 1.1 ones (8-bit already), and OSMesa has no driver-free one.
  EXPECT_THROW(selectEvaluators("ff-gles1-llvmpipe-rgba8@g", {}, "all", impl), InputError);
  EXPECT_THROW(selectEvaluators("ff-osmesa@x", {}, "all", {"x=osmesa:" + file}), InputError);
  gl::ImplementationEvaluators junk(impl);
  EXPECT_TRUE(junk.rendererIsMesaSoftware(0));
  EXPECT_TRUE(junk.rendererIsMesaSoftware(1));
  for (auto& b : selectEvaluators("ff-egl@v,glsl-fragment@v,ff-gles1@g", {}, "all", impl).backends)
    EXPECT_NE(b->description().find("the library's own renderer"), std::string::npos) << b->description();
}

// ---- loading, probed in a child -----------------------------------------------------------

TEST_F(Implementations, AFileThatIsNoLibraryIsUnavailableWithDlopensError) {
  const std::string file = junkFile();
  EvaluatorSelection sel = selectEvaluators(
      "ff-osmesa-llvmpipe@o,ff-egl-llvmpipe@e,glsl-vertex-llvmpipe@e,ff-egl@e,ff-gles1-fixed-llvmpipe@g,ff-gles1@g", {},
      "all", {"o=osmesa:" + file, "e=egl:" + file, "g=egl-gles1:" + file});
  ASSERT_EQ(sel.backends.size(), 6u);
  for (auto& b : sel.backends) {
    const std::optional<std::string> why = b->unavailableReason();
    ASSERT_TRUE(why.has_value()) << b->id() << " loaded a file that is no library";
    EXPECT_NE(why->find(b->id().find("osmesa") != std::string::npos ? "cannot open libOSMesa" : "cannot open libEGL"),
              std::string::npos)
        << *why;
    EXPECT_NE(why->find(file), std::string::npos) << "dlopen's error names the file: " << *why;
  }
}

TEST_F(Implementations, ALibraryThatLacksAnEntryPointIsUnavailableNamingIt) {
  EvaluatorSelection sel = selectEvaluators(
      "ff-osmesa-softpipe@p,ff-egl-softpipe@q,glsl-fragment-llvmpipe@q,glsl-vertex@q,ff-gles1-softpipe@r,ff-gles1-fixed@r",
      {}, "all",
      {std::string("p=osmesa:") + GLP_PARTIAL_GL_PATH, std::string("q=egl:") + GLP_PARTIAL_GL_PATH,
       std::string("r=egl-gles1:") + GLP_PARTIAL_GL_PATH});
  ASSERT_EQ(sel.backends.size(), 6u);
  for (auto& b : sel.backends) {
    const std::optional<std::string> why = b->unavailableReason();
    ASSERT_TRUE(why.has_value()) << b->id();
    const bool osmesa = b->id().find("osmesa") != std::string::npos;
    EXPECT_NE(why->find(osmesa ? "lacks OSMesaCreateContextAttribs)" : "lacks eglGetPlatformDisplay)"), std::string::npos)
        << "only the missing entry point is named: " << *why;
    EXPECT_NE(why->find(GLP_PARTIAL_GL_PATH), std::string::npos) << *why;
  }
}

// ---- Mesa's own libraries again, by path: bit for bit -------------------------------------

/// Renders every variant of the default scene with `a` and `b` and expects the same
/// passes, float for float (compared as bits); returns how many values were compared.
size_t expectSameRenders(Backend& a, Backend& b) {
  size_t compared = 0;
  for (const Scene& scene : loadSceneFile(defaultScene())) {
    if (a.notApplicable(scene)) continue;
    const SampleSet samples =
        rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
    const std::vector<Pass> passes = makePasses(scene.state);
    const RenderOutput ra = a.render(scene, samples, passes), rb = b.render(scene, samples, passes);
    EXPECT_EQ(ra.renderer, rb.renderer) << scene.name;
    EXPECT_EQ(ra.version, rb.version) << scene.name;
    EXPECT_EQ(ra.passes.size(), passes.size());
    EXPECT_EQ(rb.passes.size(), passes.size());
    for (size_t p = 0; p < passes.size() && p < ra.passes.size() && p < rb.passes.size(); ++p) {
      EXPECT_EQ(ra.passes[p].size(), rb.passes[p].size());
      if (ra.passes[p].size() != rb.passes[p].size()) continue;
      size_t first = ra.passes[p].size();
      for (size_t i = 0; i < ra.passes[p].size() && first == ra.passes[p].size(); ++i)
        if (std::memcmp(&ra.passes[p][i], &rb.passes[p][i], sizeof(float)) != 0) first = i;
      EXPECT_EQ(first, ra.passes[p].size()) << scene.name << ", pass " << passes[p].term.label() << ": " << a.id()
                                            << " " << ra.passes[p][first] << " vs " << b.id() << " "
                                            << rb.passes[p][first];
      compared += ra.passes[p].size();
    }
  }
  return compared;
}

/// The pairs "<id>" / "<id>@again" of `spec_ids` with `impl`; skips when one cannot run.
void expectAgainMatches(const std::vector<std::string>& spec_ids, const std::string& impl) {
  std::string spec;
  for (const std::string& id : spec_ids) spec += id + "," + id + "@again,";
  spec.pop_back();
  EvaluatorSelection sel = selectEvaluators(spec, {}, "all", {impl});
  ASSERT_EQ(sel.backends.size(), 2 * spec_ids.size());
  for (auto& b : sel.backends)
    if (auto why = b->unavailableReason()) GLP_SKIP_WITHOUT_GL(b->id() << ": " << *why);
  for (size_t k = 0; k < spec_ids.size(); ++k) {
    Backend& system = *sel.backends[2 * k];
    Backend& again = *sel.backends[2 * k + 1];
    ASSERT_EQ(again.id(), system.id() + "@again");
    EXPECT_GT(expectSameRenders(system, again), size_t(10000)) << system.id();
  }
}

TEST_F(Implementations, SystemLibOSMesaByPathRendersBitForBitAsTheSystemEvaluators) {
  const std::string lib = systemLibrary("libOSMesa.so.8");
  if (lib.empty()) GLP_SKIP_WITHOUT_GL("no libOSMesa.so.8 in the dynamic linker's cache");
  expectAgainMatches({"ff-osmesa-llvmpipe", "ff-osmesa-softpipe"}, "again=osmesa:" + lib);
}

TEST_F(Implementations, ACopyOfLibOSMesaElsewhereRendersBitForBitInPersistentWorkers) {
  // Another file (another inode): the dynamic linker maps a second copy, not the one
  // the system evaluators use; and through the persistent workers run and sweep use.
  const std::string lib = systemLibrary("libOSMesa.so.8");
  if (lib.empty()) GLP_SKIP_WITHOUT_GL("no libOSMesa.so.8 in the dynamic linker's cache");
  const fs::path copy = dir_ / "libOSMesa.so.8";
  fs::copy_file(lib, copy);
  gl::setPersistentWorkers(true);
  expectAgainMatches({"ff-osmesa-llvmpipe"}, "again=osmesa:" + copy.string());
}

TEST_F(Implementations, SystemLibEGLByPathRendersBitForBitAsTheSystemEvaluators) {
  const std::string lib = systemLibrary("libEGL.so.1");
  if (lib.empty()) GLP_SKIP_WITHOUT_GL("no libEGL.so.1 in the dynamic linker's cache");
  expectAgainMatches({"ff-egl-llvmpipe", "ff-egl-softpipe", "glsl-vertex-llvmpipe", "glsl-fragment-softpipe"},
                     "again=egl:" + lib);
}

TEST_F(Implementations, SystemLibEGLAndGLESv1CMByPathRenderTheGles1EvaluatorsBitForBit) {
  const std::string lib = systemLibrary("libEGL.so.1");
  if (lib.empty()) GLP_SKIP_WITHOUT_GL("no libEGL.so.1 in the dynamic linker's cache");
  const gl::Implementation impl = gl::parseImplementation("again=egl-gles1:" + lib);
  if (impl.gles1Library().empty()) GLP_SKIP_WITHOUT_GL("no libGLESv1_CM beside " << lib);
  expectAgainMatches({"ff-gles1-llvmpipe", "ff-gles1-softpipe", "ff-gles1-fixed-llvmpipe", "ff-gles1-fixed-softpipe"},
                     "again=egl-gles1:" + lib);
}

// The evaluators without a driver in their id render on whatever renderer the library
// gives; Mesa's libEGL, with no GPU and no GALLIUM_DRIVER, gives llvmpipe, so each must
// render bit for bit as its llvmpipe counterpart of the system.
TEST_F(Implementations, TheDriverFreeEvaluatorsOfMesasLibEGLRenderAsItsLlvmpipeOnes) {
  const std::string lib = systemLibrary("libEGL.so.1");
  if (lib.empty()) GLP_SKIP_WITHOUT_GL("no libEGL.so.1 in the dynamic linker's cache");
  if (const char* d = std::getenv("GALLIUM_DRIVER"); d && std::string(d) != "llvmpipe")
    GTEST_SKIP() << "GALLIUM_DRIVER=" << d << " chooses the library's renderer";
  EvaluatorSelection sel = selectEvaluators(
      "ff-egl-llvmpipe,ff-egl@e,glsl-vertex-llvmpipe,glsl-vertex@e,glsl-fragment-llvmpipe,glsl-fragment@e,"
      "ff-gles1-llvmpipe,ff-gles1@g,ff-gles1-fixed-llvmpipe,ff-gles1-fixed@g",
      {}, "all", {"e=egl:" + lib, "g=egl-gles1:" + lib});
  ASSERT_EQ(sel.backends.size(), 10u);
  for (auto& b : sel.backends)
    if (auto why = b->unavailableReason()) GLP_SKIP_WITHOUT_GL(b->id() << ": " << *why);
  for (size_t k = 0; k < sel.backends.size(); k += 2) {
    Backend& system = *sel.backends[k];
    Backend& own = *sel.backends[k + 1];
    ASSERT_EQ(own.id().substr(0, own.id().find('@')) + "-llvmpipe", system.id());
    EXPECT_GT(expectSameRenders(system, own), size_t(10000)) << own.id();
    const Scene scene = loadSceneFile(defaultScene())[0];
    const SampleSet samples =
        rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
    EXPECT_NE(own.render(scene, samples, makePasses(scene.state)).renderer.find("llvmpipe"), std::string::npos)
        << own.id() << " reports the renderer it got";
  }
  // Mesa's renderer: the unnamed evaluators and the globs are the driver-pinned ones.
  gl::ImplementationEvaluators mesa({"e=egl:" + lib, "g=egl-gles1:" + lib});
  EXPECT_TRUE(mesa.rendererIsMesaSoftware(0));
  EXPECT_TRUE(mesa.rendererIsMesaSoftware(1));
  const std::vector<std::string> unnamed = ids(selectEvaluators("reference-float", {}, "all", {"e=egl:" + lib}));
  EXPECT_TRUE(has(unnamed, "ff-egl-llvmpipe@e"));
  EXPECT_FALSE(has(unnamed, "ff-egl@e"));
}

TEST_F(Implementations, MesasGlvndVendorFileRendersBitForBitAsTheSystemEvaluators) {
  const std::string vendor = "/usr/share/glvnd/egl_vendor.d/50_mesa.json";
  if (!fs::exists(vendor)) GLP_SKIP_WITHOUT_GL("no " << vendor);
  expectAgainMatches({"ff-egl-llvmpipe", "glsl-vertex-softpipe"}, "again=egl-vendor:" + vendor);
}

// ---- the command line -------------------------------------------------------------------

TEST_F(Implementations, RunJsonOfTheSystemLibOSMesaAgainIsTheSystemsTermForTerm) {
  const std::string lib = systemLibrary("libOSMesa.so.8");
  if (lib.empty()) GLP_SKIP_WITHOUT_GL("no libOSMesa.so.8 in the dynamic linker's cache");
  const fs::path json = dir_ / "r.json";
  const CliRun r = glparity("run --implementation 'again=osmesa:" + lib + "' --backends 'ff-osmesa-*' --json '" +
                            json.string() + "'");
  if (r.code == 3) GLP_SKIP_WITHOUT_GL(r.out);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* id : {"ff-osmesa-llvmpipe@again", "ff-osmesa-softpipe@again"})
    EXPECT_NE(r.out.find(id), std::string::npos) << r.out;
  std::ifstream f(json);
  const nlohmann::json j = nlohmann::json::parse(f);
  auto key = [](nlohmann::json res) {
    res.erase("backend");
    res.erase("time_ms");
    return res;
  };
  size_t compared = 0;
  for (const auto& a : j.at("results")) {
    const std::string id = a.at("backend");
    if (id.find('@') != std::string::npos) continue;
    size_t found = 0;
    for (const auto& b : j.at("results"))
      if (b.at("backend") == id + "@again" && b.at("scene") == a.at("scene") && b.at("label") == a.at("label")) {
        ++found;
        EXPECT_EQ(key(a), key(b)) << id << " " << a.at("scene") << " " << a.at("label");
        if (a.at("status") == "pass") ++compared;
      }
    EXPECT_EQ(found, 1u) << id << " " << a.at("scene") << " " << a.at("label");
  }
  EXPECT_GT(compared, 10u);
}

TEST_F(Implementations, CommandLineExitCodes) {
  const std::string junk = junkFile(), scene = "'" + testScene("directional.json") + "'";
  // Named and unloadable: a skip with dlopen's reason, exit 3; so without --backends too.
  CliRun r = glparity("run " + scene + " --backends reference-float,ff-osmesa-llvmpipe@b --implementation 'b=osmesa:" +
                      junk + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("requested evaluator ff-osmesa-llvmpipe@b is unavailable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(junk), std::string::npos) << r.out;
  r = glparity("run " + scene + " --backends reference-float --implementation 'b=egl:" + junk + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("glsl-fragment-softpipe@b"), std::string::npos) << r.out;
  r = glparity("run " + scene + " --backends ff-gles1-fixed@b --implementation 'b=egl-gles1:" + junk + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("requested evaluator ff-gles1-fixed@b is unavailable"), std::string::npos) << r.out;
  r = glparity("backends --implementation 'g=egl-gles1:" + junk + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("ff-gles1-fixed-softpipe@g"), std::string::npos) << r.out;
  r = glparity("backends --implementation 'b=osmesa:" + std::string(GLP_PARTIAL_GL_PATH) + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("OSMesaCreateContextAttribs"), std::string::npos) << r.out;
  // Bad arguments: exit 2 naming the option (or the missing file) and the reason, on
  // every subcommand that takes it.
  const std::string missing = (dir_ / "none.so").string();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"run " + scene + " --implementation nameless", "--implementation: nameless: no '='"},
      {"sweep --include 'corpus.attenuation_*' --out '" + (dir_ / "s").string() + "' --implementation 'a=vk:" + junk + "'",
       "unknown KIND \"vk\""},
      {"explain " + scene + " --pixel 1,1 --implementation 'Big=osmesa:" + junk + "'", "holds 'B'"},
      {"backends --implementation 'a=egl:'", "PATH after \"egl:\" is empty"},
      {"run " + scene + " --implementation 'a=osmesa:" + missing + "'", missing + ": no such file"},
      {"run " + scene + " --implementation 'a=osmesa:" + junk + "' --implementation 'a=egl:" + junk + "'",
       "given twice"},
      {"run " + scene + " --backends 'ff-osmesa-llvmpipe@zz' --implementation 'a=osmesa:" + junk + "'",
       "no --implementation is named \"zz\""},
  };
  for (const auto& [args, message] : bad) {
    r = glparity(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "s")) << "a refused sweep writes nothing";
}

TEST_F(Implementations, SweepAndExplainTakeTheirEvaluators) {
  const std::string lib = systemLibrary("libOSMesa.so.8");
  if (lib.empty()) GLP_SKIP_WITHOUT_GL("no libOSMesa.so.8 in the dynamic linker's cache");
  const std::string impl = " --implementation 'again=osmesa:" + lib + "'";
  CliRun r = glparity("explain '" + testScene("spot_cutoff_15.json") + "' --pixel 32,32 --backends ff-osmesa-llvmpipe@again" +
                      impl);
  if (r.code == 3) GLP_SKIP_WITHOUT_GL(r.out);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ff-osmesa-llvmpipe@again"), std::string::npos) << r.out;
  const fs::path out = dir_ / "sweep", csv = dir_ / "s.csv";
  r = glparity("sweep --include 'corpus.attenuation_*' --backends ff-osmesa-llvmpipe,ff-osmesa-llvmpipe@again --out '" +
               out.string() + "' --csv '" + csv.string() + "'" + impl);
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream f(csv);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("ff-osmesa-llvmpipe@again"), std::string::npos) << text.substr(0, 2000);
}

#endif  // GLP_HAVE_OSMESA && GLP_HAVE_EGL

}  // namespace
}  // namespace glp
