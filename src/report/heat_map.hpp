// The error heat map's colour scale, shared by the per-term heat maps (images.hpp) and
// the contact sheets of `teach`: e = |value − reference| / tolerance on a log axis,
// coloured with OpenImageIO's perceptual "magma" map (ImageBufAlgo::color_map), and
// the colour bar that every heat map carries.
#pragma once
#include <array>
#include <string>
#include <vector>
#include "report/image_module.hpp"

namespace glp {

using HeatRgb = std::array<float, 3>;

/// The axis: e from kHeatMinE (and everything below, 0 included) to kHeatMaxE (and
/// above), log10; the tolerance, e = 1, sits at 3/5 of the bar.
inline constexpr double kHeatMinE = 1e-3, kHeatMaxE = 1e2;
/// OpenImageIO's colour map the scale uses.
inline constexpr const char* kHeatColorMap = "magma";

/// Colours outside the scale (none of them is in magma's black-purple-orange-yellow).
inline constexpr HeatRgb kHeatNonFinite{0.f, 1.f, 1.f};    // cyan: NaN/Inf where the reference is finite
inline constexpr HeatRgb kHeatExcluded{0.15f, 0.75f, 0.15f};  // green: excluded (near a step, unspecified)
inline constexpr HeatRgb kHeatNoSample{0.62f, 0.62f, 0.62f};  // grey: no sample at that pixel
inline constexpr HeatRgb kHeatBackground{1.f, 1.f, 1.f};     // the image around the map and the bar
inline constexpr HeatRgb kHeatText{0.f, 0.f, 0.f};

/// Where e falls on the bar, in [0, 1]; NaN for a NaN e.
double heatScalePosition(double e);

/// The colour of each e (NaN: kHeatNonFinite), through the image module. Throws
/// InputError when the module cannot be loaded or lacks the map.
std::vector<HeatRgb> heatColors(const std::vector<double>& e);
HeatRgb heatColor(double e);

/// The font labels are drawn with: $GLP_FONT, else Debian's DejaVu Sans
/// (/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf, package fonts-dejavu-core).
/// OpenImageIO's built-in default font is not shipped by Debian. Throws InputError
/// naming the path when no font file exists.
std::string labelFont();

/// Draws the bar (its ticks at 0.001, 0.01, 0.1, 1 = the tolerance, 10, 100), up to two
/// caption lines above it (each shrunk to fit) and the swatches of NaN/Inf, excluded and
/// no-sample pixels below, `w` wide at (x, y). Returns the height used (at most
/// heatScaleHeight(w)).
int drawHeatScale(imageio::Surface& s, int x, int y, int w, const std::string& font,
                  const std::vector<std::string>& caption);
int heatScaleHeight(int w);

/// Where a w x h map lands in its heat-map image: upscaled by an integer `scale` with
/// nearest neighbour to at least 256 pixels on its longer side, centred in an image
/// at least 320 wide (plus margins), the scale below it.
struct HeatMapLayout {
  int scale = 1;
  int image_x = 0, image_y = 0;  // top-left of the map
  int width = 0, height = 0;     // of the whole image
  int bar_y = 0;                 // top of the scale (its two caption lines)
  int bar_top = 0, bar_height = 0;  // the colour bar itself
};
HeatMapLayout heatMapLayout(int w, int h);

}  // namespace glp
