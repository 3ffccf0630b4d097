// glparity run [SCENE...]: the core check.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <set>
#include <thread>

#include "judge/check.hpp"
#include "cli/cli.hpp"
#include "cli/backends_probe.hpp"
#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "gl/backend_fixed.hpp"
#include "gl/backend_gles1.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_worker.hpp"
#include "gl/implementations.hpp"
#include "tools/gl_errors/gl_errors.hpp"
#include "judge/mesh_compare.hpp"
#include "report/mesh_report.hpp"
#include "report/report.hpp"
#include "report/heat_map.hpp"
#include "report/image_module.hpp"
#include "report/images.hpp"

namespace glp::cli {
namespace {

struct RunArgs {
  std::vector<std::string> scenes;
  std::string out_dir;  // images only when given
  bool no_images = false;
  bool exr = false;
  std::string json_file;
  std::string backends;
  std::string mode = "samples";
  bool quiet = false;
  bool verbose = false;
  std::string color = "auto";
  bool gl_errors = false;
  std::vector<std::string> user_glsl, user_gles2;
  std::vector<std::string> implementations;
  unsigned jobs = 0;  // 0: one per CPU
  bool no_workers = false;
  std::string tolerance = "strict";  // judge/tolerance_profile.hpp
};

/// run --gl-errors: the GL error parity catalogue instead of the lighting check.
int glErrorsCommand(const RunArgs& a) {
  if (parseToleranceProfile(a.tolerance) != ToleranceProfile::Strict)
    throw InputError("--tolerance", a.tolerance, "--gl-errors checks GL errors and state, which no tolerance judges");
  if (!a.scenes.empty())
    throw InputError("--gl-errors", a.scenes.front(),
                     "--gl-errors sends its own catalogue of refused values and takes no scene file");
  if (a.mode != "samples") throw InputError("--gl-errors", "--mode", "--gl-errors has no mesh mode");
  EvaluatorSelection sel = selectEvaluators(a.backends, a.user_glsl, "ff-*", a.implementations, a.user_gles2);
  const std::vector<std::pair<std::string, std::string>> missing = requestedUnavailable(sel);
  std::vector<Backend*> backends;
  bool any_ff = false;
  for (auto& b : sel.backends) {
    backends.push_back(b.get());
    any_ff = any_ff || b->kind() == EvaluatorKind::FixedFunction;
  }
  if (!any_ff)
    throw InputError("--backends", a.backends,
                     "--gl-errors checks legacy GL state calls and needs a fixed-function evaluator (ff-*)");
  if (!a.json_file.empty()) checkOutputFile(a.json_file, "--json");
  const GlErrorReport rep = checkGlErrors(backends);
  if (!a.json_file.empty()) {
    nlohmann::json j = toJson(rep);
    putProvenance(j, kGlErrorsJsonSchemaVersion);
    writeFileAtomic(a.json_file, j.dump(2) + "\n");
  }
  if (!a.quiet) {
    std::cout << formatText(rep);
    if (!a.json_file.empty()) std::cout << "json: " << a.json_file << "\n";
  }
  if (!missing.empty()) {
    for (auto& [id, why] : missing)
      std::cerr << "glparity: requested evaluator " << id << " is unavailable: " << why << "\n";
    return kExitUnavailable;
  }
  return rep.pass() ? kExitPass : kExitFail;
}

int runCommand(const RunArgs& a) {
  if (a.gl_errors) return glErrorsCommand(a);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  // Everything that can be refused is refused before any output is written.
  const ToleranceProfile profile = parseToleranceProfile(a.tolerance);
  if (profile != ToleranceProfile::Strict && a.mode != "samples")
    throw InputError("--tolerance", a.tolerance,
                     "mesh mode judges with the strict model only (docs/tolerance-profiles.md); use --mode samples");
  std::vector<std::string> paths = a.scenes;
  if (paths.empty()) paths.push_back(defaultScenePath());
  std::vector<Scene> scenes = loadScenes(paths);
  EvaluatorSelection sel = doing(a.user_glsl.empty() && a.user_gles2.empty()
                                     ? std::string("selecting the evaluators")
                                     : std::string("reading the user shader(s)"),
                                 [&] { return selectEvaluators(a.backends, a.user_glsl, "all", a.implementations, a.user_gles2); });
  const std::vector<std::pair<std::string, std::string>> missing = requestedUnavailable(sel);

  std::vector<Backend*> backends;
  for (auto& b : sel.backends) backends.push_back(b.get());
  CheckOptions opt;
  opt.profile = profile;
  // Side by side, bounded by the CPUs; parallelFor runs them one at a time where forked
  // children could inherit a held allocator lock (sanitized builds, kForkUnsafeAllocator).
  // Each GL evaluator keeps one context (and its compiled programs) across the run's
  // cases, in a persistent worker process (gl/common_worker.hpp), unless --no-workers.
  gl::setPersistentWorkers(!a.no_workers);
  opt.jobs = a.jobs ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::string images_dir = a.no_images ? std::string() : a.out_dir;  // "" without --out
  // Written on threads of their own while later cases render; in the caller's threads
  // where forked children could inherit a held allocator lock.
  const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
  ImageSet image_set;
  image_set.exr = a.exr;
  ImageWriter image_writer(images_dir, image_set, gl::forkSafeThreads(cpus) > 1 ? cpus : 0);
  if (!images_dir.empty()) opt.observer = &image_writer;
  if (!images_dir.empty()) {
    checkOutputDir(images_dir, "--out");
    imageio::imageModule();  // loaded now, so that a missing one is refused before any output
    labelFont();             // and a missing font of the heat maps' colour bar
  }
  if (!a.json_file.empty()) checkOutputFile(a.json_file, "--json");

  const bool samples_mode = a.mode != "mesh", mesh_mode = a.mode != "samples";
  std::vector<CaseResult> cases;
  std::vector<MeshCaseResult> mesh_cases;
  const bool progress = progressToTerminal() && !a.quiet;
  std::string scene_files;
  for (const std::string& p : paths) scene_files += (scene_files.empty() ? "" : ", ") + quotedPath(p);
  const std::string images_note = images_dir.empty() ? "" : " (images under " + quotedPath(images_dir) + ")";
  if (samples_mode) {
    // Every case at once: each evaluator goes through the cases while the others do.
    const size_t steps = scenes.size() * backends.size();
    const std::function<void(size_t)> show = [&](size_t done) {
      std::fprintf(stderr, "\r[%zu/%zu] evaluator x case ...\x1b[K", done, steps);
    };
    cases = doing("checking the scenes of " + scene_files + images_note,
                  [&] { return checkScenes(scenes, backends, opt, progress ? show : nullptr); });
    doing("writing the images under " + quotedPath(images_dir), [&] { image_writer.finish(); });
  }
  if (mesh_mode)
    for (size_t i = 0; i < scenes.size(); ++i) {
      if (progress)
        std::fprintf(stderr, "\r[%zu/%zu] %s (mesh) ...\x1b[K", i + 1, scenes.size(), scenes[i].name.c_str());
      const std::string what = "checking the scene " + scenes[i].name + " of " + quotedPath(scenes[i].source_path) +
                               " in mesh mode";
      mesh_cases.push_back(doing(what, [&] { return checkSceneMesh(scenes[i], backends); }));
    }
  if (progress) std::fprintf(stderr, "\r\x1b[K");
  const double wall_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();

  double gl_ms = 0, gl_draw_ms = 0;
  for (const CaseResult& c : cases)
    for (const BackendStatus& b : c.backends)
      if (b.kind != EvaluatorKind::Reference) {
        gl_ms += b.setup_ms + b.render_ms + b.readback_ms;
        gl_draw_ms += b.render_ms + b.readback_ms;
      }

  if (!a.json_file.empty()) {
    nlohmann::json j = samples_mode ? toJson(cases) : meshToJson(mesh_cases);
    if (samples_mode && mesh_mode) j["mesh"] = meshToJson(mesh_cases);
    j["wall_ms"] = wall_ms;
    j["gl_evaluator_ms"] = gl_ms;
    putProvenance(j, kRunJsonSchemaVersion);
    writeFileAtomic(a.json_file, j.dump(2) + "\n");
  }
  if (a.quiet && samples_mode)
    // The text report holds them otherwise; a rule that excludes this much must not go unseen.
    for (const CaseResult& c : cases)
      for (const std::string& w : exclusionWarnings(c)) std::cerr << "glparity: " << c.scene_name << ": " << w << "\n";
  if (!a.quiet) {
    const bool color = useColor(a.color);
    if (samples_mode) std::cout << (a.verbose ? formatTextReport(cases, false) : formatSummaryReport(cases, color));
    if (mesh_mode) std::cout << (samples_mode ? "\nmesh mode (the real triangles):\n" : "") << formatMeshText(mesh_cases);
    if (!images_dir.empty()) {
      // The folders as they are: one per case, named from the scene (its "/" made "_").
      std::string folders;
      for (const Scene& s : scenes) folders += (folders.empty() ? "" : ", ") + sanitizeName(s.name);
      std::cout << "images: " << images_dir << " (a folder per case: " << folders
                << "; in each, <evaluator>/<term>.png and <term>.error.png" << (a.exr ? ", .exr and .error.exr" : "")
                << ")\n";
    }
    if (!a.json_file.empty()) std::cout << "json: " << a.json_file << "\n";
    char line[256];
    std::snprintf(line, sizeof line,
                  "time: %.0f ms wall; %.0f%% inside the GL evaluators (%.0f%% drawing and reading back, the rest context and shader setup)\n",
                  wall_ms, wall_ms > 0 ? 100.0 * gl_ms / wall_ms : 0.0,
                  wall_ms > 0 ? 100.0 * gl_draw_ms / wall_ms : 0.0);
    std::cout << line;
    // The verdict last (mesh mode's text ends with its own).
    if (samples_mode)
      std::cout << "overall: " << colorOutcome(overallOutcome(cases), overallStatusName(cases), color) << "\n";
  }
  if (!missing.empty()) {
    for (auto& [id, why] : missing)
      std::cerr << "glparity: requested evaluator " << id << " is unavailable: " << why << "\n";
    return kExitUnavailable;
  }
  const bool failed = (samples_mode && overallOutcome(cases) == Outcome::Fail) ||
                      (mesh_mode && meshOverallOutcome(mesh_cases) == Outcome::Fail);
  return failed ? kExitFail : kExitPass;
}

GLP_REGISTER_COMMAND("run", 10, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run", "Check scenes (default: the article's bunny, scenes/default.json) against every evaluator, term by term");
  sub->add_option("scenes", a->scenes, "Scene files (JSON; see docs/scene-format.md)");
  sub->add_option("--out", a->out_dir,
                  "Write the images here (per evaluator and term: the value PNG and the error heat map; EXR too with "
                  "--exr); none without it");
  sub->add_flag("--no-images", a->no_images, "Write no images, even with --out");
  sub->add_flag("--exr", a->exr,
                "With --out, also the float images: <term>.exr (unclamped values) and <term>.error.exr (|value - "
                "reference|) beside each PNG");
  sub->add_option("--color", a->color,
                  "Verdicts in colour: auto (when stdout is a terminal and NO_COLOR is unset), always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->capture_default_str();
  sub->add_flag("-v,--verbose", a->verbose,
                "The whole table: every term × evaluator with max_abs, rms, ULPs, 8-bit steps, exclusions, the "
                "tolerance and the worst pixel, the failures and each evaluator's renderer and times");
  sub->add_option("--json", a->json_file, "Write the machine-readable report here");
  sub->add_option("--backends", a->backends,
                  "Comma-separated evaluator ids or globs (see `glparity backends`); naming one makes its absence exit code 3");
  sub->add_option("--tolerance", a->tolerance,
                  "How values are judged: strict (the float bound with llvmpipe's pow accuracy), spec (GL 2.1 and GLSL "
                  "precision), conform (GLES1 conformance epsilon), piglit (piglit's probe tolerance); "
                  "docs/tolerance-profiles.md")
      ->capture_default_str();
  sub->add_option("--mode", a->mode,
                  "samples: one lighting sample per pixel, identical in every evaluator (lighting error only); "
                  "mesh: the real triangles (Gouraud per vertex, or per fragment), judged against the reference of "
                  "the same kind, coverage counted apart; both")
      ->check(CLI::IsMember({"samples", "mesh", "both"}))
      ->capture_default_str();
  sub->add_option("--user-glsl", a->user_glsl,
                  "Also check your own GLSL lighting shader (FILE or NAME=FILE; repeatable): the evaluator "
                  "user-glsl:NAME; alone, only it (docs/user-glsl.md)");
  sub->add_option("--user-gles2", a->user_gles2,
                  "Also check a GLES2-based emulator's GLSL ES 1.00 lighting shader ([NAME=]FILE[,map=MAP.json]; repeatable): " \
                  "the evaluator user-gles2:NAME, on an OpenGL ES 2.0 context, 8-bit; alone, only it (docs/user-gles2.md)");
  sub->add_option("--implementation", a->implementations, kImplementationHelp);
  sub->add_option("-j,--jobs", a->jobs, "Evaluators checked side by side (default: one per CPU); the report is the same")
      ->check(CLI::Range(1u, 256u));
  sub->add_flag("--no-workers", a->no_workers,
                "A fresh GL context per case and evaluator (slower), instead of one per evaluator kept across the "
                "run's cases in a worker process");
  sub->add_flag("-q,--quiet", a->quiet, "Print nothing but errors (and warnings of terms that exclude over 1 % of their samples)");
  sub->add_flag("--gl-errors", a->gl_errors,
                "GL error parity: send the values GL refuses (and the valid boundary values) to the fixed-function "
                "evaluators (default ff-*) and check each raises the error GL 2.1 names and leaves the state "
                "unchanged, and that the scene reader refuses the same values");
  return [a] { return runCommand(*a); };
});

// glparity backends: what this build and machine can run.
GLP_REGISTER_COMMAND("backends", 90, [](CLI::App& app) -> std::function<int()> {
  auto spec = std::make_shared<std::string>();
  auto impls = std::make_shared<std::vector<std::string>>();
  CLI::App* sub = app.add_subcommand("backends", "List the evaluators of this build and whether each can run here");
  sub->add_option("--backends", *spec, "Only these (ids or globs)");
  sub->add_option("--implementation", *impls, kImplementationHelp);
  auto probe = std::make_shared<ProbeMode>();
  sub->add_flag("--refresh", probe->refresh,
                "Probe every evaluator again (a GL context each) and rewrite the cache of what they said (" +
                    std::string("$XDG_CACHE_HOME or ~/.cache: glparity/backends.json") + ")");
  sub->add_flag("--no-cache", probe->no_cache, "Probe every evaluator and neither read nor write the cache");
  return [spec, impls, probe] {
    // The grammar of every subcommand; an implementation's evaluators count as named.
    EvaluatorSelection sel = selectEvaluators(*spec, {}, "all", *impls);
    const bool listing_all = splitList(*spec).empty();
    // Listed too, after the default selection they are not part of.
    const size_t defaults = sel.backends.size();
    if (listing_all) {
      for (auto& b : makeRgba8FixedFunctionBackends()) {
        sel.backends.push_back(std::move(b));
        sel.requested.push_back(false);
      }
      if (!impls->empty())
        for (auto& b : gl::ImplementationEvaluators(*impls).rgba8Backends()) {
          sel.backends.push_back(std::move(b));
          sel.requested.push_back(true);
        }
    }
    const size_t with_rgba8 = sel.backends.size();
    if (listing_all)
      for (auto& b : makeGles1Backends()) {
        sel.backends.push_back(std::move(b));
        sel.requested.push_back(false);
      }
    const std::vector<std::optional<std::string>> reasons = probeBackends(sel.backends, impls->empty(), *probe);
    int missing = 0, width = 28;
    for (auto& b : sel.backends) width = std::max(width, int(b->id().size()));
    for (size_t i = 0; i < sel.backends.size(); ++i) {
      auto& b = sel.backends[i];
      const std::optional<std::string>& why = reasons[i];
      std::printf("%-*s %-12s %s%s%s\n", width, b->id().c_str(), why ? "unavailable" : "available",
                  b->description().c_str(), why ? ": " : "", why ? why->c_str() : "");
      if (why && sel.requested[i]) ++missing;
    }
    if (with_rgba8 > defaults)
      std::printf("the %zu -rgba8 evaluators (8-bit read-back) are not in the default selection: name them by id or "
                  "a glob holding \"rgba8\" (docs/tolerance-profiles.md)\n",
                  with_rgba8 - defaults);
    if (sel.backends.size() > with_rgba8)
      std::printf("the %zu ff-gles1-* evaluators (OpenGL ES 1.1, 8-bit read-back) are not in the default selection: "
                  "name them by id or a glob holding \"gles1\" (docs/gles1.md)\n",
                  sel.backends.size() - with_rgba8);
    std::printf("opt-in, by exact id only (not matched by globs):");
    for (auto& b : makeOptInBackends()) std::printf(" %s", b->id().c_str());
    std::printf("\n");
    if (!probe->note.empty()) std::printf("%s\n", probe->note.c_str());
    std::printf("planted GLSL bugs (append +bug-<name> to a glsl-* id):");
    for (auto& n : plantedBugNames()) std::printf(" %s", n.c_str());
    std::printf("\n");
    return missing ? kExitUnavailable : kExitPass;
  };
});

}  // namespace
}  // namespace glp::cli
