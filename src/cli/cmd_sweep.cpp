// glparity sweep: many cases against the evaluators, sharded, with JUnit, CSV, a
// summary per group, reproducers reduced to minimal states, and a baseline.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "gl/backend_user_glsl.hpp"
#include "tools/sweep/cases.hpp"
#include "cli/cli.hpp"
#include "gl/common_isolate.hpp"
#include "core/errors.hpp"
#include "core/shard.hpp"
#include "tools/sweep/sweep.hpp"
#include "tools/sweep/sweep_backends.hpp"
#include "tools/sweep/sweep_baseline.hpp"
#include "tools/sweep/sweep_json.hpp"
#include "tools/sweep/sweep_output.hpp"
#include "core/provenance.hpp"
#include "report/heat_map.hpp"
#include "report/report.hpp"

namespace glp::cli {
namespace {

struct SweepArgs {
  std::vector<std::string> include, exclude, scenes, corpus, user_glsl, user_gles2, implementations;
  std::string case_list, shard, shard_count, backends, out_dir = "glparity-sweep", junit, csv, json, failures, baseline;
  std::string reduce = "each", flakes;
  int retry = 0;
  size_t random = 0;
  std::string seed;
  unsigned jobs = 0;
  double timeout_s = 60;
  size_t max_reductions = 100, images = 20;
  bool fast_compile = false;
  bool coverage = false;   // --coverage given
  std::string coverage_csv;  // its value ("" = OUT/coverage.csv)
  bool allow_deviations = false, no_workers = false, no_corpus = false, no_families = false, quiet = false;
  std::string tolerance = "strict";  // judge/tolerance_profile.hpp
};

std::string readFile(const std::string& path, const std::string& what) { return readTextFile(path, what); }

size_t parseCount(const std::string& text, const std::string& what) {
  size_t pos = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(text, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || pos != text.size()) throw InputError(what, text, "expected a non-negative integer");
  return size_t(v);
}

/// The shard (core/shard.hpp: --shard, gtest's, GitLab's, a Kubernetes Indexed Job's
/// variables); touches GTEST_SHARD_STATUS_FILE, as a gtest binary does to say it shards.
Shard shardOf(const SweepArgs& a) {
  const Shard s = resolveShard(ShardFlags{a.shard, a.shard_count});
  if (const char* status = std::getenv("GTEST_SHARD_STATUS_FILE")) {
    std::ofstream touch(status, std::ios::app);
    if (!touch) throw InputError(status, "", "cannot create GTEST_SHARD_STATUS_FILE");
  }
  return s;
}

std::vector<std::string> splitAll(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const std::string& i : items)
    for (const std::string& s : splitList(i)) out.push_back(s);
  return out;
}

int sweepCommand(const SweepArgs& a) {
  using namespace glp::sweep;
  // Everything that can be refused is refused before any output is written.
  if (a.reduce != "each" && a.reduce != "signature" && a.reduce != "none")
    throw InputError("--reduce", a.reduce, "expected each, signature or none");
  const ToleranceProfile tolerance = parseToleranceProfile(a.tolerance);
  cases::CatalogueOptions co;
  co.corpus_dirs = a.corpus;
  co.corpus = !a.no_corpus;
  co.families = !a.no_families;
  co.random = a.random;
  if (a.random > 0) {
    if (a.seed.empty()) {
      std::random_device rd;
      co.seed = (uint64_t(rd()) << 32 | rd()) % 1000000000;
    } else {
      co.seed = parseCount(a.seed, "--seed");
    }
  }
  std::vector<cases::Case> all = doing("reading the case catalogue", [&] { return cases::buildCatalogue(co); });
  std::string scene_files;
  for (const std::string& s : a.scenes) scene_files += (scene_files.empty() ? "" : ", ") + quotedPath(s);
  for (cases::Case& c : doing("reading the --scene file(s) " + scene_files, [&] { return cases::sceneFileCases(a.scenes); }))
    all.push_back(std::move(c));
  std::vector<std::string> include = splitAll(a.include);
  // Scene files given by name always run (unless excluded); alone, only they run.
  if (!a.scenes.empty()) include.push_back("file.*");
  std::vector<cases::Case> selected = doing(
      a.case_list.empty() ? std::string("selecting the cases") : "reading the case list " + quotedPath(a.case_list),
      [&] { return cases::selectCases(std::move(all), include, splitAll(a.exclude), a.case_list); });
  const Shard shard = shardOf(a);
  const size_t selected_count = selected.size();
  std::vector<cases::Case> mine = cases::shardCases(selected, shard.index, shard.count);

  std::vector<FlakePattern> flakes;
  if (!a.flakes.empty())
    flakes = doing("reading the flakes list " + quotedPath(a.flakes),
                   [&] { return parseFlakes(readFile(a.flakes, "flakes list"), a.flakes); });
  if (a.retry < 0) throw InputError("--retry", std::to_string(a.retry), "expected a number of retries, 0 or more");
  std::vector<FailureEntry> baseline;
  if (!a.baseline.empty())
    baseline = doing("reading the baseline " + quotedPath(a.baseline),
                     [&] { return parseFailuresFile(readFile(a.baseline, "baseline failures file"), a.baseline); });

  // A path join, not "OUT/failures.txt": an empty --out is the current folder, not the root.
  const std::string failures_path =
      a.failures.empty() ? (std::filesystem::path(a.out_dir) / "failures.txt").string() : a.failures;
  checkOutputDir(a.out_dir, "--out");
  if (a.images > 0) labelFont();  // the heat maps' colour bar: refused now, not after the cases
  checkOutputFile(failures_path, a.failures.empty() ? "--out" : "--failures");
  if (!a.junit.empty()) checkOutputFile(a.junit, "--junit");
  if (!a.csv.empty()) checkOutputFile(a.csv, "--csv");
  const std::string json_path =
      a.json.empty() ? (std::filesystem::path(a.out_dir) / "sweep.json").string() : a.json;
  checkOutputFile(json_path, a.json.empty() ? "--out" : "--json");

  // --fast-compile: gallivm (llvmpipe's shaders, and the draw module's vertex shaders
  // on both Mesa drivers) without LLVM's IR optimization passes, in every GL child.
  std::vector<std::pair<std::string, std::string>> driver_env;
  std::string gallivm_perf = std::getenv("GALLIVM_PERF") ? std::getenv("GALLIVM_PERF") : "";
  if (a.fast_compile && gallivm_perf.find("nopt") == std::string::npos) {
    gallivm_perf += (gallivm_perf.empty() ? "" : ",") + std::string("nopt");
    driver_env.emplace_back("GALLIVM_PERF", gallivm_perf);
  }
  // Several case threads use the cores already: llvmpipe's own rasterizer threads would
  // only compete with them (a 64x64 image gains nothing from them), so the GL workers
  // rasterize in their calling thread. The renders are bit-identical (FastCompile.*);
  // an LP_NUM_THREADS in the environment is left as it is.
  const unsigned jobs = sweepJobs(a.jobs);
  keepFreedMemory();  // before any GL worker is forked: they inherit it
  const bool lp_threads_off = jobs > 1 && !std::getenv("LP_NUM_THREADS");
  if (lp_threads_off) driver_env.emplace_back("LP_NUM_THREADS", "0");
  gl::setDriverEnvironment(driver_env);
  EvaluatorSelection sel =
      doing(a.user_glsl.empty() && a.user_gles2.empty() ? std::string("selecting the evaluators")
                                                        : std::string("reading the user shader(s)"),
            [&] { return selectSweepEvaluators(a.backends, a.user_glsl, a.implementations, a.user_gles2); });
  const std::vector<std::pair<std::string, std::string>> missing = requestedUnavailable(sel, a.timeout_s);
  std::vector<Backend*> evaluators;
  for (auto& b : sel.backends) evaluators.push_back(b.get());

  SweepOptions opt;
  opt.out_dir = a.out_dir;
  opt.jobs = jobs;
  opt.timeout_s = a.timeout_s;
  opt.persistent_workers = !a.no_workers;
  opt.reduce = a.reduce;
  opt.max_reductions = a.max_reductions;
  opt.max_image_cases = a.images;
  opt.coverage = a.coverage;
  opt.tolerance = tolerance;
  for (const FailureEntry& e : baseline) opt.baseline.insert({e.case_name, e.evaluator});
  const bool progress = progressToTerminal() && !a.quiet;
  if (progress)
    opt.progress = [](const Progress& p) {
      const double rate = p.elapsed_s > 0 ? 60.0 * double(p.done) / p.elapsed_s : 0;
      std::fprintf(stderr, "\r[%s %zu/%zu] %.0f/min, %zu failing, %s\x1b[K", p.phase.c_str(), p.done, p.total, rate,
                   p.failed, p.last.c_str());
    };

  std::string head = "glparity sweep: " + std::to_string(mine.size()) + " cases";
  if (!shard.source.empty())
    head += " (shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + " of " +
            std::to_string(selected_count) + ", from " + shard.source + ")";
  if (a.random > 0) head += ", random states: --random " + std::to_string(a.random) + " --seed " + std::to_string(co.seed);
  head += "\nevaluators:";
  for (Backend* b : evaluators) head += " " + b->id();
  head += "\ncase threads: " + std::to_string(jobs) + (a.jobs ? "" : " (default: CPUs + 1)") +
          (lp_threads_off ? "; llvmpipe: LP_NUM_THREADS=0 (no rasterizer threads beside the case threads)" : "");
  if (!gallivm_perf.empty())
    head += "\nMesa gallivm: GALLIVM_PERF=" + gallivm_perf +
            (a.fast_compile ? " (--fast-compile: no LLVM IR optimization passes; docs/sweeps.md)" : "");
  if (!a.quiet) std::cout << head << "\n" << std::flush;

  SweepRunInfo info;
  info.include = include;
  info.exclude = splitAll(a.exclude);
  info.case_list = a.case_list;
  info.random = a.random;
  info.seed = co.seed;
  info.selected_cases = selected_count;
  info.shard_index = shard.index;
  info.shard_count = shard.count;
  info.shard_source = shard.source;
  info.baseline = a.baseline;
  info.out_dir = a.out_dir;
  info.allow_known_deviations = a.allow_deviations;
  info.tolerance_profile = profileName(tolerance);
  info.started = utcTimestamp();
  info.tool_version = toolVersion();
  info.command = commandLine();
  info.host = hostName();

  SweepResult res = doing("running the sweep (outputs under " + quotedPath(a.out_dir) + ")",
                          [&] { return runSweep(mine, evaluators, opt); });
  // Known flakes first (they need no second run), then the retries of what still fails.
  const size_t known_flakes = applyKnownFlakes(res, flakes);
  const size_t retried_flakes = doing("running the failing results again (--retry)",
                                      [&] { return retryFailures(res, mine, evaluators, opt, a.retry); });
  if (progress) std::fprintf(stderr, "\r\x1b[K");

  for (const OutputFile& f : res.files) writeFileAtomic(f.path, f.content);
  writeFileAtomic(failures_path, failuresFileText(res, failures_path));
  if (!a.junit.empty()) writeFileAtomic(a.junit, junitXml(res, info));
  if (!a.csv.empty()) writeFileAtomic(a.csv, csvText(res));
  const BaselineComparison cmp = compareWithBaseline(res, baseline, a.allow_deviations);
  {
    nlohmann::json j = sweepToJson(res, info);
    putProvenance(j, kSweepJsonSchemaVersion);
    j["baseline_comparison"] = a.baseline.empty() ? nlohmann::json(nullptr) : baselineJson(cmp);
    writeFileAtomic(json_path, j.dump(1) + "\n");
  }
  const std::string coverage_path =
      !a.coverage ? "" : a.coverage_csv.empty() ? a.out_dir + "/coverage.csv" : a.coverage_csv;
  if (a.coverage) writeFileAtomic(coverage_path, coverage::tableCsv(res.coverage));
  if (a.coverage) writeFileAtomic(a.out_dir + "/coverage.json", coverage::tableJson(res.coverage).dump(1) + "\n");

  std::map<std::string, size_t> by_deviation;
  for (const CaseOutcome& c : res.cases)
    for (const EvaluatorResult& e : c.evaluators)
      if (e.outcome == Outcome::Deviation) ++by_deviation[e.deviation];
  if (!a.quiet) {
    std::ostringstream o;
    o << summaryTable(res);
    if (!by_deviation.empty()) {
      o << "\nknown deviations (" << (a.allow_deviations ? "allowed by --allow-known-deviations" : "they fail the sweep; "
                                                                                                   "--allow-known-deviations allows them")
        << "):";
      for (const auto& [name, n] : by_deviation) o << " " << name << " x" << n;
      o << "\n";
    }
    if (known_flakes + retried_flakes > 0) {
      o << "\nflakes (" << known_flakes + retried_flakes << ": " << known_flakes << " named by --flakes, "
        << retried_flakes << " passed on --retry; they do not fail the sweep):\n";
      size_t shown = 0;
      for (const CaseOutcome& c : res.cases)
        for (const EvaluatorResult& e : c.evaluators)
          if (e.outcome == Outcome::Flake && ++shown <= 25) o << "  " << c.name << " [" << e.evaluator << "] " << e.reason << "\n";
    }
    auto listPairs = [&](const char* title, const std::vector<std::pair<std::string, std::string>>& v, bool detail) {
      if (v.empty()) return;
      o << "\n" << title << " (" << v.size() << "):\n";
      size_t shown = 0;
      for (const auto& [cn, ev] : v) {
        if (++shown > 25) {
          o << "  ... and " << v.size() - 25 << " more (see " << failures_path << ")\n";
          break;
        }
        o << "  " << cn << " [" << ev << "]";
        if (detail)
          for (const CaseOutcome& c : res.cases)
            if (c.name == cn)
              for (const EvaluatorResult& e : c.evaluators)
                if (e.evaluator == ev) {
                  o << " " << outcomeName(e.outcome) << ": " << e.reason << "\n";
                  if (!c.reproducer.empty()) o << "    reproducer: " << c.reproducer << "\n";
                  if (!e.reduced.empty()) o << "    reduced:    " << e.reduced << "\n";
                  if (!e.reduced_note.empty()) o << "    " << e.reduced_note << "\n";
                  if (!e.replay.empty()) o << "    replay:     " << e.replay << "\n";
                }
        if (!detail) o << "\n";
      }
    };
    listPairs(a.baseline.empty() ? "failures" : "new failures (not in the baseline)", cmp.new_failures, true);
    if (!a.baseline.empty()) {
      listPairs("fixed (failing in the baseline, passing now)", cmp.fixed, false);
      if (!cmp.still_failing.empty())
        o << "\nstill failing as in the baseline: " << cmp.still_failing.size() << "\n";
    }
    o << "\nfailures file: " << failures_path << " (give it to --baseline next time)\n";
    if (!a.junit.empty()) o << "junit: " << a.junit << "\n";
    if (!a.csv.empty()) o << "csv: " << a.csv << "\n";
    o << "json: " << json_path << " (glparity merge reads it)\n";
    if (a.coverage) {
      char cov[160];
      std::snprintf(cov, sizeof cov, " (%.1f s of case-thread time)", res.coverage_ms / 1000);
      o << "\n" << coverage::tableText(res.coverage) << "coverage: " << coverage_path << cov << "\n\n";
    }
    if (!res.files.empty()) o << "reproducers: " << a.out_dir << "/repro/ (" << res.files.size() << " files)\n";
    char line[320];
    const double minutes = res.wall_ms / 60000;
    std::snprintf(line, sizeof line,
                  "time: %.1f s for %zu cases (%.0f states/min), %.1f s with reproducers and reductions; "
                  "%zu GL worker processes served %zu renders\n",
                  res.wall_ms / 1000, res.cases.size(), minutes > 0 ? double(res.cases.size()) / minutes : 0.0,
                  res.total_ms / 1000, res.workers_started, res.worker_jobs);
    o << line;
    std::cout << o.str();
  }
  if (!missing.empty()) {
    for (auto& [id, why] : missing) std::cerr << "glparity: requested evaluator " << id << " is unavailable: " << why << "\n";
    return kExitUnavailable;
  }
  return cmp.new_failures.empty() ? kExitPass : kExitFail;
}

GLP_REGISTER_COMMAND("sweep", 20, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Run many cases (see `glparity list`) against the evaluators: summary, JUnit, CSV, reduced reproducers, baselines");
  sub->add_option("--include", a->include, "Cases whose names match these globs (repeatable or comma-separated; default all)");
  sub->add_option("--exclude", a->exclude, "Leave out cases matching these globs");
  sub->add_option("--cases", a->case_list, "A case-list file: one name or glob per line, '#' comments");
  sub->add_option("--scene", a->scenes, "Run these scene files too (cases file.<stem>[.<variant>]); without --include or --cases, only them");
  sub->add_option("--random", a->random, "Add N random states over the whole valid state space (random.s<seed>.*)");
  sub->add_option("--seed", a->seed, "Seed of the random states (printed; default: a new one each run)");
  sub->add_option("--shard", a->shard,
                  "Run shard I of N (I/N, I from 0): the cases at positions I, I+N, ...; default from "
                  "GTEST_SHARD_INDEX / GTEST_TOTAL_SHARDS, CI_NODE_INDEX / CI_NODE_TOTAL (GitLab, from 1), "
                  "JOB_COMPLETION_INDEX (docs/runners.md)");
  sub->add_option("--shard-count", a->shard_count,
                  "The number of shards of a Kubernetes Indexed Job, whose JOB_COMPLETION_INDEX picks the shard "
                  "(default GLP_SHARD_COUNT)");
  sub->add_option("--backends", a->backends,
                  std::string("Evaluators: ids or globs as for `run`, user-glsl:<name>, user-gles2:<name>, "
                              "ff-egl-device:<name>; default ") +
                      sweep::kDefaultSweepBackends + " (or only the --user-glsl / --user-gles2 ones)");
  sub->add_flag("--fast-compile", a->fast_compile,
               "Compile Mesa's shaders without LLVM's IR optimization passes (GALLIVM_PERF=nopt in the GL "
               "workers): about twice the states per minute on new states; the renders are bit-identical on "
               "this Mesa (test FastCompile.*, docs/sweeps.md)");
  sub->add_option("--implementation", a->implementations, kImplementationHelp);
  sub->add_option("--user-glsl", a->user_glsl,
                  "A user's GLSL vertex shader ([NAME=]FILE), checked as evaluator user-glsl:<name> (docs/user-glsl.md)");
  sub->add_option("--user-gles2", a->user_gles2,
                  "A GLES2-based emulator's GLSL ES 1.00 lighting shader ([NAME=]FILE[,map=MAP.json]), checked as "
                  "evaluator user-gles2:<name> on an OpenGL ES 2.0 context, 8-bit (docs/user-gles2.md)");
  sub->add_option("--out", a->out_dir, "Directory for reproducers (repro/), images (images/) and failures.txt")
      ->capture_default_str();
  sub->add_option("--junit", a->junit, "Write JUnit XML here (one testcase per case x evaluator)");
  sub->add_option("--csv", a->csv, "Write every case's figures and timings here");
  sub->add_option("--json", a->json,
                  "Write the whole sweep as JSON here (default OUT/sweep.json: every case x evaluator, provenance; "
                  "glparity merge reads it; docs/schemas.md)");
  sub->add_option("--coverage", a->coverage_csv,
                  "Count which side of each decision of the lighting equation the reference takes at the "
                  "cases' samples, where it is judged and where another side would change a judged term beyond "
                  "its tolerance; print the table and write it as CSV here (default OUT/coverage.csv; "
                  "OUT/coverage.json too; docs/coverage.md)")
      ->expected(0, 1);
  sub->add_option("--failures", a->failures, "Write the failures file here (default OUT/failures.txt; a FILE ending in .csv is written in deqp-runner's failures.csv form)");
  sub->add_option("--baseline", a->baseline,
                  "A failures file of an earlier sweep (glparity's, or deqp-runner's failures.csv form for a .csv): only new "
                  "failures fail (exit 1), fixed ones are reported");
  sub->add_option("--retry", a->retry,
                  "Run each failing result (fail, crash, timeout) again up to N times: one that passes is a flake, "
                  "reported and not failing the sweep")
      ->capture_default_str();
  sub->add_option("--flakes", a->flakes,
                  "A list of known flakes: regular expressions, one per line, matched against the glparity-cases test "
                  "name and against \"<case> [<evaluator>]\"; a failure they match is a flake");
  sub->add_flag("--allow-known-deviations", a->allow_deviations,
                "Known, named deviations (docs/deviations.md) are reported but do not fail the sweep");
  sub->add_option("--jobs", a->jobs, "Cases in parallel (default: the number of CPUs + 1)");
  sub->add_option("--timeout", a->timeout_s, "Seconds one render may take before it counts as a timeout")
      ->capture_default_str();
  sub->add_flag("--no-workers", a->no_workers, "One fresh child process per render instead of persistent GL workers");
  sub->add_option("--tolerance", a->tolerance,
                  "How values are judged: strict, spec, conform or piglit (docs/tolerance-profiles.md)")
      ->capture_default_str();
  sub->add_option("--reduce", a->reduce,
                  "each: reduce every failing case x evaluator (a known deviation once per evaluator); signature: once "
                  "per evaluator, outcome, term kind and deviation; none")
      ->capture_default_str();
  sub->add_option("--max-reductions", a->max_reductions, "At most this many reductions")->capture_default_str();
  sub->add_option("--images", a->images, "Write heat maps for at most this many failing cases")->capture_default_str();
  sub->add_option("--corpus", a->corpus, "Scene corpus directories (default: tests/scenes and scenes of the data directory, docs/run.md)");
  sub->add_flag("--no-corpus", a->no_corpus, "Leave the scene corpus out");
  sub->add_flag("--no-families", a->no_families, "Leave the generated lighting.* and pairwise.* families out");
  sub->add_flag("-q,--quiet", a->quiet, "Print nothing but errors");
  return [a, sub] {
    if (sub->count("--coverage") > 0) a->coverage = true;
    return sweepCommand(*a);
  };
});

}  // namespace
}  // namespace glp::cli
