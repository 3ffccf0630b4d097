#include "report/images.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <memory>
#include <system_error>
#include <tuple>

#include "report/heat_map.hpp"
#include "report/image_module.hpp"
#include "report/report.hpp"

namespace glp {

namespace {

namespace fs = std::filesystem;

/// Row of GL pixel row `py` in an upright image (GL row 0 is the bottom).
inline int imageRow(int py, int height) { return height - 1 - py; }

bool inImage(const SampleSet& s, size_t i) {
  return s.px[i] >= 0 && s.px[i] < s.width && s.py[i] >= 0 && s.py[i] < s.height;
}

/// Pixel index (upright) of sample i.
inline size_t pixelOf(const SampleSet& s, size_t i) {
  return static_cast<size_t>(imageRow(s.py[i], s.height)) * static_cast<size_t>(s.width) +
         static_cast<size_t>(s.px[i]);
}

/// [0,1]-clamped 8-bit value (NaN → 0).
uint8_t to8(double v) {
  if (!(v > 0)) return 0;  // also NaN
  if (v >= 1) return 255;
  return static_cast<uint8_t>(std::floor(v * 255 + 0.5));
}

fs::path makeDirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), "", "cannot create directory: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), "", "not a directory");
  return dir;
}

/// Writes an image to `path` through a temporary file in the same directory (same
/// extension, so the writer picks the same format) renamed into place. `write(tmp)`
/// returns "" or the reason it failed.
template <class Write>
void writeAtomically(const fs::path& path, Write write) {
  static std::atomic<unsigned> counter{0};
  const imageio::Module& module = imageio::imageModule();
  const fs::path tmp = path.parent_path() /
                       ("." + path.stem().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                        std::to_string(counter++) + path.extension().string());
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw InputError(path.string(), "", why);
  };
  if (const std::string why = write(module, tmp.string()); !why.empty()) fail("cannot write image: " + why);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot rename " + tmp.string() + " into place: " + ec.message());
}

void writePng8(const fs::path& path, int w, int h, const std::vector<uint8_t>& rgba,
               const std::string& description) {
  writeAtomically(path, [&](const imageio::Module& m, const std::string& tmp) {
    return m.writePng8(tmp, w, h, rgba.data(), description);
  });
}

void writeExr(const fs::path& path, int w, int h, const std::vector<std::string>& channels,
              int alpha_channel, const std::vector<float>& data, const std::string& description) {
  writeAtomically(path, [&](const imageio::Module& m, const std::string& tmp) {
    return m.writeExr(tmp, w, h, channels, alpha_channel, data.data(), description);
  });
}

/// The value images of one term: <label>.png (8-bit, clamped, alpha = coverage, for
/// viewing) and <label>.exr (R, G, B, A = the lit alpha, mask).
template <class V>
void writeValueImages(const fs::path& dir, const std::string& label, const SampleSet& s,
                      const V* values, bool exr_too, std::vector<std::string>& written) {
  const int w = s.width, h = s.height;
  const size_t npix = static_cast<size_t>(w) * static_cast<size_t>(h);
  std::vector<uint8_t> png(4 * npix, 0);
  std::vector<float> exr(exr_too ? 5 * npix : 0, 0.f);
  for (size_t i = 0; i < s.size(); ++i) {
    if (!inImage(s, i)) continue;
    const size_t p = pixelOf(s, i);
    if (exr_too) {
      for (int c = 0; c < 4; ++c) exr[5 * p + c] = static_cast<float>(values[4 * i + c]);
      exr[5 * p + 4] = 1.f;
    }
    for (int c = 0; c < 3; ++c) png[4 * p + c] = to8(static_cast<double>(values[4 * i + c]));
    png[4 * p + 3] = 255;
  }
  const fs::path png_path = dir / (label + ".png");
  const fs::path exr_path = dir / (label + ".exr");
  writePng8(png_path, w, h, png, "glparity " + label + " (clamped to [0,1], alpha = coverage)");
  written.push_back(png_path.string());
  if (!exr_too) return;
  writeExr(exr_path, w, h, {"R", "G", "B", "A", "mask"}, 3, exr,
           "glparity " + label + " (A = lit alpha, mask = 1 where a sample is)");
  written.push_back(exr_path.string());
}

/// What a heat-map pixel shows.
enum class HeatPixel : uint8_t { NoSample, Error, NonFinite, Excluded };

