// Evaluator selection for `glparity sweep`: the ids and globs of `glparity run
// --backends` (selection.hpp), plus a user's GLSL ("user-glsl:<name>", from --user-glsl
// files) and the fixed-function evaluator on a named EGL device ("ff-egl-device:<name>",
// see `glparity devices`).
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "core/backend.hpp"

namespace glp::sweep {

/// The evaluators a sweep runs when --backends is not given: fixed function through
/// OSMesa on llvmpipe and softpipe, and the project's per-vertex GLSL on llvmpipe.
inline constexpr const char* kDefaultSweepBackends = "ff-osmesa-llvmpipe,ff-osmesa-softpipe,glsl-vertex-llvmpipe";

struct EvaluatorSelection {
  std::vector<std::unique_ptr<Backend>> backends;
  /// Per backend: named by the user (its absence is exit code 3), or a default.
  std::vector<bool> requested;
};

/// `spec`: comma-separated items as `glparity run --backends` takes them, or
/// "user-glsl:<name>" (a --user-glsl file), or "ff-egl-device:<name>". Empty: the
/// defaults above, or only the user's GLSL when `user_glsl` is not empty.
/// `user_glsl`: files, each "FILE" (named after its stem) or "NAME=FILE"; each adds
/// the evaluator user-glsl:<name> to the selection. Throws InputError (an unreadable
/// file, a name used twice, an item that matches nothing).
EvaluatorSelection selectSweepEvaluators(const std::string& spec, const std::vector<std::string>& user_glsl);

}  // namespace glp::sweep
