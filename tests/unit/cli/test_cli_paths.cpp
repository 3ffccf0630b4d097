// File and folder names end to end: every glparity command that takes a path (scene files,
// the meshes they name, --user-glsl shaders, case lists, baselines, results files, corpus
// folders, and every output: --out, --json, --junit, --csv, --failures, --plot, --html,
// -o, --write-scenes) works with bare names, ./ names, absolute names, names with spaces
// and non-ASCII characters, symbolic links to a scene file and to a folder, and from
// another working directory. None of them may end in exit code 4 (an internal error is a
// bug); outputs land where they were asked for; a command refused for a bad path exits 2,
// writes nothing and leaves earlier outputs alone. The evaluators are the cheapest that
// do the job: the reference in float, GL (llvmpipe) only for a user's GLSL shader.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tools/sweep/cases.hpp"
#include "cli_run.hpp"
#include "gl_skip.hpp"
#include "core/shell_word.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One shell word per argument.
std::string words(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + shellWord(a);
  return s;
}

/// The folder tree every test runs in (under a fresh temporary folder ROOT):
///   ROOT/scenes ü/Szene ü.json        a small sphere scene
///   ROOT/scenes ü/spot.json           a mesh-file scene (mesh "meshes/panel.obj", relative)
///   ROOT/scenes ü/meshes/panel.obj
///   ROOT/scenes ü/Netz ü.json         a mesh-file scene whose mesh is "Netze ü/Platte ü.obj"
///   ROOT/scenes ü/Netze ü/Platte ü.obj
///   ROOT/scenes ü/link ü.json  ->  Szene ü.json                  (a link in the same folder)
///   ROOT/linkdir               ->  scenes ü                      (a link to the folder)
///   ROOT/elsewhere/spot-link.json -> ROOT/scenes ü/spot.json     (a link from another folder:
///                                     the mesh is found beside the file it links to)
///   ROOT/shaders ü/korrekt ü.vert     a user GLSL shader
///   ROOT/out dir ü/                   outputs
///   ROOT/blocker                      a regular file: no output can be made under it
class CliPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("glparity-cli-paths-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    scenes_ = root_ / "scenes ü";
    elsewhere_ = root_ / "elsewhere";
    out_ = root_ / "out dir ü";
    for (const fs::path& d : {scenes_ / "meshes", scenes_ / "Netze ü", elsewhere_, out_, root_ / "shaders ü"})
      fs::create_directories(d);
    const fs::path src = fs::path(GLP_TEST_DIR) / "scenes";
    fs::copy_file(src / "directional.json", scenes_ / "Szene ü.json");
    fs::copy_file(src / "mesh_obj.json", scenes_ / "spot.json");
    fs::copy_file(src / "meshes" / "panel.obj", scenes_ / "meshes" / "panel.obj");
    fs::copy_file(src / "meshes" / "panel.obj", scenes_ / "Netze ü" / "Platte ü.obj");
    json netz = json::parse(slurp(src / "mesh_obj.json"));
    netz["mesh"]["path"] = "Netze ü/Platte ü.obj";
    std::ofstream(scenes_ / "Netz ü.json", std::ios::binary) << netz.dump(2) << "\n";
    fs::create_symlink("Szene ü.json", scenes_ / "link ü.json");
    fs::create_directory_symlink("scenes ü", root_ / "linkdir");
    fs::create_symlink(scenes_ / "spot.json", elsewhere_ / "spot-link.json");
    fs::copy_file(fs::path(GLP_TEST_DIR) / "user_glsl" / "correct.vert", root_ / "shaders ü" / "korrekt ü.vert");
    std::ofstream(root_ / "blocker", std::ios::binary) << "a file, not a folder\n";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }

  /// Runs `glparity ARGS` (each one shell word) in the folder `cwd`, stdout and stderr together.
  test::CliRun in(const fs::path& cwd, const std::vector<std::string>& args) {
    last_ = "cd " + shellWord(cwd.string()) + " && glparity " + words(args);
    return test::runShell("cd " + shellWord(cwd.string()) + " && " + test::cliCommand(words(args)) + " 2>&1");
  }

  /// The command ran to its end with exit code `want` and reported no internal error.
  void expectCode(const test::CliRun& r, int want) {
    EXPECT_NE(r.code, 4) << "internal error (a bug): " << last_ << "\n" << r.out;
    EXPECT_EQ(r.code, want) << last_ << "\n" << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << last_ << "\n" << r.out;
  }

  /// No temporary file of an atomic write is left anywhere under ROOT.
  void expectNoTemporaries() {
    for (const auto& e : fs::recursive_directory_iterator(root_)) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.find(".tmp"), std::string::npos) << "left behind: " << e.path();
    }
  }

  fs::path root_, scenes_, elsewhere_, out_;
  std::string last_;
};

