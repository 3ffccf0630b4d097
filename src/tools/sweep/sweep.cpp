#include "tools/sweep/sweep.hpp"

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <thread>

#include "core/parallel.hpp"
#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "gl/backend_user_glsl.hpp"
#include "judge/check.hpp"
#include "gl/common_worker.hpp"
#include "core/errors.hpp"
#include "report/images.hpp"
#include "core/scene_write.hpp"
#include "core/shell_word.hpp"
#include "tools/sweep/sweep_output.hpp"
#include "gl/gl_calls.hpp"

namespace glp::sweep {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;
using nlohmann::json;

double msSince(clock_type::time_point t0) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

TermFailure termFailure(const TermComparison& r) {
  TermFailure f;
  f.term = r.term.label();
  f.kind = r.term.kind;
  f.light = r.term.light;
  f.deviation = r.deviation;
  f.max_abs = r.max_abs;
  f.max_ulp = r.max_ulp;
  f.over = r.over;
  f.nan_count = r.nan_count;
  f.inf_count = r.inf_count;
  f.worst = r.worst;
  for (int c = 0; c < r.channel_count; ++c) {
    f.tolerance = std::max(f.tolerance, r.channels[size_t(c)].tolerance);
    f.counted = std::max(f.counted, r.channels[size_t(c)].counted);
  }
  if (r.worst.valid && r.worst.channel >= 0) f.tolerance = r.channels[size_t(r.worst.channel)].tolerance;
  return f;
}

CaseOutcome checkOne(const cases::Case& c, const std::vector<Backend*>& evaluators, coverage::Counts* counts,
                     double* coverage_ms, ToleranceProfile profile) {
  const auto t0 = clock_type::now();
  CaseOutcome out;
  out.name = c.name;
  out.group = cases::groupOf(c.name);
  out.origin = c.origin;
  const Scene scene = cases::materialize(c);
  out.prepare_ms = msSince(t0);
  CheckData data;
  CheckOptions check;
  check.profile = profile;
  const CaseResult checked = checkScene(scene, evaluators, check, counts ? &data : nullptr);
  if (counts) {
    const auto t_cov = clock_type::now();
    *counts = coverage::countDecisions(scene, data.samples);
    *coverage_ms = msSince(t_cov);
  }
  out.samples = checked.samples;
  out.reference_ms = checked.reference_ms;
  out.evaluators = evaluatorResults(checked);
  out.wall_ms = msSince(t0);
  return out;
}

bool isFailing(Outcome o) { return failsSweep(o, false); }

std::string fileSafe(const std::string& s) { return sanitizeName(s); }

/// The key that "signature" reduction dedupes on.
std::string signatureOf(const EvaluatorResult& r) {
  std::string s = r.evaluator + "|" + outcomeName(r.outcome);
  const ReductionTarget t = reductionTarget(r);
  s += "|" + std::to_string(int(t.kind)) + "|" + t.deviation;
  return s;
}

}  // namespace

std::string reproducerPath(const std::string& case_name, const std::string& out_dir) {
  return (fs::path(out_dir) / "repro" / (fileSafe(case_name) + ".json")).string();
}

nlohmann::json reproducerScene(const cases::Case& c, const std::string& out_dir) {
  const Scene scene = cases::materialize(c);
  json j = sceneToJson(scene, c.mesh,
                       "glparity sweep reproducer of case " + c.name + ": `glparity run " +
                           reproducerPath(c.name, out_dir) + "` replays it");
  // The reproducer must read back as the very scene that failed.
  const Scene back = parseScene(j.dump(), c.name + ".json").at(0);
  const std::string diff = sceneDifference(scene, back);
  if (!diff.empty()) throw std::logic_error("reproducer of " + c.name + " does not read back: " + diff);
  return j;
}

std::string replayCommand(const std::string& scene_file, const Backend& evaluator, ToleranceProfile profile) {
  return evaluator.replayCommand(scene_file) +
         (profile == ToleranceProfile::Strict ? "" : " --tolerance " + profileName(profile));
}

