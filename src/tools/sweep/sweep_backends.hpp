// Evaluator selection for `glparity sweep`: the grammar of every subcommand
// (gl/selection.hpp selectEvaluators) with the sweep's default evaluators.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "gl/selection.hpp"

namespace glp::sweep {

/// The evaluators a sweep runs when --backends is not given: fixed function through
/// OSMesa on llvmpipe and softpipe, and the project's per-vertex GLSL on llvmpipe.
inline constexpr const char* kDefaultSweepBackends = "ff-osmesa-llvmpipe,ff-osmesa-softpipe,glsl-vertex-llvmpipe";

using glp::EvaluatorSelection;

/// selectEvaluators (gl/selection.hpp, the grammar every subcommand shares) with the
/// sweep's defaults above; `implementations`: --implementation arguments; `user_gles2`:
/// --user-gles2 arguments.
EvaluatorSelection selectSweepEvaluators(const std::string& spec, const std::vector<std::string>& user_glsl,
                                         const std::vector<std::string>& implementations = {},
                                         const std::vector<std::string>& user_gles2 = {});

}  // namespace glp::sweep