bool hasPng(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".png") return true;
  return false;
}

/// The cases of a `glparity run --json` report: their names, in order; and each case's
/// images folder (as the report names it, relative to the run's working directory
/// `cwd`) must lie in `images` and hold PNG files, or be null when `images` is empty.
std::vector<std::string> checkRunReport(const fs::path& report, const fs::path& cwd, const std::string& images) {
  std::vector<std::string> names;
  const json j = json::parse(slurp(report));
  for (const json& c : j.at("cases")) {
    names.push_back(c.at("scene").get<std::string>());
    const json& dir = c.at("images_dir");
    if (images.empty()) {
      EXPECT_TRUE(dir.is_null()) << dir;
      continue;
    }
    EXPECT_EQ(dir.get<std::string>().rfind(images + "/", 0), 0u) << dir << " is not in " << images;
    EXPECT_TRUE(hasPng(cwd / dir.get<std::string>())) << "no images in " << dir;
  }
  return names;
}

TEST_F(CliPaths, RunTakesEveryFormOfSceneAndOutputPath) {
  // Bare names with spaces and ü, a ./ link beside the scene, a mesh named by a path with
  // spaces; the outputs in a folder given relative to the scenes' folder.
  expectCode(in(scenes_, {"run", "spot.json", "Szene ü.json", "Netz ü.json", "./link ü.json", "--backends",
                          "reference-float", "--json", "../out dir ü/run ü.json", "--out", "../out dir ü/images ü", "-q"}),
             0);
  ASSERT_TRUE(fs::is_regular_file(out_ / "run ü.json"));
  EXPECT_EQ(checkRunReport(out_ / "run ü.json", scenes_, "../out dir ü/images ü"),
            (std::vector<std::string>{"spot", "Szene ü", "Netz ü", "link ü"}));

  // An absolute name, a link from another folder (its mesh lies beside the file it links
  // to), a name through a linked folder; outputs to an absolute path and to a folder that
  // does not exist yet, relative to the working directory.
  expectCode(in(elsewhere_, {"run", (scenes_ / "spot.json").string(), "spot-link.json", "../linkdir/Netz ü.json",
                             "--backends", "reference-float", "--json", (out_ / "run abs.json").string(), "--out",
                             "neu ü/bilder", "-q"}),
             0);
  ASSERT_TRUE(fs::is_regular_file(out_ / "run abs.json"));
  EXPECT_EQ(checkRunReport(out_ / "run abs.json", elsewhere_, "neu ü/bilder"),
            (std::vector<std::string>{"spot", "spot-link", "Netz ü"}));

  // From the root: a ./ name into a subfolder, the report under a bare name, no images.
  expectCode(in(root_, {"run", "./scenes ü/spot.json", "--backends", "reference-float", "--json", "run.json",
                        "--no-images", "-q"}),
             0);
  ASSERT_TRUE(fs::is_regular_file(root_ / "run.json"));
  EXPECT_EQ(checkRunReport(root_ / "run.json", root_, ""), (std::vector<std::string>{"spot"}));
  EXPECT_FALSE(fs::exists(root_ / "glparity-out")) << "--no-images wrote images";
  expectNoTemporaries();
}