/// The heat map of one term (heat_map.hpp heatMapLayout): the map upscaled with nearest
/// neighbour on an opaque background, its colour bar below, as an 8-bit RGB PNG.
void writeHeatMap(const fs::path& path, int w, int h, const std::vector<HeatPixel>& kind,
                  const std::vector<double>& e, const std::vector<std::string>& caption,
                  const std::string& description) {
  const HeatMapLayout l = heatMapLayout(w, h);
  const std::vector<HeatRgb> colours = heatColors(e);
  const int sw = w * l.scale, sh = h * l.scale;
  std::vector<float> map(3 * static_cast<size_t>(sw) * static_cast<size_t>(sh));
  for (int y = 0; y < sh; ++y)
    for (int x = 0; x < sw; ++x) {
      const size_t p = static_cast<size_t>(y / l.scale) * static_cast<size_t>(w) + static_cast<size_t>(x / l.scale);
      const HeatRgb c = kind[p] == HeatPixel::NoSample    ? kHeatNoSample
                        : kind[p] == HeatPixel::NonFinite ? kHeatNonFinite
                        : kind[p] == HeatPixel::Excluded  ? kHeatExcluded
                                                          : colours[p];
      float* out = &map[3 * (static_cast<size_t>(y) * static_cast<size_t>(sw) + static_cast<size_t>(x))];
      for (int k = 0; k < 3; ++k) out[k] = c[static_cast<size_t>(k)];
    }
  const std::string font = labelFont();
  writeAtomically(path, [&](const imageio::Module& m, const std::string& tmp) {
    const std::unique_ptr<imageio::Surface> s = m.surface(l.width, l.height, kHeatBackground);
    s->paste(l.image_x, l.image_y, sw, sh, map.data());
    const int margin = l.image_y;
    drawHeatScale(*s, margin, l.bar_y, l.width - 2 * margin, font, caption);
    return s->write8(tmp, description);
  });
}

void checkDims(const SampleSet& s) {
  if (s.width <= 0 || s.height <= 0)
    throw std::invalid_argument("images: sample set has no image size");
}

}  // namespace

std::string sanitizeName(const std::string& name) {
  std::string r;
  r.reserve(name.size());
  for (char ch : name) {
    const bool keep = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
                      ch == '.' || ch == '_' || ch == '-';
    r += keep ? ch : '_';
  }
  // "", "." and ".." would name the parent directory itself, not a child of it.
  if (r.empty() || r == "." || r == "..") r = std::string(std::max<size_t>(r.size(), 1), '_');
  return r;
}

std::string caseImageDir(const std::string& dir, const Scene& scene) {
  return (fs::path(dir) / sanitizeName(scene.name)).string();
}

std::vector<std::string> writeReferenceImages(const std::string& dir, const Scene& scene,
                                              const SampleSet& samples,
                                              const ref::SampleEvaluation<double>& ev, const ImageSet& set) {
  checkDims(samples);
  if (ev.values.size() != ev.terms.size())
    throw std::invalid_argument("writeReferenceImages: evaluation has no values for every term");
  const fs::path out = makeDirs(fs::path(caseImageDir(dir, scene)) / "reference");
  std::vector<std::string> written;
  for (size_t t = 0; t < ev.terms.size(); ++t) {
    if (ev.values[t].size() != 4 * samples.size())
      throw std::invalid_argument("writeReferenceImages: evaluation does not match the samples");
    writeValueImages(out, sanitizeName(ev.terms[t].label()), samples, ev.values[t].data(), set.exr, written);
  }
  return written;
}

