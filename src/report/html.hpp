// `glparity report RESULTS.json --html DIR`: a self-contained static HTML page of a
// run (no network, no scripts): the per-term table, the renders and error heat maps
// (the run's PNGs, copied beside the page), the error-against-run-time plot (inline
// SVG) and any further tables the JSON carries (e.g. "stability"), with short
// explanations for students.
#pragma once
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "report/html_tables.hpp"

namespace glp::html {

struct HtmlReport {
  std::string index_path;                   // DIR/index.html
  size_t images_copied = 0;                 // PNGs copied to DIR/images/
  std::vector<std::string> missing_images;  // image directories named by the JSON but not found
  bool timing_plot = false;                 // an error-against-run-time plot was drawn
  bool stability_table = false;             // a `glparity stability` section was written
  std::vector<std::string> extra_tables;    // top-level keys shown as extra tables ("stability", ...)
};

/// The documents of the other commands a run's page can add (each may be null).
struct ReportExtras {
  const nlohmann::json* stability = nullptr;  // `glparity stability --json`
  std::string stability_path;
  const nlohmann::json* timing = nullptr;     // `glparity timing --json`
  std::string timing_path;
};

/// Writes DIR/index.html (and DIR/images/...) for `results`, read from `results_path`:
/// the JSON of `glparity run --json` (report.hpp's toJson), of `glparity stability
/// --json` ("kind": "stability") or of `glparity timing --json` (a "machine" and
/// per-case "variants"). `extras` adds the stability table and the timing section
/// (error against run time) to a run's page; a run's own JSON may also carry them under
/// "stability" and "timing". A case's "images_dir" is looked up as given, then relative
/// to the JSON file's directory. Throws InputError naming the file and the JSON place
/// when a JSON is none of these, or DIR cannot be written.
HtmlReport writeHtmlReport(const nlohmann::json& results, const std::string& results_path,
                           const std::string& out_dir, const ReportExtras& extras = {});

/// Reads and parses RESULTS.json. Throws InputError (with line and column on a syntax error).
nlohmann::json readResultsJson(const std::string& path);

/// The inline SVG of a run's worst error / tolerance (log) against each evaluator's
/// one-shot run time (log, setup + render + readback), one point per case × evaluator
/// that was compared; "" when no point has a time. (`glparity timing` measures
/// per-frame medians; its section is timingHtml.)
std::string errorTimeSvg(const nlohmann::json& results);

}  // namespace glp::html