TEST_F(CliPaths, SweepTakesSceneCaseListBaselineAndOutputPaths) {
  // The scene given by its bare name, run from its folder (a relative mesh path inside).
  expectCode(in(scenes_, {"sweep", "--scene", "spot.json", "--scene", "Szene ü.json", "--scene", "link ü.json",
                          "--no-families", "--no-corpus", "--backends", "reference-float", "-q", "--out",
                          "../out dir ü/sweep ü", "--junit", "../out dir ü/junit ü.xml", "--csv", "c ü.csv",
                          "--failures", "fehler ü.txt"}),
             0);
  EXPECT_TRUE(fs::is_regular_file(out_ / "junit ü.xml"));
  EXPECT_TRUE(fs::is_regular_file(scenes_ / "c ü.csv"));
  ASSERT_TRUE(fs::is_regular_file(scenes_ / "fehler ü.txt"));
  EXPECT_FALSE(fs::exists(out_ / "sweep ü" / "failures.txt")) << "--failures was given: nothing at OUT/failures.txt";
  const std::string junit = slurp(out_ / "junit ü.xml");
  // Case names are the file stems made name-safe (cases::nameComponent).
  for (const char* stem : {"spot", "Szene ü", "link ü"})
    EXPECT_NE(junit.find("name=\"file." + cases::nameComponent(stem) + " [reference-float]\""), std::string::npos)
        << "the case of " << stem << " is missing from the JUnit file";

  // From another folder: a link to the scene, a linked folder, an absolute name, a case
  // list and a baseline by relative and absolute names; an empty --out is the current
  // folder (OUT/failures.txt is a path join: not /failures.txt).
  std::ofstream(root_ / "fälle ü.txt", std::ios::binary) << "# the scene files\nfile.*\n";
  expectCode(in(elsewhere_, {"sweep", "--scene", "spot-link.json", "--scene", "../linkdir/Netz ü.json", "--scene",
                             (scenes_ / "spot.json").string(), "--cases", (root_ / "fälle ü.txt").string(),
                             "--baseline", "../scenes ü/fehler ü.txt", "--no-families", "--no-corpus", "--backends",
                             "reference-float", "-q", "--out", "", "--csv", (out_ / "sweep.csv").string()}),
             0);
  EXPECT_TRUE(fs::is_regular_file(elsewhere_ / "failures.txt"));
  const std::string csv = slurp(out_ / "sweep.csv");
  for (const char* stem : {"spot-link", "Netz ü", "spot"})
    EXPECT_NE(csv.find("file." + cases::nameComponent(stem) + ","), std::string::npos)
        << "the case of " << stem << " is missing from the CSV:\n" << csv;

  // A corpus folder given by a name with spaces, through a link, and as "."; --out a bare name.
  expectCode(in(root_, {"sweep", "--corpus", "scenes ü", "--no-families", "--backends", "reference-float", "-q",
                        "--out", "corpus"}),
             0);
  EXPECT_TRUE(fs::is_regular_file(root_ / "corpus" / "failures.txt"));
  const test::CliRun list = in(scenes_, {"list", "--no-families", "--corpus", "."});
  expectCode(list, 0);
  for (const char* stem : {"spot", "Netz ü", "Szene ü", "link ü"})
    EXPECT_NE(list.out.find("corpus." + cases::nameComponent(stem) + "\n"), std::string::npos) << list.out;
  expectCode(in(elsewhere_, {"list", "--no-families", "--corpus", "../linkdir"}), 0);
  expectNoTemporaries();
}

TEST_F(CliPaths, SweepTakesAUserShaderPath) {
  // A user's GLSL needs a GL context (llvmpipe): one case.
  const test::CliRun r = in(scenes_, {"sweep", "--scene", "spot.json", "--user-glsl", "../shaders ü/korrekt ü.vert",
                                      "--no-families", "--no-corpus", "-q", "--out", "../out dir ü/user",
                                      "--junit", "../out dir ü/user.xml"});
  if (r.code == 3) GLP_SKIP_WITHOUT_GL("no GL context for the user shader: " << r.out);
  expectCode(r, 0);
  const std::string junit = slurp(out_ / "user.xml");
  EXPECT_NE(junit.find("user-glsl:"), std::string::npos) << junit;
  expectNoTemporaries();
}

TEST_F(CliPaths, ExplainStateFigureFitTakeEveryFormOfScenePath) {
  // The panel's quad covers pixel 16,32 of the 64x64 image; the sphere covers the centre.
  const test::CliRun e1 = in(scenes_, {"explain", "Netz ü.json", "--pixel", "16,32", "--no-evaluators"});
  expectCode(e1, 0);
  const test::CliRun e2 = in(elsewhere_, {"explain", "spot-link.json", "--pixel", "16,32", "--no-evaluators", "--json"});
  expectCode(e2, 0);
  EXPECT_TRUE(json::accept(e2.out)) << e2.out;
  expectCode(in(root_, {"explain", "linkdir/link ü.json", "--pixel", "32,32", "--no-evaluators"}), 0);

  expectCode(in(scenes_, {"state", "link ü.json", "-o", "../out dir ü/zustand ü.c"}), 0);
  EXPECT_NE(slurp(out_ / "zustand ü.c").find("glLight"), std::string::npos);
  expectCode(in(elsewhere_, {"state", (scenes_ / "Netz ü.json").string(), "-o", "state.c"}), 0);
  EXPECT_NE(slurp(elsewhere_ / "state.c").find("glMaterial"), std::string::npos);

  expectCode(in(elsewhere_, {"figure", "spot-link.json", "--no-evaluators", "--out", "../out dir ü/figur ü"}), 0);
  EXPECT_TRUE(fs::is_regular_file(out_ / "figur ü" / "figure2.png"));

  expectCode(in(elsewhere_, {"fit-blinn", "../linkdir/Szene ü.json"}), 0);
  expectNoTemporaries();
}

