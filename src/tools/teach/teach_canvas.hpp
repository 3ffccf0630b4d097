// A small drawing surface for contact sheets (OpenImageIO, through report/image_module.hpp): panels of per-sample
// values, labels drawn with a TrueType font, filled boxes, the error colour scale.
#pragma once
#include <array>
#include <string>
#include <vector>
#include <memory>
#include "report/heat_map.hpp"
#include "report/image_module.hpp"
#include "reference/samples.hpp"

namespace glp::teach {

using Rgb = std::array<float, 3>;

class Canvas {
 public:
  /// A width x height RGB canvas filled with `background`.
  Canvas(int width, int height, Rgb background);
  int width() const { return width_; }
  int height() const { return height_; }

  void fill(int x, int y, int w, int h, Rgb color);
  /// Draws `rgb` (w*h*3 floats, row 0 at the top, values clamped to [0,1]) at (x, y).
  void image(int x, int y, int w, int h, const std::vector<float>& rgb);
  /// Text with its top-left corner at (x, y) (drawn from the baseline size*0.8 lower).
  void text(int x, int y, const std::string& text, int size, Rgb color = {0, 0, 0});
  /// Text wrapped at `max_width` pixels; returns the height used.
  int textWrapped(int x, int y, int max_width, const std::string& text, int size, Rgb color = {0, 0, 0});
  /// Text shrunk (down to size 10) to fit `max_width`; returns the size used.
  int textFitted(int x, int y, int max_width, const std::string& text, int size, Rgb color = {0, 0, 0});
  /// Width of `text` in pixels at `size`.
  int textWidth(const std::string& text, int size) const;
  /// Writes an 8-bit PNG through a temporary file renamed into place. Throws InputError.
  void writePng(const std::string& path) const;
  imageio::Surface& surface() { return *buf_; }
  const std::string& font() const { return font_; }

 private:
  int width_, height_;
  std::string font_;
  std::unique_ptr<imageio::Surface> buf_;
};

/// `text` with the symbols labels use (§ × − ≈ ≥ · ĥ ...) spelled in ASCII: OpenImageIO
/// 2.4's render_text draws bytes, not UTF-8.
std::string asciiLabel(const std::string& text);

/// An upright w*h RGB image of per-sample RGBA `values` (4 per sample, GL row 0 at the
/// bottom); pixels without a sample get `background`.
std::vector<float> samplesImage(const SampleSet& samples, const std::vector<double>& values, Rgb background);

/// Draws the heat maps' colour scale (report/heat_map.hpp drawHeatScale) as a w-wide
/// bar with its ticks and swatches. Returns the height used.
int drawErrorScale(Canvas& c, int x, int y, int w);

}  // namespace glp::teach
