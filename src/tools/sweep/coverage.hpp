// Decision coverage of the lighting equation (GL 2.1 §2.14.1): which side of each
// decision the double reference takes at the samples of a set of cases (docs/coverage.md).
//
// A decision is a point where the reference's evaluation of a sample goes one way or
// another: a directional or a positional light, inside / on the edge of / outside a
// spot cone, n·VP above / at / below zero, a clamp that bites or not. A sweep whose
// cases never send a sample down one side cannot catch a bug that lives only there;
// the table says which sides the cases reach, and how often.
//
// The counts come from a pass of their own over the samples (ref::evaluate and the
// tolerance model's ambiguity), run only when coverage is asked for: the reference's
// blocked kernel is left as it is.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "reference/samples.hpp"
#include "core/scene.hpp"

namespace glp::coverage {

/// One decision of the lighting equation and its sides.
struct Decision {
  std::string name;                // "spot.facing"
  std::vector<std::string> sides;  // "front", "behind", ...
  /// What one count is: "sample" (per sample) or "sample x light" (per sample and
  /// enabled light, for the decisions of one light's terms).
  std::string unit;
  std::string what;                // one line: where in §2.14.1, when it is counted
};

/// Every decision, in table order. The sides of each are disjoint; a sample (or sample
/// x light) is counted on at most one side of a decision, and only where the decision
/// applies (spot.cone only for a light with a cone, clamp.secondary only with
/// separate specular and clamping, ...).
const std::vector<Decision>& decisions();

/// Samples per side: [decision][side], parallel to decisions().
struct Counts {
  std::vector<std::vector<uint64_t>> samples;
  Counts();
};

/// Counts the sides that the reference takes lighting `scene` at `samples` (the
/// samples of that scene, as rasterizeSamples gives them). The cone edge and n·VP = 0
/// are the tolerance model's ambiguous bands (deriveTolerances: kNearSpotCutoff,
/// kNearSpecularStep): a sample within them is counted on "edge" / "zero", not on
/// either side.
Counts countDecisions(const Scene& scene, const SampleSet& samples);

/// The counts over many cases.
struct Table {
  std::vector<std::vector<uint64_t>> samples;  // [decision][side]
  std::vector<std::vector<uint64_t>> cases;    // cases with at least one count there
  size_t case_count = 0;
  Table();
  /// Adds one case's counts.
  void add(const Counts& c);
  /// The decision sides that no sample took.
  size_t uncovered() const;
  /// "decision/side" of every uncovered side, in table order.
  std::vector<std::string> uncoveredSides() const;
};

/// The table as text: decision, side, samples, cases, "UNCOVERED" where no sample took
/// the side, and a last line "N uncovered decision sides".
std::string tableText(const Table& t);

/// The table as CSV: decision,side,unit,samples,cases,covered (a header row first).
std::string tableCsv(const Table& t);

}  // namespace glp::coverage
