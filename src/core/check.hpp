// The core check: one scene, its aligned samples, the double reference, every
// selected evaluator, the per-term comparison and (optionally) the images.
#pragma once
#include <string>
#include <vector>
#include "backend.hpp"
#include "report.hpp"

namespace glp {

struct CheckOptions {
  std::string out_dir;   // images under DIR/<scene>/ ("" = no images)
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


}  // namespace glp
