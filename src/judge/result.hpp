// What the check of one scene produced: each evaluator's status and each term ×
// evaluator comparison. The report (report/) writes it as text, JSON, JUnit and images.
#pragma once
#include <string>
#include <vector>
#include "judge/compare.hpp"

namespace glp {

/// One evaluator in one case.
struct BackendStatus {
  std::string id, description, renderer, version;
  bool available = false;
  std::string reason;              // why unavailable / n/a / failed to render
  /// pass | fail | skip | n/a, or crash | timeout when its render died or hung
  Outcome status = Outcome::Skip;
  /// What the evaluator is (Backend::kind): the report groups by it, never by the id.
  EvaluatorKind kind = EvaluatorKind::Reference;
  double setup_ms = 0, render_ms = 0, readback_ms = 0;
  int readback_bits = 0;           // Backend::colorBits: 0 float, 8 an RGBA8 buffer
};

/// One scene (or scene variant) checked against every evaluator.
struct CaseResult {
  std::string scene_name, scene_path;
  std::string model;               // blinn | phong
  size_t samples = 0;
  int width = 0, height = 0;
  std::vector<BackendStatus> backends;
  std::vector<TermComparison> results;  // term × evaluator, evaluators in backends order
  double reference_ms = 0;         // the double reference over all samples
  std::string images_dir;          // where images went ("" = none)
  std::string tolerance_profile = "strict";  // the profile that judged (judge/tolerance_profile.hpp)
};

/// "blinn" or "phong".
std::string modelName(SpecularModel m);

/// Outcome of one case: fail if any result fails, else pass if any passes, else skip.
Outcome caseOutcome(const CaseResult& c);
/// outcomeName(caseOutcome(c)).
std::string caseStatusName(const CaseResult& c);

/// Outcome of a run: fail if any case fails, else pass if any passes, else skip.
Outcome overallOutcome(const std::vector<CaseResult>& cases);

/// Overall status of a run: "fail" if any result fails, else "pass" if any result
/// passes, else "skip" (nothing could be compared).
std::string overallStatusName(const std::vector<CaseResult>& cases);

}  // namespace glp
