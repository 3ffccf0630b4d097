// glparity fit-blinn --phong N [SCENE]: the Blinn exponent that best matches Phong's
// highlight with exponent N, by least squares over the scene's samples.
#include <iostream>

#include "cli/cli.hpp"
#include "core/errors.hpp"
#include "tools/teach/teach_common.hpp"
#include "tools/teach/teach_fit.hpp"

namespace glp::cli {
namespace {

struct FitArgs {
  std::string scene;
  std::string variant;
  double phong = 23;
};

GLP_REGISTER_COMMAND("fit-blinn", 43, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<FitArgs>();
  CLI::App* sub = app.add_subcommand(
      "fit-blinn", "Find the Blinn exponent whose highlight best matches Phong's (least squares over the scene's samples)");
  sub->add_option("--phong", a->phong, "The Phong (R.V) exponent to match, in [0,128]")->capture_default_str();
  sub->add_option("scene", a->scene, "Scene file (default: the article's bunny, scenes/default.json)");
  sub->add_option("--variant", a->variant,
                  "Use this variant of the scene file (default: the first; only the geometry, lights and materials "
                  "matter, the fit replaces the specular model and exponent)");
  return [a] {
    const std::string path = a->scene.empty() ? defaultScenePath() : a->scene;
    std::vector<Scene> scenes = teach::pickVariants(loadScenes({path}), a->variant, path);
    const Scene& scene = scenes.front();
    const SampleSet samples = doing("rasterizing the scene " + scene.name, [&] {
      return sceneSamples(scene);
    });
    const teach::PhongFitReport r =
        doing("fitting the scene " + scene.name, [&] { return teach::fitBlinnToPhong(scene, samples, a->phong); });
    std::cout << teach::formatFitReport(r, samples);
    return kExitPass;
  };
});

}  // namespace
}  // namespace glp::cli
