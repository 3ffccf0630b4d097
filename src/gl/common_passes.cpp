#include "gl/common_passes.hpp"

#include <chrono>

#include "gl/common_draw.hpp"

namespace glp::gl {

PassTarget::PassTarget(const Api& g, const Scene& scene, const SampleSet* samples, const std::string& backend,
                       int color_bits)
    : g_(g), scene_(scene), samples_(samples), color_bits_(color_bits) {
  if (mesh()) {
    fb_.emplace(g, scene.width, scene.height, backend);
    g.Enable(GL_DEPTH_TEST);
    g.DepthFunc(GL_LESS);
    g.DepthMask(GL_TRUE);
    g.ClearDepth(1.0);
  } else {
    g.Disable(GL_DEPTH_TEST);
    rgba_.resize(size_t(scene.width) * size_t(scene.height) * 4);
    if (color_bits_ == 8) bytes_.resize(rgba_.size());
  }
}

size_t PassTarget::floatsPerPass() const {
  return mesh() ? size_t(scene_.width) * size_t(scene_.height) * 4 : samples_->size() * 4;
}

size_t PassTarget::floatCount(const Scene& scene, const SampleSet* samples, size_t pass_count) {
  const size_t npx = size_t(scene.width) * size_t(scene.height);
  return samples ? pass_count * samples->size() * 4 : pass_count * npx * 4 + npx;
}

GLbitfield PassTarget::clearBits() const {
  return mesh() ? GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT : GL_COLOR_BUFFER_BIT;
}

std::string PassTarget::drawCall() const { return mesh() ? "glDrawElements" : "glDrawArrays"; }

std::string PassTarget::passLabel(size_t k, const Pass& pass) const {
  return (mesh() ? "mesh pass " : "pass ") + std::to_string(k) + " (" + pass.term.label() + ")";
}

void PassTarget::read(float* out, float* coverage) {
  if (mesh()) {
    fb_->readColor(out);
    if (coverage) fb_->readCoverage(coverage);
    return;
  }
  if (color_bits_ == 8) {
    g_.ReadPixels(0, 0, scene_.width, scene_.height, GL_RGBA, GL_UNSIGNED_BYTE, bytes_.data());
    for (size_t k = 0; k < bytes_.size(); ++k) rgba_[k] = float(bytes_[k]) / 255.0f;
  } else {
    g_.ReadPixels(0, 0, scene_.width, scene_.height, GL_RGBA, GL_FLOAT, rgba_.data());
  }
  extractSamples(rgba_.data(), rgba_.size(), scene_.width, scene_.height, *samples_, out);
}

void timeFrames(ChildOutput& out, int warmup, int repeats, size_t pass_count,
                const std::function<void(size_t)>& draw, const std::function<void(size_t)>& read,
                const std::function<void(int)>& check) {
  using clock_type = std::chrono::steady_clock;
  auto msSince = [](clock_type::time_point t0) {
    return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
  };
  for (int r = 0; repeats > 0 && r < warmup + repeats; ++r) {
    double draw_ms = 0, read_ms = 0;
    for (size_t k = 0; k < pass_count; ++k) {
      const auto t1 = clock_type::now();
      draw(k);
      draw_ms += msSince(t1);
      const auto t2 = clock_type::now();
      read(k);
      read_ms += msSince(t2);
    }
    check(r);
    if (r >= warmup) {
      out.frame_draw_ms.push_back(draw_ms);
      out.frame_readback_ms.push_back(read_ms);
    }
  }
}

}  // namespace glp::gl
