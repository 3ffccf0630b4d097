#include "tools/sweep/sweep_backends.hpp"

namespace glp::sweep {

EvaluatorSelection selectSweepEvaluators(const std::string& spec, const std::vector<std::string>& user_glsl) {
  return selectEvaluators(spec, user_glsl, kDefaultSweepBackends);
}

}  // namespace glp::sweep
