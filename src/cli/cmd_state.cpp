// glparity state SCENE: the exact legacy GL calls (C) that set the scene's lighting
// state, and the GL defaults it relies on.
#include <iostream>

#include "cli/cli.hpp"
#include "core/errors.hpp"
#include "tools/teach/teach_common.hpp"
#include "gl/gl_calls.hpp"

namespace glp::cli {
namespace {

struct StateArgs {
  std::string scene;
  std::string variant;
  std::string out;
};

GLP_REGISTER_COMMAND("state", 41, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<StateArgs>();
  CLI::App* sub = app.add_subcommand(
      "state", "Print the glLight*/glMaterial*/glLightModel*/glColorMaterial/glEnable calls (C) that set a scene's state");
  sub->add_option("scene", a->scene, "Scene file (default: scenes/default.json; one function per variant)");
  sub->add_option("--variant", a->variant, "Only this variant of the scene file");
  sub->add_option("-o,--out", a->out, "Write the C file here instead of printing it");
  return [a] {
    const std::string path = a->scene.empty() ? defaultScenePath() : a->scene;
    const std::vector<Scene> scenes = teach::pickVariants(loadScenes({path}), a->variant, path);
    if (!a->out.empty()) checkOutputFile(a->out, "--out");
    const std::string text = doing("writing the state calls of " + quotedPath(path), [&] { return gl::stateProgramText(scenes); });
    if (a->out.empty()) std::cout << text;
    else writeFileAtomic(a->out, text);
    return kExitPass;
  };
});

}  // namespace
}  // namespace glp::cli
