// Observable decision coverage of the lighting equation (GL 2.1 §2.14.1): which side of
// each decision the double reference takes at the samples of a set of cases, at how many
// of them the comparison judges a term the decision feeds, and at how many of those
// forcing the decision to another side would move a judged term by more than its
// tolerance (docs/coverage.md).
//
// A decision is a point where the reference's evaluation of a sample goes one way or
// another: a directional or a positional light, inside / on the edge of / outside a
// spot cone, n·VP above / at / below zero, a clamp that bites or not. A side counts as
// covered only where a bug taking the wrong value there would be seen: at a judged
// sample of a judged term whose value the other side changes beyond the tolerance. The
// reference computes those other values itself (ref::Forced, or the state with the
// decision changed), so the metric needs no mutants.
//
// The counts come from a pass of their own over the samples, run only when coverage is
// asked for: the reference's blocked kernel is left as it is.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reference/samples.hpp"
#include "core/scene.hpp"

namespace glp::coverage {

/// One decision of the lighting equation and its sides.
struct Decision {
  std::string name;                // "spot.facing"
  std::vector<std::string> sides;  // "front", "behind", ...
  /// What one count is: "sample", "sample x light" or "sample x channel".
  std::string unit;
  std::string what;                // one line: where in §2.14.1, when it is counted
  /// Per side: why no sample can make it observable ("" for a side that can be): the
  /// spec leaves the value undefined there, float cannot decide it, or every side gives
  /// the same value there. docs/coverage.md justifies each.
  std::vector<std::string> unobservable;
};

/// Every decision, in table order. The sides of each are disjoint; a sample (or sample
/// x light) is counted on at most one side of a decision, and only where the decision
/// applies (spot.cone only for a light with a cone, clamp.secondary only with
/// separate specular and clamping, ...).
const std::vector<Decision>& decisions();

/// Per side ([decision][side], parallel to decisions()): the samples that take it, the
/// judged ones (some term the decision feeds is judged there, docs/exclusion-rules.md),
/// and the observable ones (at a judged term, another side's value differs from the
/// reference by more than that term's tolerance).
struct Counts {
  std::vector<std::vector<uint64_t>> samples, judged, observable;
  Counts();
};

/// Counts the sides that the reference takes lighting `scene` at `samples` (the
/// samples of that scene, as rasterizeSamples gives them), judged and observable under
/// the strict tolerance model. The cone edge and n·VP = 0 are the tolerance model's
/// ambiguous bands (kNearSpotCutoff, kNearSpecularStep) and n·VP = 0 exactly: a sample
/// there is counted on "edge" / "zero", not on either side.
Counts countDecisions(const Scene& scene, const SampleSet& samples);

/// The counts over many cases.
struct Table {
  std::vector<std::vector<uint64_t>> samples, judged, observable;  // [decision][side]
  std::vector<std::vector<uint64_t>> cases;  // cases with at least one observable count there
  size_t case_count = 0;
  Table();
  /// Adds one case's counts.
  void add(const Counts& c);
  /// "decision/side" of every side no sample took, in table order.
  std::vector<std::string> uncoveredSides() const;
  /// "decision/side" of every side with no observable sample and no documented reason
  /// (Decision::unobservable), in table order.
  std::vector<std::string> unobservedSides() const;
  size_t unobserved() const { return unobservedSides().size(); }
  /// "decision/side" of the sides with no observable sample that have a documented reason.
  std::vector<std::string> unobservableSides() const;
};

/// The table as text: decision, side, samples, judged, observable, cases, unit, and
/// "UNOBSERVED" where no sample is observable ("unobservable: <reason>" where the side
/// cannot be); a last line "N unobserved decision sides (M unobservable, documented)".
std::string tableText(const Table& t);

/// The table as CSV: decision,side,unit,samples,judged,observable,cases,status (a header
/// row first); status is `observed`, `UNOBSERVED` or `unobservable`.
std::string tableCsv(const Table& t);

/// The table as JSON (docs/schemas/coverage.schema.json).
nlohmann::json tableJson(const Table& t);

}  // namespace glp::coverage
