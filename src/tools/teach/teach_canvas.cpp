#include "tools/teach/teach_canvas.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/errors.hpp"
#include "report/images.hpp"

namespace glp::teach {

namespace fs = std::filesystem;

Canvas::Canvas(int width, int height, Rgb background)
    : width_(width), height_(height), font_(labelFont()),
      buf_(imageio::imageModule().surface(width, height, background)) {}

void Canvas::fill(int x, int y, int w, int h, Rgb color) {
  buf_->fill(x, y, w, h, color);
}

void Canvas::image(int x, int y, int w, int h, const std::vector<float>& rgb) {
  std::vector<float> clamped(rgb.size());
  std::transform(rgb.begin(), rgb.end(), clamped.begin(),
                 [](float v) { return std::isnan(v) ? 0.f : std::clamp(v, 0.f, 1.f); });
  buf_->paste(x, y, w, h, clamped.data());
}

std::string asciiLabel(const std::string& t) {
  // OpenImageIO 2.4's render_text draws bytes, not UTF-8 code points.
  static const std::pair<const char*, const char*> kFold[] = {
      {"§", "sec. "}, {"×", "x"}, {"−", "-"}, {"≈", "~"}, {"≥", ">="}, {"≤", "<="}, {"·", "."}, {"ĥ", "h"},
      {"⊙", "(.)"}, {"²", "^2"}, {"⁻¹", "^-1"}, {"—", "-"}, {"–", "-"}, {"‖", "|"}, {"…", "..."}};
  std::string r = t;
  for (auto [from, to] : kFold)
    for (size_t p = r.find(from); p != std::string::npos; p = r.find(from, p + std::char_traits<char>::length(to)))
      r.replace(p, std::char_traits<char>::length(from), to);
  for (char& ch : r)
    if (static_cast<unsigned char>(ch) >= 0x80) ch = '?';
  return r;
}

void Canvas::text(int x, int y, const std::string& t_in, int size, Rgb color) {
  if (t_in.empty()) return;
  const std::string t = asciiLabel(t_in);
  if (const std::string why = buf_->text(x, y + int(std::lround(size * 0.8)), t, size, font_, color); !why.empty())
    throw InputError(font_, "", "cannot draw text with this font: " + why);
}

int Canvas::textFitted(int x, int y, int max_width, const std::string& t, int size, Rgb color) {
  int s = size;
  while (s > 10 && textWidth(t, s) > max_width) --s;
  text(x, y, t, s, color);
  return s;
}

int Canvas::textWidth(const std::string& t, int size) const {
  const int w = buf_->textWidth(asciiLabel(t), size, font_);
  return w >= 0 ? w : int(t.size()) * size / 2;
}

int Canvas::textWrapped(int x, int y, int max_width, const std::string& t, int size, Rgb color) {
  std::istringstream words(t);
  std::string word, line;
  int dy = 0;
  const int step = int(std::lround(size * 1.25));
  while (words >> word) {
    const std::string trial = line.empty() ? word : line + " " + word;
    if (!line.empty() && textWidth(trial, size) > max_width) {
      text(x, y + dy, line, size, color);
      dy += step;
      line = word;
    } else {
      line = trial;
    }
  }
  if (!line.empty()) {
    text(x, y + dy, line, size, color);
    dy += step;
  }
  return dy;
}

void Canvas::writePng(const std::string& path) const {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw InputError(target.parent_path().string(), "", "cannot create directory: " + ec.message());
  const fs::path tmp = target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) +
                                               "_" + std::to_string(counter++) + ".png");
  if (const std::string why = buf_->write8(tmp.string(), ""); !why.empty()) {
    fs::remove(tmp, ec);
    throw InputError(path, "", "cannot write image: " + why);
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw InputError(path, "", "cannot rename the temporary file into place: " + ec.message());
  }
}

std::vector<float> samplesImage(const SampleSet& s, const std::vector<double>& values, Rgb background) {
  const size_t w = size_t(s.width), h = size_t(s.height);
  std::vector<float> img(3 * w * h);
  for (size_t p = 0; p < w * h; ++p)
    for (int c = 0; c < 3; ++c) img[3 * p + size_t(c)] = background[size_t(c)];
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.px[i] < 0 || s.py[i] < 0 || s.px[i] >= s.width || s.py[i] >= s.height) continue;
    const size_t p = size_t(s.height - 1 - s.py[i]) * w + size_t(s.px[i]);  // upright: GL row 0 is the bottom
    for (int c = 0; c < 3; ++c) img[3 * p + size_t(c)] = float(values[4 * i + size_t(c)]);
  }
  return img;
}

int drawErrorScale(Canvas& c, int x, int y, int w) {
  return drawHeatScale(c.surface(), x, y, w, c.font(),
                       {"error heat map: the largest error / tolerance over RGB and the terms"});
}

}  // namespace glp::teach
