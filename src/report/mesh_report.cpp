// The text and JSON of mesh mode (mesh_report.hpp).
#include "report/mesh_report.hpp"

#include <cmath>
#include <sstream>

#include "core/format.hpp"
#include "report/json_number.hpp"

namespace glp {

using nlohmann::json;

std::string formatMeshText(const std::vector<MeshCaseResult>& cases) {
  std::ostringstream o;
  o << meshToleranceModelSummary() << "\n";
  for (const MeshCaseResult& c : cases) {
    o << "\nmesh mode: " << c.scene_name << "  " << c.width << "x" << c.height << ", " << c.pixels
      << " covered pixels (" << c.near_edge << " near an edge), " << c.vertices << " vertices, " << c.triangles
      << " triangles, reference " << fmt::formatted(c.reference_ms, "%.0f") << " ms\n";
    o << "  interpolation error of a correct per-vertex implementation (Gouraud vs per-pixel reference):\n";
    char line[512];
    for (const auto& e : c.interpolation) {
      std::snprintf(line, sizeof line, "    %-22s max %-10s rms %-10s worst at (%d, %d)\n", e.term.label().c_str(),
                    fmt::formatted(e.max_abs).c_str(), fmt::formatted(e.rms).c_str(), e.worst_x, e.worst_y);
      o << line;
    }
    for (const MeshComparison& m : c.evaluators) {
      o << "  " << m.backend << ": " << outcomeName(m.status);
      if (m.status == Outcome::Skip || m.status == Outcome::NotApplicable ||
          (m.status == Outcome::Fail && m.terms.empty())) {
        o << " (" << m.reason << ")\n";
        continue;
      }
      o << ", judged against the " << (m.per_fragment ? "per-pixel" : "Gouraud") << " reference\n";
      o << "    coverage " << outcomeName(m.coverage_status) << ": reference " << m.ref_covered << ", GL "
        << m.gl_covered << ", both " << m.both << ", GL only " << m.only_gl << ", reference only " << m.only_ref
        << " (" << fmt::formatted(100 * m.mismatch_fraction) << "%), away from edges " << m.unexplained << "\n";
      std::snprintf(line, sizeof line, "    %-22s %-6s %8s %6s %6s %-10s %-10s %-10s %-8s | %-10s %-10s\n", "term",
                    "status", "judged", "edge", "step", "max_err", "rms", "tol_max", "err/tol",
                    m.per_fragment ? "vs_gouraud" : "vs_pixel", "rms");
      o << line;
      for (const MeshTermComparison& t : m.terms) {
        std::snprintf(line, sizeof line, "    %-22s %-6s %8zu %6zu %6zu %-10s %-10s %-10s %-8s | %-10s %-10s\n",
                      t.term.label().c_str(), outcomeName(t.status).c_str(), t.judged, t.ambiguous_edge,
                      t.ambiguous_lighting, fmt::formatted(t.judged_error.max_abs).c_str(), fmt::formatted(t.judged_error.rms).c_str(),
                      fmt::formatted(t.tolerance_max).c_str(), fmt::formatted(t.judged_error.max_ratio, "%.2f").c_str(),
                      fmt::formatted(t.other_error.max_abs).c_str(), fmt::formatted(t.other_error.rms).c_str());
        o << line;
        if (t.status == Outcome::Fail && !t.reason.empty()) o << "      " << t.reason << "\n";
      }
      if (!m.reason.empty()) o << "    " << m.reason << "\n";
    }
  }
  return o.str();
}

namespace {

json statsJson(const MeshErrorStats& s, bool judged) {
  json j;
  putNumber(j, "max_abs", s.max_abs);
  putNumber(j, "rms", s.rms);
  j["counted"] = s.counted;
  j["nan_count"] = s.nan_count;
  j["inf_count"] = s.inf_count;
  if (judged) {
    j["over"] = s.over;
    putNumber(j, "max_ratio", s.max_ratio);
  }
  if (s.worst_valid) {
    json w;
    w["x"] = s.worst_x;
    w["y"] = s.worst_y;
    w["channel"] = std::string(1, "RGBA"[s.worst_channel]);
    putNumber(w, "value", s.worst_value);
    putNumber(w, "reference", s.worst_reference);
    if (judged) putNumber(w, "tolerance", s.worst_tolerance);
    j["worst"] = w;
  } else {
    j["worst"] = nullptr;
  }
  return j;
}

json termJson(const TermId& t) {
  json j;
  j["term"] = t.kindName();
  j["label"] = t.label();
  j["light"] = t.light >= 0 ? json(t.light) : json(nullptr);
  return j;
}

}  // namespace

nlohmann::json meshToJson(const std::vector<MeshCaseResult>& cases) {
  json root;
  root["mode"] = "mesh";
  root["status"] = meshOverallStatusName(cases);
  root["tolerance_model"] = meshToleranceModelSummary();
  root["cases"] = json::array();
  for (const MeshCaseResult& c : cases) {
    json jc;
    jc["scene"] = c.scene_name;
    jc["scene_path"] = c.scene_path;
    jc["width"] = c.width;
    jc["height"] = c.height;
    jc["pixels"] = c.pixels;
    jc["vertices"] = c.vertices;
    jc["triangles"] = c.triangles;
    jc["near_edge"] = c.near_edge;
    putNumber(jc, "reference_ms", c.reference_ms);
    jc["interpolation"] = json::array();
    for (const auto& e : c.interpolation) {
      json je = termJson(e.term);
      putNumber(je, "max_abs", e.max_abs);
      putNumber(je, "rms", e.rms);
      je["counted"] = e.counted;
      je["worst"] = e.worst_x >= 0 ? json{{"x", e.worst_x}, {"y", e.worst_y}} : json(nullptr);
      jc["interpolation"].push_back(je);
    }
    jc["evaluators"] = json::array();
    for (const MeshComparison& m : c.evaluators) {
      json je;
      je["backend"] = m.backend;
      je["description"] = m.description;
      je["renderer"] = m.renderer;
      je["version"] = m.version;
      je["status"] = outcomeName(m.status);
      je["reason"] = m.reason;
      je["per_fragment"] = m.per_fragment;
      je["judged_against"] = m.judged_against;
      putNumber(je, "setup_ms", m.setup_ms);
      putNumber(je, "render_ms", m.render_ms);
      putNumber(je, "readback_ms", m.readback_ms);
      json cov;
      cov["status"] = outcomeName(m.coverage_status);
      cov["reference"] = m.ref_covered;
      cov["gl"] = m.gl_covered;
      cov["both"] = m.both;
      cov["only_gl"] = m.only_gl;
      cov["only_reference"] = m.only_ref;
      cov["away_from_edges"] = m.unexplained;
      putNumber(cov, "mismatch_fraction", m.mismatch_fraction);
      je["coverage"] = cov;
      je["terms"] = json::array();
      for (const MeshTermComparison& t : m.terms) {
        json jt = termJson(t.term);
        jt["status"] = outcomeName(t.status);
        jt["reason"] = t.reason;
        jt["channels"] = t.channel_count;
        jt["judged"] = t.judged;
        jt["ambiguous_edge"] = t.ambiguous_edge;
        jt["ambiguous_lighting"] = t.ambiguous_lighting;
        jt["judged_error"] = statsJson(t.judged_error, true);
        jt["other_error"] = statsJson(t.other_error, false);
        putNumber(jt, "tolerance_lighting", t.tolerance_lighting);
        putNumber(jt, "tolerance_shift_max", t.tolerance_shift_max);
        putNumber(jt, "tolerance_max", t.tolerance_max);
        je["terms"].push_back(jt);
      }
      jc["evaluators"].push_back(je);
    }
    root["cases"].push_back(jc);
  }
  return root;
}

}  // namespace glp
