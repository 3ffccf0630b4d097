// `glparity report RESULTS.json --html DIR`: a self-contained static HTML page of a
// run (no network, no scripts): the per-term table, the renders and error heat maps
// (the run's PNGs, copied beside the page), the error-against-run-time plot (inline
// SVG) and any further tables the JSON carries (e.g. "stability"), with short
// explanations for students.
#pragma once
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace glp::teach {

struct HtmlReport {
  std::string index_path;                   // DIR/index.html
  size_t images_copied = 0;                 // PNGs copied to DIR/images/
  std::vector<std::string> missing_images;  // image directories named by the JSON but not found
  bool timing_plot = false;                 // the error-against-run-time plot was drawn
  bool stability_table = false;             // a `glparity stability` section was written
  std::vector<std::string> extra_tables;    // top-level keys shown as extra tables ("stability", ...)
};

/// Writes DIR/index.html (and DIR/images/...) for `results`, read from `results_path`:
/// the JSON of `glparity run --json` (report.hpp's toJson) or of `glparity stability
/// --json` ("command": "stability"). `stability`, when given (`--stability FILE`), adds
/// the stability section to a run's page. A case's "images_dir" is looked up as given,
/// then relative to the JSON file's directory. Throws InputError naming the file and
/// the JSON place when a JSON is neither, or DIR cannot be written.
HtmlReport writeHtmlReport(const nlohmann::json& results, const std::string& results_path,
                           const std::string& out_dir, const nlohmann::json* stability = nullptr,
                           const std::string& stability_path = "");

/// The stability section (verdict matrix, per-case conditioning, robust pairs) of a
/// `glparity stability --json` document, as HTML.
std::string stabilityHtml(const nlohmann::json& stability);

/// Reads and parses RESULTS.json. Throws InputError (with line and column on a syntax error).
nlohmann::json readResultsJson(const std::string& path);

/// The inline SVG of worst error / tolerance (log) against evaluator run time (log),
/// one point per case × evaluator that was compared; "" when no point has a time.
std::string errorTimeSvg(const nlohmann::json& results);

/// `s` with & < > " escaped for HTML.
std::string htmlEscape(const std::string& s);

}  // namespace glp::teach