const TermFailure* headlineFailure(const EvaluatorResult& r) {
  if (r.failures.empty()) return nullptr;
  if (r.outcome == Outcome::Fail) {
    const TermFailure *sum = nullptr, *carrier = nullptr;
    for (const TermFailure& f : r.failures) {
      if (!f.deviation.empty()) continue;
      if (f.kind == TermKind::Sum) {
        if (!sum) sum = &f;
      } else if (f.carried) {
        if (!carrier) carrier = &f;
      } else {
        return &f;
      }
    }
    if (carrier) return carrier;
    if (sum) return sum;
  }
  return &r.failures.front();
}

bool failsSweep(Outcome o, bool allow_known_deviations) {
  return o == Outcome::Fail || o == Outcome::Crash || o == Outcome::Timeout ||
         (o == Outcome::Deviation && !allow_known_deviations);
}

std::vector<EvaluatorResult> evaluatorResults(const CaseResult& checked) {
  std::vector<EvaluatorResult> out;
  for (const BackendStatus& bs : checked.backends) {
    EvaluatorResult r;
    r.evaluator = bs.id;
    r.renderer = bs.renderer;
    r.version = bs.version;
    r.setup_ms = bs.setup_ms;
    r.render_ms = bs.render_ms;
    r.readback_ms = bs.readback_ms;
    if (bs.status == Outcome::Skip || bs.status == Outcome::NotApplicable) {
      r.outcome = bs.status;
      r.reason = bs.reason;
      out.push_back(std::move(r));
      continue;
    }
    if (bs.status == Outcome::Crash || bs.status == Outcome::Timeout ||
        (bs.status == Outcome::Fail && !bs.reason.empty())) {
      // The render itself failed: checkScene keeps the BackendError's outcome and text.
      r.outcome = bs.status;
      r.reason = bs.reason;
      out.push_back(std::move(r));
      continue;
    }
    std::vector<std::string> deviations;
    bool unexplained = false;
    for (const TermComparison& t : checked.results) {
      if (t.backend != bs.id) continue;
      if (t.status == Outcome::Pass || t.status == Outcome::Fail) ++r.terms;
      r.max_abs = std::max(r.max_abs, t.max_abs);
      r.max_ulp = std::max(r.max_ulp, t.max_ulp);
      for (int c = 0; c < t.channel_count; ++c) {
        const ChannelStats& ch = t.channels[size_t(c)];
        if (ch.tolerance > 0) r.worst_ratio = std::max(r.worst_ratio, ch.max_abs / ch.tolerance);
      }
      if (t.status != Outcome::Fail) continue;
      r.failures.push_back(termFailure(t));
      if (t.deviation.empty()) unexplained = true;
      else if (std::find(deviations.begin(), deviations.end(), t.deviation) == deviations.end())
        deviations.push_back(t.deviation);
    }
    if (!r.failures.empty()) {
      r.outcome = unexplained ? Outcome::Fail : Outcome::Deviation;
      if (!unexplained)
        for (const std::string& d : deviations) r.deviation += (r.deviation.empty() ? "" : ",") + d;
      const NonFiniteOrigin nf = nonFiniteOrigin(checked.results, bs.id);
      if (nf.attributed)
        for (size_t k : nf.carriers)
          for (TermFailure& f : r.failures)
            if (f.term == checked.results[k].term.label()) {
              f.carried = true;
              f.carried_from = nf.origin_name;
            }
      r.reason = failureText(*headlineFailure(r));
      // With NaN/Inf in several terms, say where they arise (or that it cannot be told).
      if (nf.any && (!nf.carriers.empty() || !nf.attributed)) r.reason += "; " + nf.text;
    }
    out.push_back(std::move(r));
  }
  return out;
}

bool keepFreedMemory() {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  return mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1 && mallopt(M_TRIM_THRESHOLD, 256 << 20) == 1;
#else
  return false;
#endif
}

unsigned sweepJobs(unsigned requested) {
  return gl::forkSafeThreads(requested ? requested : std::max(1u, std::thread::hardware_concurrency()) + 1);
}

