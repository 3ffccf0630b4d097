// Image files through OpenImageIO, loaded on first use.
//
// OpenImageIO brings about 260 shared libraries (codecs, OpenCV, FFmpeg, ...); mapping
// them costs every process about 0.3 s at start-up. So glparity does not link it:
// the few functions it needs live in a separate module (libglparity_oiio.so, built
// from report/oiio/), opened with dlopen the first time an image is written or read.
// A command that writes no image never maps OpenImageIO.
//
// The module is found at, in this order: $GLP_IMAGE_MODULE; the install layout
// relative to the executable (<prefix>/bin/glparity → <prefix>/lib/glparity/); the
// executable's own directory (the build tree); the build tree's path, compiled in.
//
// The interface is plain C++ compiled by the same compiler on both sides; errors come
// back as text (never an exception across the module boundary), and imageModule()
// turns them into InputError naming the file.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace glp::imageio {

/// Bumped whenever the interface below changes; the loader refuses another module.
inline constexpr int kModuleAbi = 2;

/// An image read back as float (8-bit codes as code/255), channel-interleaved, top row first.
struct ImageData {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> names;
  std::vector<float> pixels;
  std::string description;  // the ImageDescription attribute, "" when none
};

/// A float RGB drawing surface (the contact sheets of `teach`).
class Surface {
 public:
  virtual ~Surface() = default;
  virtual void fill(int x, int y, int w, int h, std::array<float, 3> rgb) = 0;
  /// Pastes w*h*3 floats (row 0 at the top) at (x, y).
  virtual void paste(int x, int y, int w, int h, const float* rgb) = 0;
  /// Draws `text` (bytes) with its baseline at y; "" or the error.
  virtual std::string text(int x, int baseline, const std::string& text, int size, const std::string& font,
                           std::array<float, 3> rgb) = 0;
  /// The width of `text` at `size`, or -1 when the font cannot measure it.
  virtual int textWidth(const std::string& text, int size, const std::string& font) const = 0;
  /// Writes the surface as an 8-bit file (format from the extension), with an
  /// ImageDescription when not ""; "" or the error.
  virtual std::string write8(const std::string& path, const std::string& description) const = 0;
};

/// What the module does. Every function returns "" on success or the reason it failed.
class Module {
 public:
  virtual ~Module() = default;
  /// An 8-bit RGBA PNG, not premultiplied, with an ImageDescription when not "".
  virtual std::string writePng8(const std::string& path, int w, int h, const std::uint8_t* rgba,
                                const std::string& description) const = 0;
  /// A float EXR (ZIP compressed) with the given channels; alpha_channel -1 for none.
  virtual std::string writeExr(const std::string& path, int w, int h, const std::vector<std::string>& channels,
                               int alpha_channel, const float* data, const std::string& description) const = 0;
  virtual std::string read(const std::string& path, ImageData& out) const = 0;
  virtual std::unique_ptr<Surface> surface(int w, int h, std::array<float, 3> background) const = 0;
  /// OpenImageIO's colour map `map` ("magma", "inferno", "viridis", ...; ImageBufAlgo::
  /// color_map) at the n values `t` in [0,1]: 3 floats per value into `rgb`.
  virtual std::string colorMap(const std::string& map, const float* t, size_t n, float* rgb) const = 0;
};

/// The module, loaded on the first call (thread-safe). Throws InputError naming the
/// module's path and dlopen's reason when it cannot be loaded.
const Module& imageModule();

/// Whether this process has loaded the module (for the tests of the lazy loading).
bool imageModuleLoaded();

/// Reads an image through the module. Throws InputError naming the path.
ImageData readImage(const std::string& path);

}  // namespace glp::imageio

/// The module's entry points (extern "C", looked up by name).
extern "C" {
int glparity_image_module_abi();
const glp::imageio::Module* glparity_image_module();
}
