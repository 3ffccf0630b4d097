#include "tools/teach/teach_figure.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "judge/check.hpp"
#include "core/errors.hpp"
#include "reference/evaluate_samples.hpp"
#include "report/images.hpp"
#include "tools/teach/teach_canvas.hpp"
#include "tools/teach/teach_common.hpp"
#include "judge/tolerance.hpp"

namespace glp::teach {

namespace fs = std::filesystem;

namespace {

constexpr Rgb kWhite{1, 1, 1}, kBlack{0, 0, 0}, kPanelOff{0.85f, 0.85f, 0.85f}, kNoSample = kHeatNoSample;
constexpr int kMargin = 24, kGap = 14, kLabelH = 22, kHeaderH = 30, kRowGap = 18;
constexpr int kLabelFont = 14, kHeaderFont = 17;

/// One evaluator's result in one column.
struct Cell {
  Cell() = default;
  Cell(std::string s, std::string r) : status(std::move(s)), reason(std::move(r)) {}
  std::string status, reason;
  bool rendered = false;
  std::vector<float> sum, heat;  // upright RGB images
  double worst_e = 0;            // max e over samples (counted ones)
  size_t nan = 0;
};

struct Column {
  std::string title;  // "Phong 23"
  Scene scene;
  SampleSet samples;
  ref::SampleEvaluation<double> ev;
  bool fitted = false;
  std::string fitted_to;  // the Phong column's title
  std::string not_gl;  // why no GL evaluator can draw it ("" = they can)
  std::map<std::string, Cell> cells;
};

std::string exponentText(double s) { return num(s, s < 10 ? 3 : 4); }

std::string columnTitle(const Scene& s) {
  return std::string(s.state.specular_model == SpecularModel::Phong ? "Phong " : "Blinn ") +
         exponentText(s.state.front.shininess);
}

/// Σ over the terms of `kind` (RGB; alpha 1 where a sample is).
std::vector<double> sumOfKinds(const ref::SampleEvaluation<double>& ev, const std::vector<TermKind>& kinds) {
  const size_t n = ev.values.empty() ? 0 : ev.values[0].size() / 4;
  std::vector<double> out(4 * n, 0.0);
  for (size_t i = 0; i < n; ++i) out[4 * i + 3] = 1;
  for (size_t t = 0; t < ev.terms.size(); ++t) {
    if (std::find(kinds.begin(), kinds.end(), ev.terms[t].kind) == kinds.end()) continue;
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) out[4 * i + size_t(c)] += ev.values[t][4 * i + size_t(c)];
  }
  return out;
}

std::vector<double> termValues(const ref::SampleEvaluation<double>& ev, TermKind kind) {
  if (kind == TermKind::Sum) return ev.values.back();
  return sumOfKinds(ev, {kind});
}

/// The evaluator's Sum image and the worst-term error heat map (report/heat_map.hpp:
/// e = max over terms and RGB of |err| / tolerance on the log scale; its colours for
/// excluded samples and NaN).
Cell renderedCell(const Column& col, const CaseTolerance& tol, const RenderOutput& out) {
  Cell c;
  c.rendered = true;
  const SampleSet& s = col.samples;
  const size_t n = s.size();
  std::vector<double> sum(4 * n, 0.0), heat(4 * n, 0.0);
  const std::vector<float>& sp = out.passes.back();
  for (size_t i = 0; i < 4 * n; ++i) sum[i] = sp[i];
  std::vector<double> es(n, 0.0);  // e per sample; NaN: a NaN/Inf; -1: excluded only
  for (size_t i = 0; i < n; ++i) {
    double e = 0;
    bool nan = false, excluded = false;
    for (size_t t = 0; t < col.ev.terms.size(); ++t) {
      if (tol.ambiguous[t][i]) {
        excluded = true;
        continue;
      }
      for (int ch = 0; ch < 3; ++ch) {
        const double r = col.ev.values[t][4 * i + size_t(ch)], v = out.passes[t][4 * i + size_t(ch)];
        if (!std::isfinite(r)) {
          excluded = true;
          continue;
        }
        if (!std::isfinite(v)) {
          nan = true;
          continue;
        }
        const double d = std::abs(v - r), tc = tol.terms[t].abs[size_t(ch)];
        e = std::max(e, d == 0 ? 0.0 : tc > 0 ? d / tc : INFINITY);
      }
    }
    es[i] = nan ? std::numeric_limits<double>::quiet_NaN() : (e == 0 && excluded) ? -1.0 : e;
    if (nan) ++c.nan;
    c.worst_e = std::max(c.worst_e, e);
  }
  const std::vector<HeatRgb> colours = heatColors(es);
  for (size_t i = 0; i < n; ++i) {
    const HeatRgb colr = es[i] == -1.0 ? kHeatExcluded : colours[i];
    for (int ch = 0; ch < 3; ++ch) heat[4 * i + size_t(ch)] = colr[size_t(ch)];
  }
  c.sum = samplesImage(s, sum, kBlack);
  c.heat = samplesImage(s, heat, kNoSample);
  return c;
}

void evaluateColumn(Column& col, const std::vector<Backend*>& gl) {
  if (!col.not_gl.empty()) {
    for (Backend* b : gl) col.cells[b->id()] = Cell{"n/a", col.not_gl};
    return;
  }
  CheckData data;
  const CaseResult cr = checkScene(col.scene, gl, CheckOptions{}, &data);
  const CaseTolerance tol = deriveTolerances(col.scene, data.samples, data.reference);
  for (const BackendStatus& bs : cr.backends) {
    Cell cell{outcomeName(bs.status), bs.reason};
    for (const auto& [id, out] : data.outputs)
      if (id == bs.id && out.passes.size() == col.ev.terms.size()) {
        cell = renderedCell(col, tol, out);
        cell.status = outcomeName(bs.status);
        cell.reason = bs.reason;
      }
    if (bs.status == Outcome::Skip) cell.status = "unavailable";
    col.cells[bs.id] = std::move(cell);
  }
}

std::string colorText255(const dvec4& c) {
  auto k = [](double v) { return std::to_string(int(std::lround(v * 255))); };
  return "(" + k(c.x) + "," + k(c.y) + "," + k(c.z) + ")";
}

/// "directional towards (-1, 1, 1)" or "at (x, y, z)", as glLight(GL_POSITION) was given it.
std::string positionText(const dvec4& p) {
  auto v3 = [](double a, double b, double c) { return "(" + num(a) + ", " + num(b) + ", " + num(c) + ")"; };
  if (p.w == 0) return "directional from " + v3(p.x, p.y, p.z);
  return "positional at " + v3(p.x / p.w, p.y / p.w, p.z / p.w);
}

}  // namespace

