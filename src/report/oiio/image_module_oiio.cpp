// The image module (report/image_module.hpp): the only code that includes
// OpenImageIO, built as libglparity_oiio.so and loaded on first use.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "report/image_module.hpp"

namespace glp::imageio {
namespace {

std::string writeImage(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                       const void* pixels) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return OIIO::geterror();
  if (!out->open(path, spec)) return out->geterror();
  if (!out->write_image(type, pixels)) {
    std::string why = out->geterror();
    out->close();
    return why.empty() ? "write failed" : why;
  }
  if (!out->close()) return out->geterror();
  return "";
}

class OiioSurface final : public Surface {
 public:
  OiioSurface(int w, int h, std::array<float, 3> bg) : buf_(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)) {
    OIIO::ImageBufAlgo::fill(buf_, {bg[0], bg[1], bg[2]});
  }
  void fill(int x, int y, int w, int h, std::array<float, 3> c) override {
    OIIO::ImageBufAlgo::fill(buf_, {c[0], c[1], c[2]}, OIIO::ROI(x, x + w, y, y + h, 0, 1, 0, 3));
  }
  void paste(int x, int y, int w, int h, const float* rgb) override {
    OIIO::ImageBuf src(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT), const_cast<float*>(rgb));
    OIIO::ImageBufAlgo::paste(buf_, x, y, 0, 0, src);
  }
  std::string text(int x, int baseline, const std::string& t, int size, const std::string& font,
                   std::array<float, 3> c) override {
    const float col[3] = {c[0], c[1], c[2]};
    if (OIIO::ImageBufAlgo::render_text(buf_, x, baseline, t, size, font, col)) return "";
    std::string why = buf_.geterror();
    return why.empty() ? "render_text failed" : why;
  }
  int textWidth(const std::string& t, int size, const std::string& font) const override {
    const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(t, size, font);
    return r.defined() ? r.width() : -1;
  }
  std::string write8(const std::string& path, const std::string& description) const override {
    OIIO::ImageSpec spec(buf_.spec().width, buf_.spec().height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", 1);
    if (!description.empty()) spec.attribute("ImageDescription", description);
    std::vector<float> pixels(static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height) * 3);
    if (!buf_.get_pixels(buf_.roi(), OIIO::TypeDesc::FLOAT, pixels.data())) return buf_.geterror();
    return writeImage(path, spec, OIIO::TypeDesc::FLOAT, pixels.data());
  }

 private:
  OIIO::ImageBuf buf_;
};

class OiioModule final : public Module {
 public:
  std::string writePng8(const std::string& path, int w, int h, const std::uint8_t* rgba,
                        const std::string& description) const override {
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::UINT8);
    spec.alpha_channel = 3;
    // The pixels are not premultiplied: tell the PNG writer not to un-premultiply.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    // zlib level 1, not OpenImageIO's 6: on the default scene's 196 PNGs, 3.4 MB instead
    // of 2.8 MB, and `run --out` about 0.2 s faster (docs/measurements.md).
    spec.attribute("png:compressionLevel", 1);
    if (!description.empty()) spec.attribute("ImageDescription", description);
    return writeImage(path, spec, OIIO::TypeDesc::UINT8, rgba);
  }
  std::string writeExr(const std::string& path, int w, int h, const std::vector<std::string>& channels,
                       int alpha_channel, const float* data, const std::string& description) const override {
    OIIO::ImageSpec spec(w, h, static_cast<int>(channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames = channels;
    spec.alpha_channel = alpha_channel;
    // ZIP: 26 MB for the default scene's 196 EXRs; RLE would be 0.15 s faster at twice
    // the size, none 224 MB.
    spec.attribute("compression", "zip");
    if (!description.empty()) spec.attribute("ImageDescription", description);
    return writeImage(path, spec, OIIO::TypeDesc::FLOAT, data);
  }
  std::string read(const std::string& path, ImageData& im) const override {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) return OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    im.width = spec.width;
    im.height = spec.height;
    im.channels = spec.nchannels;
    im.names = spec.channelnames;
    im.description = spec.get_string_attribute("ImageDescription");
    im.pixels.assign(static_cast<size_t>(im.width) * static_cast<size_t>(im.height) * static_cast<size_t>(im.channels), 0.f);
    if (!in->read_image(0, 0, 0, im.channels, OIIO::TypeDesc::FLOAT, im.pixels.data())) {
      std::string why = in->geterror();
      in->close();
      return why.empty() ? "read failed" : why;
    }
    in->close();
    return "";
  }
  std::unique_ptr<Surface> surface(int w, int h, std::array<float, 3> background) const override {
    return std::make_unique<OiioSurface>(w, h, background);
  }
  std::string colorMap(const std::string& map, const float* t, size_t n, float* rgb) const override {
    if (n == 0) return "";
    OIIO::ImageBuf src(OIIO::ImageSpec(static_cast<int>(n), 1, 1, OIIO::TypeDesc::FLOAT), const_cast<float*>(t));
    OIIO::ImageBuf dst = OIIO::ImageBufAlgo::color_map(src, 0, map);
    if (dst.has_error() || dst.nchannels() != 3) {
      std::string why = dst.geterror();
      return why.empty() ? "color_map \"" + map + "\" failed" : why;
    }
    if (!dst.get_pixels(OIIO::ROI(0, static_cast<int>(n), 0, 1, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, rgb))
      return dst.geterror();
    return "";
  }
};

}  // namespace
}  // namespace glp::imageio

extern "C" {
__attribute__((visibility("default"))) int glparity_image_module_abi() { return glp::imageio::kModuleAbi; }
__attribute__((visibility("default"))) const glp::imageio::Module* glparity_image_module() {
  static const glp::imageio::OiioModule module;
  return &module;
}
}
