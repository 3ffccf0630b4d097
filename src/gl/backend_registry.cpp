// Every evaluator compiled into this build, in report order.
#include "core/backend.hpp"
#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "gl/backend_reference.hpp"

namespace glp {

std::vector<std::unique_ptr<Backend>> makeAllBackends() {
  std::vector<std::unique_ptr<Backend>> all = makeReferenceBackends();
  for (auto* make : {&makeFixedFunctionBackends, &makeGlslBackends})
    for (auto& b : make()) all.push_back(std::move(b));
  return all;
}

}  // namespace glp