std::string figureTitle(const Scene& scene) {
  const std::string stem = fs::path(scene.source_path).stem().string();
  const std::string what = "the summands above, the sums below; then each GL evaluator's sum and its error";
  // The default scene is the seed article's Figure 2; any other scene is only itself.
  if (stem == "default") return "The seed article's Figure 2, recomputed (" + stem + ".json): " + what;
  return "The scene " + stem + ": " + what;
}

std::string figureSubtitle(const Scene& s0, size_t samples) {
  // The file's name, never its folder: the figure must not show the machine it was drawn on.
  std::string sub = "scene " + fs::path(s0.source_path).filename().string() + ", " +
                    std::to_string(samples) +
                    " samples; GL 2.1 §2.14.1 evaluated in double precision (the reference).";
  for (int i = 0; i < kMaxLights; ++i)
    if (s0.state.lights[size_t(i)].enabled) {
      const Light& L = s0.state.lights[size_t(i)];
      sub += " Light " + std::to_string(i) + ": " + positionText(L.position) + ", ambient " + colorText255(L.ambient) +
             ", diffuse " + colorText255(L.diffuse) + ", specular " + colorText255(L.specular) + ".";
    }
  sub += " Material: ambient " + colorText255(s0.state.front.ambient) + ", diffuse " +
         colorText255(s0.state.front.diffuse) + ", specular " + colorText255(s0.state.front.specular) + " (of 255).";
  return sub;
}

