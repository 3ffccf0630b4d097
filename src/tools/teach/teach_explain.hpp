// `glparity explain`: the whole GL 2.1 §2.14.1 equation at one sample, line by line,
// from the double reference, with the value every evaluator produced there.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "core/backend.hpp"
#include "reference/samples.hpp"
#include "core/scene.hpp"
#include "reference/terms.hpp"

namespace glp::teach {

/// One line of the equation at the sample.
struct ExplainLine {
  std::string key;            // machine name: "position_eye", "light0.vp", "light0.specular", "color"
  std::string symbol;         // as in the spec: "V_e", "VP_0", "n·ĥ_0", "c_pri"
  std::string what;           // short words: "eye-space position"
  std::vector<double> value;  // 1, 3 or 4 numbers (double reference)
  std::string cite;           // the part of GL 2.1 (§2.14.1 unless it is another section)
  std::string note;           // extra facts: clamped value, inputs, ...
  int light = -1;             // light index, or -1
};

/// What one evaluator produced at the sample, term by term.
struct EvaluatorAtPixel {
  std::string id;
  std::string status;  // "rendered", "n/a", "unavailable", "failed"
  std::string reason;  // why not rendered
  std::vector<std::array<double, 4>> terms;  // parallel to Explanation::terms when rendered
};

struct Explanation {
  std::string scene_name, scene_path, model;
  int x = -1, y = -1;
  double sample_offset = 0.75;  // where in the pixel the sample lies (kSampleOffset or kPixelCentre)
  size_t sample = 0;
  bool front_facing = true;
  std::vector<ExplainLine> lines;
  /// The scene's terms (activeTerms: ..., Sum last), the reference value of each at
  /// the sample (RGBA, the term's lit alpha), the case's tolerance per channel
  /// (deriveTolerances over all samples) and whether the sample is excluded there.
  std::vector<TermId> terms;
  std::vector<std::array<double, 4>> reference;
  std::vector<std::array<double, 4>> tolerance;
  std::vector<uint8_t> ambiguous;
  std::vector<EvaluatorAtPixel> evaluators;

  /// The line with `key`, or nullptr.
  const ExplainLine* line(const std::string& key) const;
};

/// The reference's equation at sample `i` of `samples` (rasterized from `scene`).
Explanation explainSample(const Scene& scene, const SampleSet& samples, size_t i);

/// Renders the single sample with each backend (n/a, unavailable and failed ones are
/// recorded with their reason, never thrown) and fills `e.evaluators`.
void addEvaluators(Explanation& e, const Scene& scene, const SampleSet& samples, size_t i,
                   const std::vector<Backend*>& backends);

/// Why a sample is excluded from a term, in words: ambiguityReason for the lighting
/// rules (tolerance.hpp) and the mesh-mode near-edge rule (kMeshNearEdge), "; "-joined.
std::string exclusionReason(uint8_t bits);

/// The text `glparity explain --full` prints: every line of the equation.
std::string formatExplanation(const Explanation& e);

/// The text `glparity explain` prints by default: per term its equation, the reference,
/// the tolerance and each evaluator's value with its difference (max over RGB), after a
/// header that says where the sample lies in the pixel and why.
std::string formatShortExplanation(const Explanation& e);

/// Where the sample lies in its pixel and why, in words.
std::string samplePositionText(const Explanation& e);

/// The same as JSON (`glparity explain --json`): scene, pixel, sample, lines[{key,
/// symbol, what, value[], cite, note, light}], terms[{label, reference[], tolerance[],
/// ambiguous, excluded_because (exclusionReason, or null), evaluators{id: value[]}}], evaluators[{id, status, reason}].
nlohmann::json explanationJson(const Explanation& e);

}  // namespace glp::teach