std::vector<std::string> writeEvaluatorImages(const std::string& dir, const Scene& scene,
                                              const SampleSet& samples,
                                              const ref::SampleEvaluation<double>& ev,
                                              const CaseTolerance& tol, const RenderOutput& out,
                                              const std::string& backend_id, const ImageSet& set) {
  checkDims(samples);
  if (tol.terms.size() != ev.terms.size() || tol.ambiguous.size() != ev.terms.size() ||
      ev.values.size() != ev.terms.size())
    throw std::invalid_argument("writeEvaluatorImages: tolerances do not match the evaluation");
  std::vector<std::string> written;
  // A different number of passes means the passes are not ev.terms: nothing matches.
  if (out.passes.size() != ev.terms.size()) return written;
  const fs::path dir_out = makeDirs(fs::path(caseImageDir(dir, scene)) / sanitizeName(backend_id));
  const size_t n = samples.size();
  const int w = samples.width, h = samples.height;
  const size_t npix = static_cast<size_t>(w) * static_cast<size_t>(h);
  const std::string scale = errorScaleDescription();
  for (size_t t = 0; t < ev.terms.size(); ++t) {
    const std::vector<float>& got = out.passes[t];
    const std::vector<double>& want = ev.values[t];
    if (got.size() != 4 * n || want.size() != 4 * n) continue;
    const std::string label = sanitizeName(ev.terms[t].label());
    writeValueImages(dir_out, label, samples, got.data(), set.exr, written);

    const ToleranceInfo& ti = tol.terms[t];
    const std::vector<uint8_t>& amb = tol.ambiguous[t];
    std::vector<HeatPixel> kind(npix, HeatPixel::NoSample);
    std::vector<double> heat_e(npix, 0.0);
    std::vector<float> err(set.exr ? 4 * npix : 0, 0.f);
    for (size_t i = 0; i < n; ++i) {
      if (!inImage(samples, i)) continue;
      const size_t p = pixelOf(samples, i);
      bool ref_finite = true, val_finite = true;
      double e = 0;
      for (int c = 0; c < 3; ++c) {
        const double r = want[4 * i + c], v = got[4 * i + c];
        const double d = std::abs(v - r);
        if (set.exr) err[4 * p + c] = static_cast<float>(d);
        ref_finite = ref_finite && std::isfinite(r);
        val_finite = val_finite && std::isfinite(v);
        if (!std::isfinite(d)) continue;
        const double tc = ti.abs[c];
        const double ec = d == 0 ? 0 : (tc > 0 ? d / tc : INFINITY);
        e = std::max(e, ec);
      }
      if (set.exr) err[4 * p + 3] = 1.f;
      if (!ref_finite) kind[p] = HeatPixel::Excluded;                    // unspecified: excluded
      else if (!val_finite) kind[p] = HeatPixel::NonFinite;              // NaN/Inf where the reference is finite
      else if (i < amb.size() && amb[i]) kind[p] = HeatPixel::Excluded;  // near a step: excluded
      else kind[p] = HeatPixel::Error;
      heat_e[p] = e;
    }
    const fs::path heat_path = dir_out / (label + ".error.png");
    const fs::path err_path = dir_out / (label + ".error.exr");
    writeHeatMap(heat_path, w, h, kind, heat_e,
                 {ev.terms[t].label() + ": error against the reference, largest of RGB", "evaluator " + backend_id},
                 scale);
    written.push_back(heat_path.string());
    if (!set.exr) continue;
    writeExr(err_path, w, h, {"R", "G", "B", "mask"}, -1, err,
             "glparity " + label + " |" + backend_id + " - reference| per RGB, mask = 1 where a sample is");
    written.push_back(err_path.string());
  }
  return written;
}

ImageWriter::ImageWriter(std::string dir, ImageSet set, unsigned threads)
    : dir_(std::move(dir)), set_(set), queue_(threads) {}

ImageWriter::~ImageWriter() = default;

std::string ImageWriter::reference(const Scene& scene, const SampleSet& samples,
                                   const ref::SampleEvaluation<double>& ev) {
  // Always here, in the caller's thread: the check asks for every case's reference before
  // any evaluator renders (checkScenes), so the image library is set up (its first write
  // reads its plugin catalogue) before any GL child is forked, and the few reference
  // images cost little.
  writeReferenceImages(dir_, scene, samples, ev, set_);
  return caseImageDir(dir_, scene);
}

void ImageWriter::evaluator(const Scene& scene, const SampleSet& samples, const ref::SampleEvaluation<double>& ev,
                            const CaseTolerance& tol, const RenderOutput& out, const std::string& id) {
  if (queue_.threads() == 0) {
    writeEvaluatorImages(dir_, scene, samples, ev, tol, out, id, set_);
    return;
  }
  Scene named;
  named.name = scene.name;
  auto job = std::make_shared<std::tuple<Scene, SampleSet, ref::SampleEvaluation<double>, CaseTolerance, RenderOutput,
                                         std::string>>(std::move(named), samples, ev, tol, out, id);
  queue_.submit([this, job] {
    auto& [sc, ss, e, t, o, i] = *job;
    writeEvaluatorImages(dir_, sc, ss, e, t, o, i, set_);
  });
}

void ImageWriter::finish() { queue_.wait(); }

}  // namespace glp
