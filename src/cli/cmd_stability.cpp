// glparity stability: the catalogue of stiff and extreme cases.
#include <fnmatch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>

#include "gl/backend_glsl.hpp"
#include "cli/cli.hpp"
#include "gl/common_worker.hpp"
#include "core/errors.hpp"
#include "gl/selection.hpp"
#include "report/report.hpp"
#include "tools/stability/stability.hpp"

namespace glp::cli {
namespace {

namespace fs = std::filesystem;

struct StabilityArgs {
  std::string json_file;
  std::string out_dir = "glparity-out";
  bool no_images = false;
  std::string backends;
  std::string cases;
  std::string write_scenes;
  unsigned jobs = 2;
  bool no_cost = false;
  bool no_workers = false;
  bool list = false;
  bool quiet = false;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  size_t start = 0;
  while (start <= s.size()) {
    size_t c = s.find(',', start);
    if (c == std::string::npos) c = s.size();
    std::string item = s.substr(start, c - start);
    const size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    if (a != std::string::npos) v.push_back(item.substr(a, b - a + 1));
    start = c + 1;
  }
  return v;
}

bool matches(const std::string& glob, const std::string& id) { return fnmatch(glob.c_str(), id.c_str(), 0) == 0; }

/// `--backends representative`: one evaluator per distinct implementation (OSMesa and EGL
/// reach the same Mesa fixed-function code; the GLSL stages compile the same math):
/// reference-float, Mesa fixed function on llvmpipe and on softpipe, the project's GLSL
/// (per vertex, llvmpipe) plain and robust; about a minute with --no-workers.
const char* const kDefaultSet[][2] = {{"reference-float", ""},
                                      {"ff-osmesa-llvmpipe", "ff-egl-llvmpipe"},
                                      {"ff-egl-softpipe", "ff-osmesa-softpipe"},
                                      {"glsl-vertex-llvmpipe", ""},
                                      {"glsl-vertex-robust-llvmpipe", ""}};

/// The standard selection plus the robust GLSL variants (glsl-*-robust-*) and planted
/// bugs `run` does not know.
BackendSelection selectWithRobust(const std::string& spec) {
  std::vector<std::unique_ptr<Backend>> robust = makeRobustGlslBackends();
  const std::vector<std::string> items = split(spec);
  BackendSelection sel;
  if (items.empty() || (items.size() == 1 && items[0] == "all")) {
    sel = selectBackends("");
    for (auto& b : robust) sel.backends.push_back(std::move(b));
    return sel;
  }
  if (items.size() == 1 && items[0] == "representative") {
    BackendSelection all = selectBackends("");
    for (auto& b : robust) all.backends.push_back(std::move(b));
    for (const auto& choice : kDefaultSet)
      for (const char* id : choice) {
        if (!*id) continue;
        auto it = std::find_if(all.backends.begin(), all.backends.end(),
                               [&](const std::unique_ptr<Backend>& b) { return b && b->id() == id; });
        if (it != all.backends.end()) {
          sel.backends.push_back(std::move(*it));
          break;
        }
      }
    return sel;
  }
  sel.explicit_request = true;
  std::set<std::string> have;
  std::vector<std::string> robust_ids;
  for (const auto& b : robust) robust_ids.push_back(b->id());
  std::vector<bool> robust_taken(robust.size(), false);
  for (const std::string& item : items) {
    if (auto planted = gl::plantedGlsl(item)) {
      if (have.insert(planted->id()).second) sel.backends.push_back(std::move(planted));
      continue;
    }
    bool robust_match = false;
    for (size_t k = 0; k < robust.size(); ++k)
      if (matches(item, robust_ids[k])) {
        robust_match = true;
        if (!robust_taken[k]) {
          robust_taken[k] = true;
          have.insert(robust_ids[k]);
          sel.backends.push_back(std::move(robust[k]));
        }
      }
    try {
      BackendSelection s = selectBackends(item);
      for (auto& b : s.backends)
        if (have.insert(b->id()).second) sel.backends.push_back(std::move(b));
    } catch (const InputError&) {
      if (!robust_match) throw;
    }
  }
  return sel;
}

int stabilityCommand(const StabilityArgs& a) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::vector<stability::Case> all = stability::catalogue();
  std::vector<stability::Case> cases;
  const std::vector<std::string> globs = split(a.cases);
  for (auto& c : all) {
    bool keep = globs.empty();
    for (const auto& g : globs) keep = keep || matches(g, c.name);
    if (keep) cases.push_back(std::move(c));
  }
  if (cases.empty()) throw InputError("--cases", a.cases, "matches no case (see `glparity stability --list`)");

  if (a.list) {
    for (const auto& c : cases)
      std::printf("%-30s %-12s %3zu samples  %s%s\n", c.name.c_str(), c.group.c_str(), c.samples.size(),
                  c.description.c_str(), c.replayable ? "" : "  [code only]");
    return kExitPass;
  }
  if (!a.write_scenes.empty()) {
    checkOutputDir(a.write_scenes, "--write-scenes");
    const fs::path dir(a.write_scenes);
    size_t n = 0;
    for (const auto& c : cases) {
      if (!c.replayable) {
        if (!a.quiet) std::printf("skipped %s: %s\n", c.name.c_str(), c.not_replayable_reason.c_str());
        continue;
      }
      const auto [scene, mesh] = stability::sceneFiles(c, "meshes/" + c.name + ".json");
      writeFileAtomic((dir / (c.name + ".json")).string(), scene);
      writeFileAtomic((dir / "meshes" / (c.name + ".json")).string(), mesh);
      ++n;
    }
    if (!a.quiet) std::printf("wrote %zu scene files (and their meshes) to %s\n", n, dir.string().c_str());
    return kExitPass;
  }

