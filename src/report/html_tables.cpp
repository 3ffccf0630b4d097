#include "report/html_tables.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/outcome.hpp"

#include "core/format.hpp"

namespace glp::html {

using nlohmann::json;
using fmt::num;

std::string str(const json& j, const char* key, const std::string& dflt) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return dflt;
  if (j[key].is_string()) return j[key].get<std::string>();
  return j[key].dump();
}

double number(const json& j, const char* key, double dflt) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return dflt;
  return j[key].get<double>();
}

std::string cellNumber(const json& j, const char* key, int digits) {
  const double v = number(j, key);
  return std::isnan(v) ? "–" : num(v, digits);
}

std::string statusSpan(const std::string& s) {
  const std::optional<Outcome> o = parseOutcome(s);
  const std::string cls = o == Outcome::Pass ? "pass" : o == Outcome::Fail ? "fail" : o == Outcome::NotApplicable ? "na" : "skip";
  return "<span class=\"st " + cls + "\">" + htmlEscape(s) + "</span>";
}

std::string verdictSpan(const std::string& v, const std::string& title) {
  const std::string cls = v == "ok" ? "pass" : (v == "ill-conditioned" || v == "undefined") ? "na"
                          : (v == "skip" || v == "n/a") ? "skip" : "fail";
  return "<span class=\"st " + cls + "\"" + (title.empty() ? "" : " title=\"" + htmlEscape(title) + "\"") + ">" +
         htmlEscape(v) + "</span>";
}

bool isStability(const json& j) {
  return j.is_object() && j.value("kind", json()).is_string() && j["kind"] == "stability" && j.contains("cases") &&
         j["cases"].is_array();
}

std::string objectTable(const json& arr) {
  std::vector<std::string> cols;
  for (const json& row : arr)
    if (row.is_object())
      for (auto it = row.begin(); it != row.end(); ++it)
        if (std::find(cols.begin(), cols.end(), it.key()) == cols.end()) cols.push_back(it.key());
  std::ostringstream o;
  o << "<table class=\"data\"><tr>";
  for (const auto& c : cols) o << "<th>" << htmlEscape(c) << "</th>";
  o << "</tr>\n";
  for (const json& row : arr) {
    o << "<tr>";
    for (const auto& c : cols) {
      std::string v = "–";
      if (row.is_object() && row.contains(c)) {
        const json& x = row[c];
        v = x.is_string() ? x.get<std::string>() : x.is_number_float() ? num(x.get<double>(), 4) : x.dump();
      }
      o << "<td>" << (c == "status" ? statusSpan(v) : htmlEscape(v)) << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

std::string extraSection(const std::string& key, const json& v) {
  std::ostringstream o;
  std::string title = key;
  std::replace(title.begin(), title.end(), '_', ' ');
  if (!title.empty()) title[0] = char(std::toupper(static_cast<unsigned char>(title[0])));
  o << "<h2 id=\"" << htmlEscape(key) << "\">" << htmlEscape(title) << "</h2>\n";
  if (key.find("stabil") != std::string::npos)
    o << "<p class=\"explain\">A stable evaluator gives the same values every time it runs the same scene. "
         "This table shows how much its results changed between repeated runs.</p>\n";
  if (v.is_array() && std::all_of(v.begin(), v.end(), [](const json& r) { return r.is_object(); })) {
    o << objectTable(v);
  } else if (v.is_object()) {
    bool nested = false;
    for (auto it = v.begin(); it != v.end(); ++it)
      if (it.value().is_array() && !it.value().empty() && it.value()[0].is_object()) {
        o << "<h3>" << htmlEscape(it.key()) << "</h3>\n" << objectTable(it.value());
        nested = true;
      }
    if (!nested) {
      o << "<table class=\"data\">";
      for (auto it = v.begin(); it != v.end(); ++it)
        o << "<tr><th>" << htmlEscape(it.key()) << "</th><td>" << htmlEscape(it.value().is_string() ? it.value().get<std::string>() : it.value().dump()) << "</td></tr>";
      o << "</table>\n";
    }
  } else {
    o << "<pre>" << htmlEscape(v.dump(2)) << "</pre>\n";
  }
  return o.str();
}


std::string htmlEscape(const std::string& s) {
  std::string r;
  r.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r;
}

std::string stabilityHtml(const json& st) {
  std::ostringstream o;
  o << "<h2 id=\"stability\">Stability</h2>\n<p class=\"explain\">These cases are stiff or extreme on purpose: a "
       "huge exponent, a light almost at the horizon, a vertex far from the origin. For each case the reference is "
       "first checked against itself (double against long double). Every input is then moved by one float ULP: how "
       "much the result moves is the <b>condition number</b> κ, and from it follows the error a correct float "
       "implementation may make (the bound). <b>ok</b>: within what a well-conditioned input allows. "
       "<b>ill-conditioned</b>: larger, but within the bound the inputs' own rounding explains. <b>unstable</b>: "
       "beyond the bound. <b>non-finite</b>: NaN or infinity where the answer is finite. <b>deviation</b>: a rule of "
       "the specification is broken. <b>undefined</b>: GL leaves the result open, so it is shown, not judged.</p>\n";
  std::vector<std::string> ids;
  for (const json& c : st["cases"])
    if (c.contains("evaluators") && c["evaluators"].is_array())
      for (const json& e : c["evaluators"])
        if (std::find(ids.begin(), ids.end(), str(e, "id")) == ids.end()) ids.push_back(str(e, "id"));
  o << "<table class=\"data\"><tr><th>case</th><th>group</th><th>κ max</th><th>reference: double vs long double</th>";
  for (const auto& id : ids) o << "<th>" << htmlEscape(id) << "</th>";
  o << "</tr>\n";
  for (const json& c : st["cases"]) {
    const json rf = c.value("reference", json::object()), cd = c.value("conditioning", json::object());
    o << "<tr><td title=\"" << htmlEscape(str(c, "description")) << "\">" << htmlEscape(str(c, "name")) << "</td><td>"
      << htmlEscape(str(c, "group")) << "</td><td class=\"num\">" << cellNumber(cd, "kappa_max") << "</td><td class=\"num\">"
      << cellNumber(rf, "max_rel_diff_double_vs_long_double") << "</td>";
    for (const auto& id : ids) {
      std::string cell = "–";
      if (c.contains("evaluators"))
        for (const json& e : c["evaluators"])
          if (str(e, "id") == id)
            cell = verdictSpan(str(e, "verdict"), str(e, "reason").empty()
                                                      ? "max |error| " + cellNumber(e, "max_abs_error") + ", error/bound " +
                                                            cellNumber(e, "max_error_over_bound")
                                                      : str(e, "reason"));
      o << "<td>" << cell << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</table>\n";
  if (st.contains("robust") && st["robust"].is_array() && !st["robust"].empty()) {
    o << "<h3>Robust GLSL variants against the plain ones</h3>\n";
    json rows = json::array();
    for (const json& r : st["robust"]) {
      json x;
      for (const char* k : {"plain", "robust", "repaired", "regressed", "bad_in_both", "plain_frame_ms", "robust_frame_ms", "cost_note"})
        if (r.contains(k)) x[k] = r[k].is_array() ? json(std::to_string(r[k].size()) + ": " + [&] {
          std::string s;
          for (const json& v : r[k]) s += (s.empty() ? "" : ", ") + (v.is_string() ? v.get<std::string>() : v.dump());
          return s;
        }()) : r[k];
      rows.push_back(x);
    }
    o << objectTable(rows);
  }
  return o.str();
}

}  // namespace glp::html
