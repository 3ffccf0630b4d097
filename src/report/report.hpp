// The report of a run: a fixed-width text table for people and a JSON document for
// tools. Neither prints: both return text / JSON for the CLI to write.
#pragma once
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "compare.hpp"

namespace glp {

/// One evaluator in one case.
struct BackendStatus {
  std::string id, description, renderer, version;
  bool available = false;
  std::string reason;              // why unavailable / n/a / failed to render
  std::string status;              // pass | fail | skip | n/a
  double setup_ms = 0, render_ms = 0, readback_ms = 0;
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
};

/// "blinn" or "phong".
std::string modelName(SpecularModel m);

/// The heat-map colour scale written into error images and the JSON.
std::string errorScaleDescription();

/// Overall status of a run: "fail" if any result fails, else "pass" if any result
/// passes, else "skip" (nothing could be compared).
std::string overallStatusName(const std::vector<CaseResult>& cases);

/// A term × evaluator that excludes more than this fraction of its samples (as
/// ambiguous) is warned about: a rule that excludes that much hides what it should judge.
inline constexpr double kExcludedWarningFraction = 0.01;

/// One line per term of `c` excluding more than kExcludedWarningFraction of its samples
/// on some evaluator: "warning: light0.specular excludes 3.2 % of its samples on
/// ff-osmesa-llvmpipe, ff-egl-llvmpipe (64 of 2000; reasons: ...)" (evaluators with the
/// same count and reasons share a line). Empty when none does.
std::vector<std::string> exclusionWarnings(const CaseResult& c);

/// The failing terms of evaluator `backend_id` in `c`, where the NaN/Inf arise first
/// (nonFiniteOrigin), then the other failing terms, then those that only carry the
/// NaN/Inf; each "label: reason". Empty when none fails.
std::vector<std::string> failureListing(const CaseResult& c, const std::string& backend_id);

/// Fixed-width text table, one row per term × evaluator, preceded by a header that
/// states how the tolerance is derived and followed by the exclusion warnings, the
/// failures per evaluator (failureListing) and the evaluator summary.
std::string formatTextReport(const std::vector<CaseResult>& cases);

/// JSON report. Top level: "status", "scene" (the first case's scene file), "tolerance_model",
/// "error_scale", "warnings" (exclusionWarnings, prefixed "<scene>: "), "cases" (one per case:
/// scene, scene_path, model, samples, width, height, reference_ms, status), "backends" (one
/// per case × evaluator; nonfinite_origin: NonFiniteOrigin::text or null) and "results"
/// (one per case × term × evaluator: scene, term, label, light, model, backend,
/// status, reason, samples, excluded_fraction, ambiguous_reasons, max_abs, rms, max_ulp, max_steps8, over, nan_count,
/// inf_count, ambiguous, undefined, tolerance, tolerance_derivation, time_ms, worst,
/// channels[]). Non-finite numbers are written as null and their key is listed in
/// that object's "nonfinite" array. Keys are sorted (deterministic).
nlohmann::json toJson(const std::vector<CaseResult>& cases);

}  // namespace glp
