#include "report/heat_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/errors.hpp"

namespace glp {
namespace {

constexpr int kMinSide = 256;   // the map, enlarged to at least this
constexpr int kMinWidth = 320;  // the image, so that the bar's labels have room
constexpr int kMargin = 8;
constexpr int kCaptionSize = 13, kLabelSize = 12;
constexpr int kBarH = 14, kTickH = 4;

/// Rows of the swatches at width w (they wrap when the labels do not fit).
struct Swatch {
  HeatRgb color;
  const char* label;
};
constexpr Swatch kSwatches[] = {{kHeatNonFinite, "NaN/Inf"},
                                {kHeatExcluded, "excluded (near a step)"},
                                {kHeatNoSample, "no sample"}};

}  // namespace

double heatScalePosition(double e) {
  if (std::isnan(e)) return e;
  if (!(e > kHeatMinE)) return 0;
  if (e >= kHeatMaxE) return 1;
  return (std::log10(e) - std::log10(kHeatMinE)) / (std::log10(kHeatMaxE) - std::log10(kHeatMinE));
}

std::vector<HeatRgb> heatColors(const std::vector<double>& e) {
  std::vector<float> t(e.size());
  for (size_t i = 0; i < e.size(); ++i) {
    const double u = heatScalePosition(e[i]);
    t[i] = std::isnan(u) ? 0.f : static_cast<float>(u);
  }
  std::vector<float> rgb(3 * e.size());
  if (const std::string why = imageio::imageModule().colorMap(kHeatColorMap, t.data(), t.size(), rgb.data());
      !why.empty())
    throw InputError("image module", kHeatColorMap, "no colour map: " + why);
  std::vector<HeatRgb> out(e.size());
  for (size_t i = 0; i < e.size(); ++i)
    out[i] = std::isnan(e[i]) ? kHeatNonFinite : HeatRgb{rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]};
  return out;
}

HeatRgb heatColor(double e) { return heatColors({e}).front(); }

std::string labelFont() {
  const char* env = std::getenv("GLP_FONT");
  const std::string path = env && *env ? env : "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", "the label font is missing (Debian: apt install fonts-dejavu-core, or set GLP_FONT "
                               "to a .ttf file); OpenImageIO's default font is not shipped by Debian");
  return path;
}

int heatScaleHeight(int w) {
  (void)w;
  // caption, bar, ticks, tick labels, the axis line, two rows of swatches at most
  return 2 * (kCaptionSize + 4) + 2 + kBarH + kTickH + kLabelSize + 4 + kLabelSize + 8 + 2 * (kLabelSize + 8);
}

int drawHeatScale(imageio::Surface& s, int x, int y, int w, const std::string& font,
                  const std::vector<std::string>& caption) {
  auto text = [&](int tx, int top, const std::string& t, int size) {
    if (const std::string why = s.text(tx, top + size * 4 / 5, t, size, font, kHeatText); !why.empty())
      throw InputError(font, "", "cannot draw text: " + why);
  };
  // Text shrunk (down to 8) until it fits the width.
  auto fitted = [&](int tx, int top, const std::string& t, int size) {
    while (size > 8 && s.textWidth(t, size, font) > w) --size;
    text(tx, top, t, size);
  };
  const int y0 = y;
  for (size_t i = 0; i < caption.size() && i < 2; ++i) {
    fitted(x, y, caption[i], kCaptionSize);
    y += kCaptionSize + 4;
  }
  y += 2;
  std::vector<double> e(static_cast<size_t>(w));
  for (int px = 0; px < w; ++px)
    e[static_cast<size_t>(px)] = kHeatMinE * std::pow(kHeatMaxE / kHeatMinE, (px + 0.5) / w);
  const std::vector<HeatRgb> col = heatColors(e);
  std::vector<float> bar(static_cast<size_t>(3 * w * kBarH));
  for (int py = 0; py < kBarH; ++py)
    for (int px = 0; px < w; ++px)
      for (int k = 0; k < 3; ++k)
        bar[static_cast<size_t>(3 * (py * w + px) + k)] = col[static_cast<size_t>(px)][static_cast<size_t>(k)];
  s.paste(x, y, w, kBarH, bar.data());
  y += kBarH;
  const std::pair<double, const char*> ticks[] = {{kHeatMinE, "0.001"}, {1e-2, "0.01"}, {1e-1, "0.1"},
                                                   {1, "1 = tol."},       {10, "10"},     {kHeatMaxE, "100"}};
  for (auto [v, label] : ticks) {
    const int tx = x + static_cast<int>(std::lround(heatScalePosition(v) * (w - 1)));
    s.fill(tx, y, v == 1 ? 2 : 1, kTickH + (v == 1 ? 2 : 0), kHeatText);
    const int tw = std::max(0, s.textWidth(label, kLabelSize, font));
    text(std::clamp(tx - tw / 2, x, x + w - tw), y + kTickH + 1, label, kLabelSize);
  }
  y += kTickH + kLabelSize + 4;
  fitted(x, y, "e = |value - reference| / tolerance, log scale", kLabelSize);
  y += kLabelSize + 8;
  int sx = x;
  for (const Swatch& sw : kSwatches) {
    const int tw = std::max(0, s.textWidth(sw.label, kLabelSize, font));
    if (sx > x && sx + 16 + tw > x + w) {
      sx = x;
      y += kLabelSize + 8;
    }
    s.fill(sx, y, 12, 12, {0.f, 0.f, 0.f});
    s.fill(sx + 1, y + 1, 10, 10, sw.color);
    text(sx + 16, y, sw.label, kLabelSize);
    sx += 16 + tw + 12;
  }
  y += kLabelSize + 8;
  return std::max(y - y0, 0);
}

HeatMapLayout heatMapLayout(int w, int h) {
  HeatMapLayout l;
  const int side = std::max(std::max(w, h), 1);
  l.scale = std::max(1, (kMinSide + side - 1) / side);
  const int iw = w * l.scale, ih = h * l.scale;
  l.width = std::max(iw, kMinWidth) + 2 * kMargin;
  l.image_x = (l.width - iw) / 2;
  l.image_y = kMargin;
  l.bar_y = l.image_y + ih + kMargin;
  l.bar_top = l.bar_y + 2 * (kCaptionSize + 4) + 2;
  l.bar_height = kBarH;
  l.height = l.bar_y + heatScaleHeight(l.width - 2 * kMargin) + kMargin;
  return l;
}

}  // namespace glp