TEST_F(CliPaths, TimingAndReportTakeEveryFormOfPath) {
  const bool gnuplot = test::runShell("command -v gnuplot >/dev/null 2>&1").code == 0;
  expectCode(in(scenes_, {"timing", "Netz ü.json", "--backends", "reference-float", "--sizes", "none", "--levels",
                          "none", "--repeats", "1", "--warmup", "0", "--json", "../out dir ü/zeit ü.json", "--csv",
                          "zeit.csv", "--plot", "../out dir ü/plots ü/zeit ü.png", "-q"}),
             0);
  EXPECT_TRUE(fs::is_regular_file(out_ / "zeit ü.json"));
  EXPECT_TRUE(fs::is_regular_file(scenes_ / "zeit.csv"));
  EXPECT_EQ(fs::is_regular_file(out_ / "plots ü" / "zeit ü.png"), gnuplot) << "the plot, with gnuplot installed: " << gnuplot;

  // A run's report with images, written relative to the results file, then the HTML.
  expectCode(in(scenes_, {"run", "Szene ü.json", "--backends", "reference-float", "--json", "../out dir ü/lauf ü.json",
                          "--out", "../out dir ü/bilder ü", "-q"}),
             0);
  const test::CliRun h1 = in(scenes_, {"report", "../out dir ü/lauf ü.json", "--html", "../out dir ü/html ü", "--timing",
                                       "../out dir ü/zeit ü.json"});
  expectCode(h1, 0);
  EXPECT_TRUE(fs::is_regular_file(out_ / "html ü" / "index.html"));
  EXPECT_TRUE(hasPng(out_ / "html ü")) << "no images copied: " << h1.out;
  // From elsewhere, by absolute names, into a bare-named folder.
  expectCode(in(elsewhere_, {"report", (out_ / "lauf ü.json").string(), "--html", "html"}), 0);
  EXPECT_TRUE(fs::is_regular_file(elsewhere_ / "html" / "index.html"));
  // Nowhere to write the page: bad input, nothing written.
  expectCode(in(elsewhere_, {"report", (out_ / "lauf ü.json").string(), "--html", (root_ / "blocker" / "html").string()}), 2);
  EXPECT_EQ(slurp(root_ / "blocker"), "a file, not a folder\n");
  expectNoTemporaries();
}

TEST_F(CliPaths, StabilityTakesOutputPaths) {
  expectCode(in(elsewhere_, {"stability", "--write-scenes", "../out dir ü/stabil ü", "-q"}), 0);
  std::vector<fs::path> written;
  for (const auto& e : fs::directory_iterator(out_ / "stabil ü"))
    if (e.path().extension() == ".json") written.push_back(e.path());
  ASSERT_FALSE(written.empty());
  // A written scene runs from its own folder under its bare name (its mesh is relative).
  expectCode(in(out_ / "stabil ü", {"run", written.front().filename().string(), "--backends", "reference-float",
                                    "--no-images", "-q"}),
             0);
  // One case of the catalogue, the reference in float only, plots and JSON by relative names.
  const test::CliRun list = in(root_, {"stability", "--list"});
  expectCode(list, 0);
  const std::string first_case = list.out.substr(0, list.out.find(' '));
  expectCode(in(scenes_, {"stability", "--cases", first_case, "--backends", "reference-float", "--no-cost", "--json",
                          "../out dir ü/stabil ü.json", "--out", "../out dir ü/stabil plots", "-q"}),
             0);
  EXPECT_TRUE(fs::is_regular_file(out_ / "stabil ü.json"));
  EXPECT_TRUE(fs::is_directory(out_ / "stabil plots" / "stability"));
  expectNoTemporaries();
}

