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

/// Fixed-width text table, one row per term × evaluator, preceded by a header that
/// states how the tolerance is derived and followed by the evaluator summary.
std::string formatTextReport(const std::vector<CaseResult>& cases);

/// JSON report. Top level: "status", "scene" (the first case's scene file), "tolerance_model",
/// "error_scale", "cases" (one per case: scene, scene_path, model, samples, width,
/// height, reference_ms, status), "backends" (one per case × evaluator) and "results"
/// (one per case × term × evaluator: scene, term, label, light, model, backend,
/// status, reason, samples, max_abs, rms, max_ulp, max_steps8, over, nan_count,
/// inf_count, ambiguous, undefined, tolerance, tolerance_derivation, time_ms, worst,
/// channels[]). Non-finite numbers are written as null and their key is listed in
/// that object's "nonfinite" array. Keys are sorted (deterministic).
nlohmann::json toJson(const std::vector<CaseResult>& cases);

}  // namespace glp
