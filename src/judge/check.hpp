// The core check: one scene, its aligned samples, the double reference, every
// selected evaluator and the per-term comparison. It writes nothing: an observer
// (report/images.hpp's ImageWriter) sees the reference and each evaluator's output.
#pragma once
#include <functional>
#include <string>
#include <vector>
#include "core/backend.hpp"
#include "judge/result.hpp"
#include "judge/tolerance.hpp"
#include "judge/tolerance_profile.hpp"

namespace glp {

/// Sees what the check of a scene produces, as it is produced.
class CheckObserver {
 public:
  virtual ~CheckObserver() = default;
  /// The reference of `scene`; returns where this case's outputs go, for
  /// CaseResult::images_dir ("" = nowhere).
  virtual std::string reference(const Scene& scene, const SampleSet& samples,
                                const ref::SampleEvaluation<double>& ev) = 0;
  /// One evaluator's output, after it was compared.
  virtual void evaluator(const Scene& scene, const SampleSet& samples,
                         const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol,
                         const RenderOutput& out, const std::string& id) = 0;
};

struct CheckOptions {
  /// nullptr: nobody watches. With jobs > 1 its evaluator() is called from several
  /// threads at once (one evaluator each); reference() always comes first, alone.
  CheckObserver* observer = nullptr;
  /// Evaluators checked side by side (each GL one renders in its own child process);
  /// 1: one after the other. The result is the same either way, in the evaluators' order.
  /// Bounded by the loop that runs them: one at a time in sanitized builds, whatever is
  /// asked (core/parallel.hpp, forkSafeThreads).
  unsigned jobs = 1;
  /// How the values are judged (judge/tolerance_profile.hpp); strict by default.
  ToleranceProfile profile = ToleranceProfile::Strict;
};

/// What the check of one scene produced (beyond the report entry), for callers
/// that need the raw data (tests, `explain`).
struct CheckData {
  SampleSet samples;
  ref::SampleEvaluation<double> reference;
  std::vector<std::pair<std::string, RenderOutput>> outputs;  // evaluator id -> output
};

/// Checks `scene` against `backends` (in order). Evaluators that are unavailable are
/// reported as skip with the reason, those that cannot express the scene as n/a, and
/// one that throws BackendError while rendering as fail with the error. Never prints.
CaseResult checkScene(const Scene& scene, const std::vector<Backend*>& backends,
                      const CheckOptions& options, CheckData* data = nullptr);

/// checkScene for every scene, results in order, without a barrier between cases: each
/// evaluator goes through the cases in order on one of options.jobs threads while the
/// others go through theirs. The results are those of checkScene, case by case. The
/// observer's reference() comes for every case before any evaluator(); `progress`, when
/// given, is told (from any thread, one call at a time) how many evaluator × case steps
/// are done, out of scenes.size() × backends.size().
std::vector<CaseResult> checkScenes(const std::vector<Scene>& scenes, const std::vector<Backend*>& backends,
                                    const CheckOptions& options,
                                    const std::function<void(size_t)>& progress = nullptr);


}  // namespace glp
