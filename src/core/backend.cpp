#include "core/backend.hpp"

#include "core/shell_word.hpp"

namespace glp {

std::string kindName(EvaluatorKind k) {
  switch (k) {
    case EvaluatorKind::Reference: return "reference";
    case EvaluatorKind::FixedFunction: return "fixed-function";
    case EvaluatorKind::Glsl: return "glsl";
    case EvaluatorKind::UserGlsl: return "user-glsl";
  }
  return "reference";
}

std::string galliumDriverName(GalliumDriver d) {
  switch (d) {
    case GalliumDriver::Llvmpipe: return "llvmpipe";
    case GalliumDriver::Softpipe: return "softpipe";
    case GalliumDriver::None: break;
  }
  return "";
}

std::string Backend::replayCommand(const std::string& scene_file) const {
  return "glparity run " + shellWord(scene_file) + " --backends " + shellWord(id());
}

}  // namespace glp
