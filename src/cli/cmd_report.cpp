// glparity report RESULTS.json --html DIR: a self-contained static HTML page of a run
//.
#include <iostream>

#include "cli/cli.hpp"
#include "core/errors.hpp"
#include "report/html.hpp"

namespace glp::cli {
namespace {

struct ReportArgs {
  std::string results;
  std::string html_dir;
  std::string stability;
  std::string timing;
};

GLP_REGISTER_COMMAND("report", 44, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand(
      "report", "Write a static HTML page (no network) of a `glparity run --json` (or `stability --json`, `timing --json`) result, with its images");
  sub->add_option("results", a->results, "The JSON written by `glparity run --json FILE` (or by `stability --json` / `timing --json`)")->required();
  sub->add_option("--html", a->html_dir, "Directory for index.html and the copied images")->required();
  sub->add_option("--stability", a->stability, "Also show the stability table of this `glparity stability --json` file");
  sub->add_option("--timing", a->timing, "Also show the error-against-run-time plot of this `glparity timing --json` file");
  return [a] {
    auto read = [](const std::string& p) { return doing("reading " + quotedPath(p), [&] { return html::readResultsJson(p); }); };
    const nlohmann::json j = read(a->results);
    nlohmann::json st, tm;
    html::ReportExtras extras;
    if (!a->stability.empty()) {
      st = read(a->stability);
      extras.stability = &st;
      extras.stability_path = a->stability;
    }
    if (!a->timing.empty()) {
      tm = read(a->timing);
      extras.timing = &tm;
      extras.timing_path = a->timing;
    }
    checkOutputDir(a->html_dir, "--html");
    const html::HtmlReport r = doing("writing the HTML report into " + quotedPath(a->html_dir),
                                      [&] { return html::writeHtmlReport(j, a->results, a->html_dir, extras); });
    std::cout << "report: " << r.index_path << " (" << r.images_copied << " images copied";
    if (r.timing_plot) std::cout << ", error-against-run-time plot";
    if (r.stability_table) std::cout << ", stability table";
    for (const auto& k : r.extra_tables) std::cout << ", table \"" << k << "\"";
    std::cout << ")\n";
    for (const auto& m : r.missing_images)
      std::cerr << "glparity: warning: images not found: " << m << " (run from the directory `glparity run` ran in)\n";
    return kExitPass;
  };
});

}  // namespace
}  // namespace glp::cli
