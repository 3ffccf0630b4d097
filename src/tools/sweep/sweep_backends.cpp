#include "tools/sweep/sweep_backends.hpp"

namespace glp::sweep {

EvaluatorSelection selectSweepEvaluators(const std::string& spec, const std::vector<std::string>& user_glsl,
                                         const std::vector<std::string>& implementations,
                                         const std::vector<std::string>& user_gles2) {
  return selectEvaluators(spec, user_glsl, kDefaultSweepBackends, implementations, user_gles2);
}

}  // namespace glp::sweep
