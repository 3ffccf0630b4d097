// glparity timing [SCENE...]: every evaluator and variant, error against run time.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/cli.hpp"
#include "core/errors.hpp"
#include "report/report.hpp"
#include "tools/timing/timing.hpp"

namespace glp::cli {
namespace {

namespace fs = std::filesystem;

struct TimingArgs {
  std::vector<std::string> scenes;
  std::string csv, json, plot = "glparity-timing.png";
  bool no_plot = false, quiet = false, cold = false, full = false;
  std::string sizes, levels;  // "" = the default of the mode (quick: none; --full: the lists below)
  timing::TimingOptions o;
};

/// The sweeps of --full: image sizes and sphere tessellation levels.
constexpr const char* kFullSizes = "64,128,256,512,1024";
constexpr const char* kFullLevels = "2,4,8,16,32,64";

std::vector<int> intList(const std::string& s, const std::string& option) {
  std::vector<int> v;
  if (s == "none") return v;
  for (const std::string& item : splitList(s)) {
    size_t used = 0;
    int x = 0;
    try {
      x = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size()) throw InputError(option, item, "expected a comma-separated list of integers (or none)");
    v.push_back(x);
  }
  return v;
}

/// FILE for a single case, else FILE's stem + "-" + the case (slashes as dashes) + ext.
std::string perCase(const std::string& file, const std::string& scene, size_t cases, const std::string& suffix = "") {
  const fs::path p(file);
  std::string name = scene;
  for (char& ch : name)
    if (ch == '/' || ch == ' ') ch = '-';
  const std::string stem = p.stem().string() + (cases > 1 ? "-" + name : "") + suffix;
  return (p.parent_path() / (stem + p.extension().string())).string();
}

/// Plots through a temporary name, renamed into place.
void plot(const std::string& script, const std::string& tmp, const std::string& png) {
  doing("plotting " + quotedPath(png) + " with gnuplot", [&] { timing::runGnuplot(script); });
  std::error_code ec;
  fs::rename(tmp, png, ec);
  if (ec) throw InputError(png, "", "cannot rename the plot into place: " + ec.message());
}

int timingCommand(TimingArgs& a) {
  std::vector<std::string> paths = a.scenes;
  if (paths.empty()) paths.push_back(defaultScenePath());
  const std::vector<Scene> scenes = loadScenes(paths);
  // Quick by default: the evaluators on the scene at its own size. --full adds the sweeps.
  a.o.sizes = intList(!a.sizes.empty() ? a.sizes : a.full ? kFullSizes : "none", "--sizes");
  a.o.levels = intList(!a.levels.empty() ? a.levels : a.full ? kFullLevels : "none", "--levels");
  if (!a.no_plot && fs::path(a.plot).extension() != ".png")
    throw InputError("--plot", a.plot, "the plot is written as PNG: give a file ending in .png");

  if (!a.csv.empty()) checkOutputFile(a.csv, "--csv");
  if (!a.json.empty()) checkOutputFile(a.json, "--json");
  if (!a.no_plot) checkOutputFile(a.plot, "--plot");

  // The GL children inherit the environment: with it set, Mesa compiles every program cold.
  if (a.cold) setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
  const bool progress = progressToTerminal() && !a.quiet;
  const timing::TimingReport report = doing("timing the scenes", [&] {
    return timing::runTiming(scenes, a.o, [&](const std::string& line) {
      if (progress) std::fprintf(stderr, "\r%s ...\x1b[K", line.c_str());
    });
  });
  if (progress) std::fprintf(stderr, "\r\x1b[K");

  if (!a.csv.empty()) writeFileAtomic(a.csv, timing::timingCsv(report));
  if (!a.json.empty()) {
    nlohmann::json j = timing::timingJson(report);
    putProvenance(j, timing::kTimingJsonSchemaVersion);
    writeFileAtomic(a.json, j.dump(2) + "\n");
  }
  std::vector<std::string> written;
  std::string no_plot_reason;
  if (!a.no_plot) {
    if (auto why = timing::gnuplotUnavailable()) {
      no_plot_reason = *why;
    } else {
      // One image of every case (stacked panels), named as --plot says.
      const std::string png = a.plot;
      if (fs::path(png).has_parent_path()) {
        std::error_code ec;
        fs::create_directories(fs::path(png).parent_path(), ec);
        if (ec) throw InputError(png, "", "cannot create the directory " + fs::path(png).parent_path().string() + ": " + ec.message());
      }
      const std::string tmp = png + ".tmp." + std::to_string(::getpid()) + ".png";
      plot(timing::errorTimePlotScript(report.cases, report.machine, tmp), tmp, png);
      written.push_back(png);
      const std::string sizes_png = perCase(a.plot, "", 1, "-sizes");
      const std::string sizes_tmp = sizes_png + ".tmp." + std::to_string(::getpid()) + ".png";
      const std::string script = timing::sizePlotScript(report.cases, report.machine, sizes_tmp);
      if (!script.empty()) {
        plot(script, sizes_tmp, sizes_png);
        written.push_back(sizes_png);
      }
    }
  }
  if (!a.quiet) {
    std::cout << timing::formatTimingText(report);
    if (!a.csv.empty()) std::cout << "csv: " << a.csv << "\n";
    if (!a.json.empty()) std::cout << "json: " << a.json << "\n";
    for (const std::string& p : written) std::cout << "plot: " << p << "\n";
  }
  if (!no_plot_reason.empty()) {
    std::cout.flush();
    std::cerr << "glparity: no plot written: " << no_plot_reason
              << " (the table" << (a.csv.empty() ? "" : ", CSV") << (a.json.empty() ? "" : ", JSON")
              << " are written; install gnuplot for the plot)\n";
  }
  return kExitPass;
}

GLP_REGISTER_COMMAND("timing", 40, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<TimingArgs>();
  CLI::App* sub = app.add_subcommand(
      "timing", "Every evaluator and variant on a scene: error against the double reference and run time "
                "(median per frame, setup apart), as a table, CSV, JSON and an error/time plot. Quick by default "
                "(the scene at its own size); --full adds the image-size and mesh-mode sweeps");
  sub->add_option("scenes", a->scenes, "Scene files (default: scenes/default.json)");
  sub->add_option("--csv", a->csv, "Write one CSV row per case x variant x term");
  sub->add_option("--json", a->json, "Write the machine-readable report");
  sub->add_option("--plot", a->plot,
                  "PNG of error against per-frame time (gnuplot; one panel per case, all in FILE; with --full "
                  "the image-size sweep goes to FILE's stem + -sizes.png)")
      ->capture_default_str();
  sub->add_flag("--no-plot", a->no_plot, "Write no plot");
  sub->add_option("--repeats", a->o.repeats, "Timed frames per variant (the median is reported)")->capture_default_str();
  sub->add_option("--warmup", a->o.warmup, "Frames discarded before the timed ones")->capture_default_str();
  sub->add_option("--threads", a->o.threads, "Reference evaluator threads (0 = every core)")->capture_default_str();
  sub->add_option("--backends", a->o.backends,
                  "Variants to measure: ids or globs, comma-separated (reference-float, reference-double, "
                  "reference-double-1thread, reference-long-double, and the GL ids of `glparity backends` plus "
                  "glsl-vertex-uber-llvmpipe, glsl-fragment-uber-llvmpipe); default all");
  sub->add_flag("--full", a->full,
                std::string("Also the image-size sweep (sizes ") + kFullSizes + ") and the mesh-mode sweep (levels " +
                    kFullLevels + "): about 2 minutes on a 2-core machine, where the default takes about 20 s");
  sub->add_option("--sizes", a->sizes,
                  std::string("Image-size sweep: square sizes, comma-separated, or none (default: none; --full: ") +
                      kFullSizes + ")");
  sub->add_option("--size-backends", a->o.size_backends, "Variants in the image-size sweep (default: all measured)");
  sub->add_option("--levels", a->levels,
                  std::string("Mesh-mode sweep: sphere tessellation levels, or none (default: none; --full: ") +
                      kFullLevels + ")");
  sub->add_option("--mesh-backends", a->o.mesh_backends, "Evaluators in the mesh-mode sweep")->capture_default_str();
  sub->add_option("--sweep-case", a->o.sweep_case,
                  "The case the sweeps run on (default: the first case every evaluator can express)");
  sub->add_flag("--no-shader-cache", a->cold,
                "Disable Mesa's on-disk shader cache (MESA_SHADER_CACHE_DISABLE) so that every compile is cold");
  sub->add_flag("-q,--quiet", a->quiet, "Print nothing but errors");
  return [a] { return timingCommand(*a); };
});

}  // namespace
}  // namespace glp::cli