FigureResult writeFigure(const std::vector<Scene>& variants, const std::vector<Backend*>& backends,
                         const std::string& out_dir) {
  if (variants.empty()) throw InputError("figure", "", "the scene file has no scene");
  FigureResult result;
  result.png_path = (std::filesystem::path(out_dir) / "figure2.png").string();
  labelFont();  // refuse early when labels cannot be drawn

  std::vector<Column> cols;
  auto makeColumn = [](const Scene& s) {
    Column c;
    c.title = columnTitle(s);
    c.scene = s;
    c.samples = sceneSamples(s);
    c.ev = ref::evaluateSamples<double>(s.state, s.eyeFromObject, c.samples);
    return c;
  };
  for (const Scene& s : variants) cols.push_back(makeColumn(s));

  // The Blinn exponent fitted to the first Phong variant, beside the article's Blinn 6.94.
  for (const Column& c : cols) {
    if (c.scene.state.specular_model != SpecularModel::Phong) continue;
    result.fit = fitBlinnToPhong(c.scene, c.samples, c.scene.state.front.shininess);
    Scene fs = c.scene;
    fs.state.specular_model = SpecularModel::Blinn;
    fs.state.front.shininess = fs.state.back.shininess = double(float(result.fit->fit.exponent));
    const size_t slash = fs.name.rfind('/');
    fs.name = (slash == std::string::npos ? fs.name : fs.name.substr(0, slash)) + "/blinn-" +
              exponentText(fs.state.front.shininess) + "-fitted";
    Column fc = makeColumn(fs);
    fc.fitted = true;
    fc.fitted_to = c.title;
    fc.title += " (fitted)";
    if (fs.state.front.shininess > kGlMaxShininess)
      fc.not_gl = "shininess " + exponentText(fs.state.front.shininess) + " is outside GL's [0,128]";
    size_t at = cols.size();
    for (size_t k = 0; k < cols.size(); ++k)
      if (cols[k].scene.state.specular_model == SpecularModel::Blinn &&
          float(cols[k].scene.state.front.shininess) == float(kArticleBlinn))
        at = k + 1;
    cols.insert(cols.begin() + std::ptrdiff_t(at), std::move(fc));
    break;
  }
  for (const Column& c : cols) result.columns.push_back(c.title);

  std::vector<Backend*> gl;
  for (Backend* b : backends)
    if (b->kind() != EvaluatorKind::Reference) gl.push_back(b);
  for (Backend* b : gl) result.evaluators.push_back(b->id());
  for (Column& c : cols) evaluateColumn(c, gl);

  // ---- layout ----
  int W = 0, H = 0;
  for (const Column& c : cols) {
    W = std::max(W, c.samples.width);
    H = std::max(H, c.samples.height);
  }
  const int ncol = int(cols.size());
  const int top_cols = 2 + ncol, eval_cols = gl.empty() ? 0 : 2 * ncol;
  const int pitch_x = W + kGap, pitch_y = kLabelH + H + kRowGap;
  const int width = 2 * kMargin + std::max(top_cols, eval_cols) * pitch_x - kGap;
  const int title_h = 96;
  const int height = kMargin + title_h + 2 * (kHeaderH + pitch_y) + int(gl.size()) * (kHeaderH + pitch_y) + kMargin;
  Canvas cv(std::max(width, 900), height, kWhite);

  const Scene& s0 = variants.front();
  int y = kMargin;
  cv.text(kMargin, y, figureTitle(s0), 22);
  y += 32;
  const std::string sub = figureSubtitle(s0, cols.front().samples.size());
  cv.textWrapped(kMargin, y, cv.width() - 2 * kMargin, sub, 14);
  y += 38;
  if (result.fit) {
    const PhongFitReport& f = *result.fit;
    cv.text(kMargin, y,
            "fit-blinn (least squares over the samples): Phong " + exponentText(f.phong_exponent) + " ≈ Blinn " +
                exponentText(f.fit.exponent) + " (RMS residual " + num(f.fit.rms, 3) + "); the article's Blinn " +
                num(kArticleBlinn) + ": RMS " + num(f.article.rms, 3) + "; Blinn " + exponentText(f.phong_exponent) +
                ": RMS " + num(f.same_exponent.rms, 3) + ". Blinn needs a " +
                (f.fit.exponent > f.phong_exponent ? "higher" : "lower") + " exponent than Phong.",
            15, {0.55f, 0.05f, 0.05f});
  }
  y = kMargin + title_h;

  // Row 1: summands.
  cv.text(kMargin, y, "summands (double reference)", kHeaderFont);
  y += kHeaderH;
  const Column& c0 = cols.front();
  const bool has_extra = std::any_of(c0.ev.terms.begin(), c0.ev.terms.end(), [](const TermId& t) {
    return t.kind == TermKind::Emission || t.kind == TermKind::SceneAmbient;
  });
  auto panel = [&](int col, int row_y, const std::string& label, const std::vector<float>& img, int w, int h) {
    const int x = kMargin + col * pitch_x;
    cv.textFitted(x, row_y, W, label, kLabelFont);
    cv.image(x, row_y + kLabelH, w, h, img);
  };
  auto offPanel = [&](int col, int row_y, const std::string& label, const std::string& why) {
    const int x = kMargin + col * pitch_x;
    cv.textFitted(x, row_y, W, label, kLabelFont);
    cv.fill(x, row_y + kLabelH, W, H, kPanelOff);
    cv.textWrapped(x + 10, row_y + kLabelH + 10, W - 20, why, 13, {0.2f, 0.2f, 0.2f});
  };
  panel(0, y, has_extra ? "ambient (+ emission, scene ambient)" : "ambient",
        samplesImage(c0.samples, sumOfKinds(c0.ev, {TermKind::Emission, TermKind::SceneAmbient, TermKind::Ambient}), kBlack),
        c0.samples.width, c0.samples.height);
  panel(1, y, "diffuse", samplesImage(c0.samples, termValues(c0.ev, TermKind::Diffuse), kBlack), c0.samples.width,
        c0.samples.height);
  for (int k = 0; k < ncol; ++k)
    panel(2 + k, y,
          "specular " + columnTitle(cols[size_t(k)].scene) +
              (cols[size_t(k)].fitted ? ", fitted to " + cols[size_t(k)].fitted_to
               : (cols[size_t(k)].scene.state.specular_model == SpecularModel::Blinn &&
                  float(cols[size_t(k)].scene.state.front.shininess) == float(kArticleBlinn))
                   ? " (article)"
                   : ""),
          samplesImage(cols[size_t(k)].samples, termValues(cols[size_t(k)].ev, TermKind::Specular), kBlack),
          cols[size_t(k)].samples.width, cols[size_t(k)].samples.height);
  y += pitch_y;

  // Row 2: sums, and the colour scale under ambient and diffuse.
  cv.text(kMargin, y, "sums, clamped to [0,1] as GL does (double reference)", kHeaderFont);
  y += kHeaderH;
  for (int k = 0; k < ncol; ++k)
    panel(2 + k, y, "sum, " + cols[size_t(k)].title,
          samplesImage(cols[size_t(k)].samples, termValues(cols[size_t(k)].ev, TermKind::Sum), kBlack),
          cols[size_t(k)].samples.width, cols[size_t(k)].samples.height);
  if (!gl.empty()) drawErrorScale(cv, kMargin, y + kLabelH, 2 * W + kGap);
  y += pitch_y;

  // One row per GL evaluator.
  for (Backend* b : gl) {
    std::string head = b->id() + ": " + b->description();
    cv.text(kMargin, y, head, kHeaderFont);
    y += kHeaderH;
    for (int k = 0; k < ncol; ++k) {
      const Column& col = cols[size_t(k)];
      const auto it = col.cells.find(b->id());
      const Cell cell = it == col.cells.end() ? Cell{"n/a", "not run"} : it->second;
      if (!cell.rendered) {
        offPanel(2 * k, y, col.title + ": " + cell.status, cell.reason);
        offPanel(2 * k + 1, y, "error: " + cell.status, cell.status == outcomeName(Outcome::NotApplicable) ? "not applicable" : cell.status);
        continue;
      }
      panel(2 * k, y, col.title + ": sum, " + cell.status, cell.sum, col.samples.width, col.samples.height);
      panel(2 * k + 1, y, "error, max " + num(cell.worst_e, 2) + " × tol" + (cell.nan ? ", NaN!" : ""), cell.heat,
            col.samples.width, col.samples.height);
    }
    y += pitch_y;
  }
  cv.writePng(result.png_path);
  return result;
}

}  // namespace glp::teach
