// GL error parity (`glparity run --gl-errors`).
//
// The values GL 2.1 refuses (shininess or spot exponent outside [0,128], a spot cutoff
// outside [0,90] that is not 180, a negative attenuation factor, a light beyond
// GL_MAX_LIGHTS, an enum a lighting call does not take) are sent on purpose to each
// fixed-function evaluator: the call must raise the error the spec names and leave the
// state unchanged (GL 2.1 §2.5: "the command generating the error is ignored"). Valid
// boundary values (0, 128, 90, 180) are sent too: they must raise nothing and take
// effect. Beside each, the reference's own validation (the scene-file reader, which
// refuses what GL refuses) is given the same value in a scene and must agree.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/backend.hpp"
#include "gl/backend_fixed.hpp"

namespace glp {

struct GlErrorCase {
  std::string name;       // dotted, e.g. "light.spot_exponent.above_128"
  std::string call;       // the C call, e.g. "glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 128.5f)"
  std::string rule;       // the GL 2.1 rule that decides it
  unsigned expected = 0;  // GL_INVALID_VALUE, GL_INVALID_ENUM, or GL_NO_ERROR for a valid value
  GlCallProbe probe;
  /// The same value in a scene file: a JSON pointer into a small base scene and the value
  /// put there. Empty when the scene format cannot express it (an enum it never writes).
  std::string scene_pointer;
  nlohmann::json scene_value;
};

/// The catalogue: every refused-value rule of glLight, glMaterial, glLightModel and
/// glColorMaterial, each with its valid boundary values.
const std::vector<GlErrorCase>& glErrorCatalogue();

/// The reference's validation of one case's value.
struct GlErrorReference {
  bool applicable = false;  // the case has a scene form
  bool refused = false;     // the scene reader refused it (InputError)
  std::string message;      // its message
  bool agrees = false;      // refused exactly when GL must raise an error (or not applicable)
};
GlErrorReference referenceValidation(const GlErrorCase& c);

struct GlErrorResult {
  std::string case_name, backend;
  /// pass, fail, skip, or crash / timeout when the probing process died or hung
  Outcome status = Outcome::Skip;
  bool observed = false;  // the calls were made and read back (error, before, after are set)
  std::string reason;  // for fail and skip: what went wrong, in words
  unsigned setup_error = 0, error = 0, further_errors = 0;
  double before = 0, after = 0;
  bool state_ok = false;  // unchanged after an error; set to the value after a valid call
};

struct GlErrorReport {
  std::vector<GlErrorCase> cases;
  std::vector<GlErrorReference> reference;  // per case
  std::vector<std::string> backends;        // the fixed-function evaluators probed
  std::vector<std::string> renderers;       // per backend (GL_RENDERER), empty when skipped
  std::vector<std::string> not_probed;      // "<id>: <why>" for selected evaluators without legacy state
  std::vector<GlErrorResult> results;       // per case x backend
  bool pass() const;                        // every result pass (or skip) and the reference agrees
};

/// Probes every fixed-function evaluator among `backends` (one isolated child each); an
/// unavailable one gets `skip` results with its reason. Throws only for programming
/// errors; a GL evaluator that crashes is a `fail` of its results.
GlErrorReport checkGlErrors(const std::vector<Backend*>& backends,
                            const std::vector<GlErrorCase>& cases = glErrorCatalogue());

/// The schema version of `run --gl-errors --json` (changes when a key is renamed, removed
/// or changes its meaning).
inline constexpr int kGlErrorsJsonSchemaVersion = 1;
nlohmann::json toJson(const GlErrorReport& r);
std::string formatText(const GlErrorReport& r);
/// "GL_INVALID_VALUE", "GL_NO_ERROR", or "0x...." for others.
std::string glErrorName(unsigned e);

}  // namespace glp
