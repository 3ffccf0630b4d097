// glparity figure [--out DIR]: the seed article's Figure 2 as one labelled contact
// sheet, with each GL evaluator's render and error heat map.
#include <iostream>

#include "cli/cli.hpp"
#include "core/errors.hpp"
#include "tools/teach/teach_common.hpp"
#include "tools/teach/teach_figure.hpp"

namespace glp::cli {
namespace {

struct FigureArgs {
  std::string scene;
  std::string out_dir = "glparity-out";
  std::string backends;
  bool no_evaluators = false;
};

GLP_REGISTER_COMMAND("figure", 42, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<FigureArgs>();
  CLI::App* sub = app.add_subcommand(
      "figure", "Reproduce the article's Figure 2 (summands, sums, each GL evaluator's render and error) as one PNG");
  sub->add_option("scene", a->scene, "Scene file with one variant per specular panel (default: scenes/default.json)");
  sub->add_option("--out", a->out_dir, "Directory for figure2.png")->capture_default_str();
  sub->add_option("--backends", a->backends, "GL evaluators to add as rows (ids or globs; default: all)");
  sub->add_flag("--no-evaluators", a->no_evaluators, "Only the reference rows (no GL context is made)");
  return [a] {
    const std::string path = a->scene.empty() ? defaultScenePath() : a->scene;
    const std::vector<Scene> scenes = loadScenes({path});
    checkOutputDir(a->out_dir, "--out");
    EvaluatorSelection sel;
    if (!a->no_evaluators) sel = selectEvaluators(a->backends);
    std::vector<std::pair<std::string, std::string>> missing;
    if (!a->no_evaluators) missing = requestedUnavailable(sel);
    std::vector<Backend*> backends;
    for (auto& b : sel.backends) backends.push_back(b.get());
    const teach::FigureResult r = doing("writing the figure of " + quotedPath(path) + " under " + quotedPath(a->out_dir),
                                        [&] { return teach::writeFigure(scenes, backends, a->out_dir); });
    std::cout << "figure: " << r.png_path << "\n  specular columns:";
    for (const auto& c : r.columns) std::cout << " [" << c << "]";
    std::cout << "\n  evaluator rows:";
    for (const auto& e : r.evaluators) std::cout << " " << e;
    if (r.evaluators.empty()) std::cout << " none";
    std::cout << "\n";
    if (r.fit)
      std::cout << "  fit-blinn: Phong " << teach::num(r.fit->phong_exponent) << " ~ Blinn "
                << teach::num(r.fit->fit.exponent, 6) << " (RMS residual " << teach::num(r.fit->fit.rms, 4)
                << "); the article's Blinn " << teach::num(teach::kArticleBlinn) << ": RMS "
                << teach::num(r.fit->article.rms, 4) << "\n";
    for (auto& [id, why] : missing) std::cerr << "glparity: requested evaluator " << id << " is unavailable: " << why << "\n";
    return missing.empty() ? kExitPass : kExitUnavailable;
  };
});

}  // namespace
}  // namespace glp::cli
