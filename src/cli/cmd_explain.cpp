// glparity explain SCENE --pixel X,Y: the whole GL 2.1 §2.14.1 equation at one
// sample, and what each evaluator produced there.
#include <iostream>

#include "cli/cli.hpp"
#include "cli/text_wrap.hpp"
#include "core/errors.hpp"
#include "tools/teach/teach_common.hpp"
#include "tools/teach/teach_explain.hpp"

namespace glp::cli {
namespace {

struct ExplainArgs {
  std::string scene;
  std::string pixel;
  std::string variant;
  std::string backends;
  bool no_evaluators = false;
  bool json = false;
  bool full = false;
  std::vector<std::string> user_glsl, user_gles2;
  std::vector<std::string> implementations;
};

int explainCommand(const ExplainArgs& a) {
  int x = 0, y = 0;
  teach::parsePixel(a.pixel, &x, &y);
  const std::string path = a.scene.empty() ? defaultScenePath() : a.scene;
  std::vector<Scene> scenes = teach::pickVariants(loadScenes({path}), a.variant, path);
  // Short by default: one variant (the first, unless --variant names one); --full and
  // --json explain every variant.
  std::string others;
  if (!a.full && !a.json && scenes.size() > 1) {
    for (size_t k = 1; k < scenes.size(); ++k) others += (others.empty() ? "" : ", ") + scenes[k].name;
    scenes.resize(1);
  }
  EvaluatorSelection sel;
  if (!a.no_evaluators) sel = selectEvaluators(a.backends, a.user_glsl, "all", a.implementations, a.user_gles2);
  std::vector<Backend*> backends;
  for (auto& b : sel.backends) backends.push_back(b.get());
  // Refuse a bad pixel before rendering anything.
  std::vector<SampleSet> sets;
  std::vector<size_t> index;
  doing("finding the pixel " + a.pixel + " in " + quotedPath(path), [&] {
    for (const Scene& s : scenes) {
      sets.push_back(sceneSamples(s));
      index.push_back(teach::findSample(sets.back(), x, y, s.name));
    }
  });
  std::vector<std::pair<std::string, std::string>> missing;
  if (!a.no_evaluators) missing = requestedUnavailable(sel);
  nlohmann::json all = nlohmann::json::array();
  for (size_t k = 0; k < scenes.size(); ++k) {
    teach::Explanation e = doing("explaining the pixel " + a.pixel + " of the scene " + scenes[k].name, [&] {
      teach::Explanation ex = teach::explainSample(scenes[k], sets[k], index[k]);
      teach::addEvaluators(ex, scenes[k], sets[k], index[k], backends);
      return ex;
    });
    if (a.json) all.push_back(teach::explanationJson(e));
    else
      std::cout << (k ? "\n" : "")
                << wrapText(a.full ? teach::formatExplanation(e) : teach::formatShortExplanation(e), terminalWidth());
  }
  if (!others.empty())
    std::cout << wrapText("\nthe other variants of the file: " + others +
                              " (--variant NAME explains one, --full every line of the equation for all)\n",
                          terminalWidth());
  else if (!a.full && !a.json)
    std::cout << "\n--full: every line of the equation (positions, vectors, factors, the sums)\n";
  if (a.json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
  for (auto& [id, why] : missing)
    std::cerr << "glparity: requested evaluator " << id << " is unavailable: " << why << "\n";
  return missing.empty() ? kExitPass : kExitUnavailable;
}

GLP_REGISTER_COMMAND("explain", 40, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<ExplainArgs>();
  CLI::App* sub = app.add_subcommand(
      "explain", "Print the whole lighting equation (GL 2.1 §2.14.1) at one pixel, and each evaluator's value there");
  sub->add_option("scene", a->scene, "Scene file (default: scenes/default.json; its first variant unless --variant or --full)");
  sub->add_option("--pixel", a->pixel, "X,Y in GL window coordinates: (0,0) is the LOWER-left pixel, as the JSON report's worst pixel")
      ->required();
  sub->add_option("--variant", a->variant, "Only this variant of the scene file");
  sub->add_option("--backends", a->backends, "Evaluators to show (ids or globs; default: all)");
  sub->add_option("--user-glsl", a->user_glsl,
                  "Also show your own GLSL lighting shader (FILE or NAME=FILE; repeatable): the evaluator "
                  "user-glsl:NAME; alone, only it (docs/user-glsl.md)");
  sub->add_option("--user-gles2", a->user_gles2,
                  "Also show a GLES2-based emulator's GLSL ES 1.00 lighting shader ([NAME=]FILE[,map=MAP.json]; "
                  "repeatable): the evaluator user-gles2:NAME; alone, only it (docs/user-gles2.md)");
  sub->add_option("--implementation", a->implementations, kImplementationHelp);
  sub->add_flag("--no-evaluators", a->no_evaluators, "The reference only (no GL context is made)");
  sub->add_flag("--json", a->json, "Print JSON instead of text (every variant, every line)");
  sub->add_flag("--full", a->full,
                "Every line of the equation (positions, vectors, factors, sums) for every variant; by default one "
                "variant, and per term its equation and each evaluator's value and difference");
  return [a] { return explainCommand(*a); };
});

}  // namespace
}  // namespace glp::cli