SweepResult runSweep(const std::vector<cases::Case>& all, const std::vector<Backend*>& evaluators,
                     const SweepOptions& o) {
  const auto t_start = clock_type::now();
  for (Backend* b : evaluators) {
    b->setTimeout(o.timeout_s);
  }
  // Persistent workers for this sweep only: whoever called keeps the setting it had (a
  // later render in the same process must not land in a worker it did not ask for).
  struct RestoreWorkers {
    bool was = gl::persistentWorkersEnabled();
    ~RestoreWorkers() { gl::setPersistentWorkers(was); }
  } restore_workers;
  gl::setPersistentWorkers(o.persistent_workers);
  const gl::WorkerStats stats0 = gl::workerStats();
  const unsigned jobs = sweepJobs(o.jobs);

  SweepResult res;
  for (Backend* b : evaluators) res.evaluators.push_back(b->id());
  res.cases.resize(all.size());
  std::mutex progress_mutex;
  Progress prog;
  prog.total = all.size();
  prog.phase = "cases";
  std::vector<coverage::Counts> counts(o.coverage ? all.size() : 0);
  std::vector<double> coverage_ms(counts.size(), 0.0);
  parallelFor(all.size(), jobs, [&](size_t k) {
    res.cases[k] = checkOne(all[k], evaluators, o.coverage ? &counts[k] : nullptr,
                            o.coverage ? &coverage_ms[k] : nullptr, o.tolerance);
    if (!o.progress) return;
    std::lock_guard<std::mutex> lk(progress_mutex);
    ++prog.done;
    for (const EvaluatorResult& r : res.cases[k].evaluators) prog.failed += isFailing(r.outcome);
    prog.elapsed_s = msSince(t_start) / 1000;
    prog.last = all[k].name;
    o.progress(prog);
  });
  res.wall_ms = msSince(t_start);
  for (size_t k = 0; k < counts.size(); ++k) {
    res.coverage.add(counts[k]);
    res.coverage_ms += coverage_ms[k];
  }

  // Failing cases: new ones first (not in the baseline), real failures before deviations.
  struct Failing {
    size_t c, e;
    int rank;
  };
  std::vector<Failing> failing;
  for (size_t c = 0; c < res.cases.size(); ++c)
    for (size_t e = 0; e < res.cases[c].evaluators.size(); ++e) {
      const EvaluatorResult& r = res.cases[c].evaluators[e];
      if (!isFailing(r.outcome)) continue;
      const bool known = o.baseline.count({res.cases[c].name, r.evaluator}) > 0;
      failing.push_back({c, e, (known ? 2 : 0) + (r.outcome == Outcome::Deviation ? 1 : 0)});
    }
  std::stable_sort(failing.begin(), failing.end(), [](const Failing& a, const Failing& b) { return a.rank < b.rank; });

  // Reproducers: the case's exact scene (every value explicit), one per failing case.
  const fs::path repro_dir = fs::path(o.out_dir) / "repro";
  std::map<size_t, json> repro;  // case index -> its full scene file
  for (const Failing& f : failing) {
    CaseOutcome& co = res.cases[f.c];
    if (repro.count(f.c)) continue;
    json j = reproducerScene(all[f.c], o.out_dir);
    co.reproducer = reproducerPath(co.name, o.out_dir);
    res.files.push_back({co.reproducer, j.dump(2) + "\n"});
    repro[f.c] = std::move(j);
  }
  for (const Failing& f : failing)
    if (!res.cases[f.c].reproducer.empty())
      res.cases[f.c].evaluators[f.e].replay = replayCommand(res.cases[f.c].reproducer, *evaluators[f.e], o.tolerance);

  // Images (heat maps of the failing terms) for the first few failing cases.
  std::set<size_t> imaged;
  for (const Failing& f : failing) {
    if (imaged.size() >= o.max_image_cases || imaged.count(f.c) || !repro.count(f.c)) continue;
    CaseOutcome& co = res.cases[f.c];
    std::vector<Backend*> which;  // the evaluators with values to show (not crashed or hung)
    for (const Failing& g : failing) {
      const Outcome out = res.cases[g.c].evaluators[g.e].outcome;
      if (g.c == f.c && (out == Outcome::Fail || out == Outcome::Deviation)) which.push_back(evaluators[g.e]);
    }
    if (which.empty()) continue;
    imaged.insert(f.c);
    const Scene scene = cases::materialize(all[f.c]);
    ImageWriter images((fs::path(o.out_dir) / "images").string());
    CheckOptions opt;
    opt.observer = &images;
    opt.profile = o.tolerance;
    checkScene(scene, which, opt);
    for (EvaluatorResult& r : co.evaluators)
      for (TermFailure& t : r.failures) {
        const fs::path p = fs::path(caseImageDir(images.dir(), scene)) / sanitizeName(r.evaluator) /
                           (sanitizeName(t.term) + ".error.png");
        std::error_code ec;
        if (fs::is_regular_file(p, ec)) t.error_image = p.string();
      }
  }

  // Reductions.
  struct Job {
    size_t c, e;
  };
  std::vector<Job> reduce;
  std::map<std::string, std::string> reduced_in;  // signature -> case that carries it
  for (const Failing& f : failing) {
    EvaluatorResult& r = res.cases[f.c].evaluators[f.e];
    if (o.reduce == "none" || !repro.count(f.c)) continue;
    if (r.outcome == Outcome::Timeout) {
      r.reduced_note = "not reduced: every candidate state could take the whole timeout";
      continue;
    }
    const bool by_signature = o.reduce == "signature" || r.outcome == Outcome::Deviation;
    const std::string sig = signatureOf(r);
    if (by_signature && reduced_in.count(sig)) {
      r.reduced_note = "not reduced: the same failure (evaluator, term kind" +
                       std::string(r.deviation.empty() ? "" : ", deviation " + r.deviation) + ") is reduced in " +
                       reduced_in[sig];
      continue;
    }
    if (reduce.size() >= o.max_reductions) {
      r.reduced_note = "not reduced: the limit of " + std::to_string(o.max_reductions) + " reductions was reached";
      continue;
    }
    reduced_in.emplace(sig, res.cases[f.c].name);
    reduce.push_back({f.c, f.e});
  }
  std::mutex files_mutex;
  prog = Progress{};
  prog.total = reduce.size();
  prog.phase = "reductions";
  parallelFor(reduce.size(), jobs, [&](size_t k) {
    const Job& jb = reduce[k];
    CaseOutcome& co = res.cases[jb.c];
    EvaluatorResult& r = co.evaluators[jb.e];
    ReductionTarget target = reductionTarget(r);
    target.profile = o.tolerance;
    Reduction red = reduceFailure(repro.at(jb.c), co.name + ".json", *evaluators[jb.e], target, o.max_evaluations);
    const std::string base = (repro_dir / (fileSafe(co.name) + "." + fileSafe(r.evaluator) + ".min")).string();
    const std::string replay = replayCommand(base + ".json", *evaluators[jb.e], o.tolerance);
    red.scene["description"] = "glparity sweep: case " + co.name + " reduced for " + r.evaluator + ": " + red.failure +
                               ". State: " + red.summary + ". `" + replay + "` replays it, " + "`glparity state " +
                               shellWord(base + ".json") + "` prints its GL calls.";
    std::string state_c;
    try {
      const std::vector<Scene> scenes = parseScene(red.scene.dump(), base + ".json");
      state_c = gl::stateProgramText(scenes);
    } catch (const std::exception& e) {
      state_c = "/* glparity state failed: " + std::string(e.what()) + " */\n";
    }
    std::lock_guard<std::mutex> lk(files_mutex);
    r.reduced = base + ".json";
    r.replay = replay;
    r.reduced_note = "reduced in " + std::to_string(red.evaluations) + " tries (" + std::to_string(red.steps) +
                     " simplifications): " + red.failure + "; state: " + red.summary;
    res.files.push_back({base + ".json", red.scene.dump(2) + "\n"});
    res.files.push_back({base + ".c", state_c});
    if (o.progress) {
      ++prog.done;
      prog.elapsed_s = msSince(t_start) / 1000;
      prog.last = co.name;
      o.progress(prog);
    }
  });

  gl::stopWorkers();
  const gl::WorkerStats stats1 = gl::workerStats();
  res.workers_started = stats1.started - stats0.started;
  res.worker_jobs = stats1.jobs - stats0.jobs;
  res.total_ms = msSince(t_start);
  return res;
}

}  // namespace glp::sweep