  if (!a.json_file.empty()) checkOutputFile(a.json_file, "--json");
  if (!a.no_images) checkOutputDir((fs::path(a.out_dir) / "stability").string(), "--out");
  BackendSelection sel = selectWithRobust(a.backends);
  std::vector<Backend*> backends;
  for (auto& b : sel.backends) backends.push_back(b.get());

  // Persistent workers keep each evaluator's context and compiled programs across the
  // cases (common_worker.hpp), so the catalogue's ~500 small renders cost draws, not
  // context creations: every evaluator in well under a minute on two cores, with the
  // same verdicts as fresh children (measured). --no-workers renders each case in a fresh
  // isolated child instead, `--jobs` at a time.
  gl::setPersistentWorkers(!a.no_workers);
  stability::Options opt;
  // One caller at a time with workers: measured here, two threads submitting to the
  // workers at once fail (bad_function_call, crashes), one thread does not.
  opt.jobs = a.no_workers ? std::max(1u, a.jobs) : 1u;
  const bool progress = progressToTerminal() && !a.quiet;
  if (progress)
    opt.progress = [](const std::string& s) { std::fprintf(stderr, "\r%s\x1b[K", s.c_str()); };
  std::vector<stability::CaseResult> results =
      doing("running the stability catalogue", [&] { return stability::runCatalogue(cases, backends, opt); });
  std::vector<stability::RobustPair> robust = stability::compareRobust(results);
  if (!a.no_cost && !robust.empty()) {
    if (progress) std::fprintf(stderr, "\rmeasuring the robust variant's cost per frame ...\x1b[K");
    gl::setPersistentWorkers(false);  // the timing mode runs in fresh children
    stability::measureRobustCost(robust, backends);
  }
  if (progress) std::fprintf(stderr, "\r\x1b[K");

  std::vector<std::string> plot_lines;
  if (!a.no_images) {
    const std::string plots = (fs::path(a.out_dir) / "stability").string();
    plot_lines = doing("writing the plots and tables under " + quotedPath(plots),
                       [&] { return stability::writePlots(results, plots); });
  }
  const double wall_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();

  if (!a.json_file.empty()) {
    nlohmann::json j = stability::toJson(results, robust);
    j["wall_ms"] = wall_ms;
    putProvenance(j, stability::kStabilityJsonSchemaVersion);
    writeFileAtomic(a.json_file, j.dump(2) + "\n");
  }
  bool reference_ok = true;
  for (const auto& c : results)
    if (!(c.reference.max_rel_diff <= stability::constants::kReferenceAgreement)) reference_ok = false;
  if (!a.quiet) {
    std::cout << stability::formatText(results, robust);
    for (const auto& l : plot_lines) std::cout << l << "\n";
    if (!a.no_images) std::cout << "per-sample tables: " << (fs::path(a.out_dir) / "stability").string() << "/<case>.tsv\n";
    if (!a.json_file.empty()) std::cout << "json: " << a.json_file << "\n";
    std::printf("time: %.1f s wall (%u jobs)\n", wall_ms / 1000, opt.jobs);
    if (!reference_ok)
      std::printf("REFERENCE: double and long double disagree by more than %.0e somewhere (see the table)\n",
                  stability::constants::kReferenceAgreement);
  }
  if (sel.explicit_request) {
    int missing = 0;
    for (auto& b : sel.backends)
      if (auto why = b->unavailableReason()) {
        std::cerr << "glparity: requested evaluator " << b->id() << " is unavailable: " << *why << "\n";
        ++missing;
      }
    if (missing) return kExitUnavailable;
  }
  return reference_ok ? kExitPass : kExitFail;
}

GLP_REGISTER_COMMAND("stability", 30, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<StabilityArgs>();
  CLI::App* sub = app.add_subcommand(
      "stability",
      "Run the catalogue of stiff and extreme cases through every evaluator: per case the reference's own "
      "stability, the conditioning and the error bound a correct float implementation needs, and each "
      "evaluator's error and verdict (ok, ill-conditioned, unstable, non-finite, undefined, deviation)");
  sub->add_option("--json", a->json_file, "Write the machine-readable report here");
  sub->add_option("--out", a->out_dir, "Directory for the plots (.dat, .gp, .png with gnuplot) and per-case tables, under DIR/stability")
      ->capture_default_str();
  sub->add_flag("--no-images", a->no_images, "Write no plots or tables");
  sub->add_option("--backends", a->backends,
                  "Comma-separated evaluator ids or globs (as in `run`, plus glsl-*-robust-* and +bug-unguarded-pow); "
                  "default all (every evaluator of the build and the robust GLSL variants); 'representative' = "
                  "reference-float, Mesa fixed function on llvmpipe and softpipe, glsl-vertex-llvmpipe plain and robust. "
                  "Naming evaluators makes an unavailable one exit code 3");
  sub->add_option("--cases", a->cases, "Only these cases (comma-separated names or globs; see --list)");
  sub->add_option("--jobs", a->jobs, "Renders and analyses at once with --no-workers (workers take one at a time)")
      ->capture_default_str();
  sub->add_flag("--no-cost", a->no_cost, "Skip measuring the robust variant's cost per frame");
  sub->add_flag("--no-workers", a->no_workers,
                "Render each case in a fresh isolated child (--jobs at a time; about five times slower) instead of "
                "persistent per-evaluator workers that keep their context and programs");
  sub->add_option("--write-scenes", a->write_scenes,
                  "Write the replayable cases as scene files (and meshes/) into this directory, then stop");
  sub->add_flag("--list", a->list, "List the cases and stop");
  sub->add_flag("-q,--quiet", a->quiet, "Print nothing but errors");
  return [a] { return stabilityCommand(*a); };
});

}  // namespace
}  // namespace glp::cli
