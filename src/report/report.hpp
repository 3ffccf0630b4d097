// The report of a run: a fixed-width text table for people and a JSON document for
// tools. Neither prints: both return text / JSON for the CLI to write.
#pragma once
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "judge/result.hpp"

namespace glp {

/// How the cases were judged, one paragraph: the summary of their tolerance profile
/// (judge/tolerance_profile.hpp; strict: toleranceModelSummary()).
std::string profileSummaryOf(const std::vector<CaseResult>& cases);

/// The heat-map colour scale written into error images and the JSON.
std::string errorScaleDescription();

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
/// `with_verdict`: end with the "overall: pass|fail|skip" line.
std::string formatTextReport(const std::vector<CaseResult>& cases, bool with_verdict = true);

/// The short report `glparity run` prints by default, no line over 120 columns: one line
/// per evaluator over all the cases (its verdict, how many cases gave each outcome, its
/// worst term as error / tolerance and in which case, the known deviations it shows), one
/// line per reason an evaluator did not run or could not express a case, the failing
/// terms worst first (at most 15, then how many more), and the exclusion warnings. No
/// verdict line: the caller prints it last. `color`: each evaluator's verdict in ANSI
/// colour (colorOutcome).
std::string formatSummaryReport(const std::vector<CaseResult>& cases, bool color = false);

/// `text` in the ANSI colour of outcome `o` (pass green, fail/crash/timeout bold red,
/// deviation magenta, skip and n/a yellow) when `color`, else `text` itself.
std::string colorOutcome(Outcome o, const std::string& text, bool color);

/// JSON report. Top level: "status", "scene" (the first case's scene file), "tolerance_model",
/// "tolerance_profile" (docs/tolerance-profiles.md), "error_scale", "warnings" (exclusionWarnings, prefixed "<scene>: "), "cases" (one per case:
/// scene, scene_path, model, samples, width, height, reference_ms, status), "backends" (one
/// per case × evaluator; nonfinite_origin: NonFiniteOrigin::text or null; readback_bits: 0
/// float, 8 an RGBA8 buffer) and "results"
/// (one per case × term × evaluator: scene, term, label, light, model, backend,
/// status, reason, samples, excluded_fraction, ambiguous_reasons, max_abs, rms, max_ulp, max_steps8, over, nan_count,
/// inf_count, ambiguous, undefined, tolerance, tolerance_derivation, tolerance_profile, time_ms, worst,
/// channels[]). Non-finite numbers are written as null and their key is listed in
/// that object's "nonfinite" array. Keys are sorted (deterministic).
nlohmann::json toJson(const std::vector<CaseResult>& cases);

/// The schema version of `run --json` (docs/run.md describes it); it changes when a key is
/// renamed, removed or changes its meaning, not when one is added.
inline constexpr int kRunJsonSchemaVersion = 1;

/// Adds where a machine-readable output came from (core/provenance.hpp): "schema_version",
/// "tool_version", "timestamp" (UTC, ISO 8601), "command" and "host".
void putProvenance(nlohmann::json& root, int schema_version);

}  // namespace glp
