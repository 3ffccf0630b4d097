// The GoogleTest names of glparity-cases: one test per case x evaluator, named so that
// every gtest filter, runner and report takes it (docs/runners.md "Test names").
//
//   suite  the case's group (cases::groupOf: "lighting.spot"), its first letter upper case
//   test   the rest of the case name, "__", the evaluator id
//
//   lighting.spot.cutoff_edge.exp128 x ff-osmesa-llvmpipe
//       -> Lighting_Spot.cutoff_edge_Exp128__ffOsmesaLlvmpipe
//   corpus.default.phong-23 x glsl-vertex-llvmpipe -> Corpus_Default.phongZ23__glslVertexLlvmpipe
//
// A gtest filter gives '-' ':' '*' '?' a meaning and '.' separates suite and test (and
// deqp-runner reads a listed line holding a '.' as a suite), so a name holds only
// [A-Za-z0-9_]. Case names and evaluator ids are lower case, which leaves the upper case
// letters free to mark what they cannot hold; each part is written character by
// character:
//
//   a-z 0-9         themselves
//   _               itself (but one right after another, or at the end of a part: ZZ5F)
//   . then a-y      _ and that letter in upper case        (".spot" -> "_Spot")
//   - then a-y      that letter in upper case              ("-osmesa" -> "Osmesa"), except
//                   at the start of a part or after a "_" (then ZZ2D)
//   - then 0-9      Z and the digit                        ("-23" -> "Z23")
//   anything else   ZZ and its byte as two upper-case hex digits (':' -> ZZ3A, '+' -> ZZ2B)
//
// So the mapping is one to one (decodePart(encodePart(s)) == s for every s, tested), and a
// test name gives back its case and evaluator without the catalogue (parseTestName).
#pragma once
#include <optional>
#include <string>

namespace glp::cases {

/// One part (a suite's group, a test's case rest or evaluator) in [A-Za-z0-9_].
std::string encodePart(const std::string& s);
/// The inverse of encodePart; nullopt for text encodePart never writes.
std::optional<std::string> decodePart(const std::string& s);

struct TestName {
  std::string suite, test;
  std::string full() const { return suite + "." + test; }
};

/// The gtest suite and test of case `case_name` on evaluator `evaluator` (not empty). A
/// case name's first and last components are not empty (cases::nameComponent never gives
/// an empty one): "a." and "a" would have one name.
TestName testNameOf(const std::string& case_name, const std::string& evaluator);

struct CaseAndEvaluator {
  std::string case_name, evaluator;
};
/// The case and evaluator of a gtest name ("Suite.test", or suite and test apart);
/// nullopt for a name testNameOf never gives.
std::optional<CaseAndEvaluator> parseTestName(const std::string& suite, const std::string& test);
std::optional<CaseAndEvaluator> parseTestName(const std::string& full_name);

}  // namespace glp::cases