TEST_F(CliPaths, InputsThatAreNotThereAreBadInputAndWriteNothing) {
  const std::string old_report = "{\"old\": true}\n";
  std::ofstream(out_ / "alt ü.json", std::ios::binary) << old_report;
  auto refused = [&](const fs::path& cwd, const std::vector<std::string>& args) {
    const test::CliRun r = in(cwd, args);
    expectCode(r, 2);
    EXPECT_NE(r.out.find("glparity: error:"), std::string::npos) << last_ << "\n" << r.out;
  };
  fs::create_symlink("nirgends ü.json", scenes_ / "dangling.json");
  // Inputs that are not there or not files; the existing report stays as it was.
  for (const char* bad : {"fehlt ü.json", "dangling.json", "meshes", ""})
    refused(scenes_, {"run", "spot.json", bad, "--backends", "reference-float", "--json", "../out dir ü/alt ü.json",
                      "--out", "../out dir ü/keine bilder"});
  EXPECT_EQ(slurp(out_ / "alt ü.json"), old_report);
  EXPECT_FALSE(fs::exists(out_ / "keine bilder"));
  refused(scenes_, {"sweep", "--scene", "fehlt ü.json", "--no-families", "--no-corpus", "--out", "../out dir ü/sw"});
  refused(scenes_, {"sweep", "--scene", "meshes", "--no-families", "--no-corpus", "--out", "../out dir ü/sw"});
  refused(scenes_, {"sweep", "--scene", "spot.json", "--cases", "fehlt ü.txt", "--no-families", "--no-corpus", "--out",
                    "../out dir ü/sw"});
  refused(scenes_, {"sweep", "--scene", "spot.json", "--baseline", "fehlt ü.txt", "--no-families", "--no-corpus",
                    "--out", "../out dir ü/sw"});
  refused(scenes_, {"sweep", "--scene", "spot.json", "--user-glsl", "fehlt ü.vert", "--no-families", "--no-corpus",
                    "--out", "../out dir ü/sw"});
  refused(scenes_, {"sweep", "--corpus", "fehlt ü", "--no-families", "--out", "../out dir ü/sw"});
  EXPECT_FALSE(fs::exists(out_ / "sw"));
  refused(scenes_, {"report", "fehlt ü.json", "--html", "../out dir ü/h"});
  EXPECT_FALSE(fs::exists(out_ / "h"));
  expectNoTemporaries();
}

TEST_F(CliPaths, OutputsThatCannotBeMadeAreBadInputAndWriteNothing) {
  auto refused = [&](const fs::path& cwd, const std::vector<std::string>& args) {
    const test::CliRun r = in(cwd, args);
    expectCode(r, 2);
    EXPECT_NE(r.out.find("glparity: error:"), std::string::npos) << last_ << "\n" << r.out;
  };
  // Under a regular file, or a folder where a file goes; checked before anything is
  // written, so the sweep below leaves no failures file in its --out either.
  const std::string under_file = (root_ / "blocker" / "x ü").string();
  const std::string spot = (scenes_ / "spot.json").string();
  const std::vector<std::vector<std::string>> outputs = {
      {"run", spot, "--backends", "reference-float", "--no-images", "--json", under_file},
      {"run", spot, "--backends", "reference-float", "--no-images", "--json", out_.string()},
      {"run", spot, "--backends", "reference-float", "--out", under_file},
      {"sweep", "--scene", spot, "--no-families", "--no-corpus", "--backends", "reference-float", "-q", "--out", under_file},
      {"sweep", "--scene", spot, "--no-families", "--no-corpus", "--backends", "reference-float", "-q", "--out",
       (out_ / "sw2").string(), "--junit", under_file},
      {"state", spot, "-o", under_file},
      {"figure", spot, "--no-evaluators", "--out", under_file},
      {"timing", spot, "--backends", "reference-float", "--sizes", "none", "--levels", "none", "--repeats", "1",
       "--warmup", "0", "--no-plot", "--json", under_file},
      {"timing", spot, "--backends", "reference-float", "--sizes", "none", "--levels", "none", "--repeats", "1",
       "--warmup", "0", "--plot", under_file + ".png"},
      {"stability", "--write-scenes", under_file, "-q"},
  };
  for (const auto& args : outputs) refused(elsewhere_, args);
  EXPECT_EQ(slurp(root_ / "blocker"), "a file, not a folder\n");
  EXPECT_FALSE(fs::exists(out_ / "sw2")) << "the sweep refused for its --junit path wrote its --out";
  EXPECT_TRUE(fs::is_empty(out_)) << "a refused command wrote into " << out_;
  expectNoTemporaries();
}

}  // namespace
}  // namespace glp
