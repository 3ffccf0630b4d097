// Images of a case (OpenImageIO): per evaluator and term, the per-sample values
// scattered back into a W×H image, and per-term error heat maps.
//
// Layout: DIR/<sanitized scene name>/<backend>/<term label>.png   8-bit, clamped, for viewing
//                                              <term label>.exr   float RGBA, unclamped, exact (ImageSet::exr)
//                                              <term label>.error.png  heat map with its colour bar
//                                                  (heat_map.hpp, errorScaleDescription())
//                                              <term label>.error.exr  float |value − reference| per RGB
//                                                  (ImageSet::exr)
// The reference is written as backend "reference" (values only). Images are upright:
// GL's row 0 (bottom) is the last image row. Pixels without a sample are transparent
// black. In the EXR the channels are R, G, B, A (the term's value, A = its lit alpha)
// and "mask" (1 where a sample is). Every file is written to a temporary name in the
// same directory and renamed into place, so a reader never sees a half-written file.
#pragma once
#include <string>
#include <vector>
#include "core/backend.hpp"
#include "reference/evaluate_samples.hpp"
#include "judge/tolerance.hpp"
#include "judge/check.hpp"
#include "core/task_queue.hpp"

namespace glp {

/// Which files are written: the PNGs always (values and heat maps), the float EXRs beside
/// them when `exr`.
struct ImageSet {
  bool exr = true;
};

/// A file-system-safe name: [A-Za-z0-9._-] kept, everything else '_' ("/" too).
std::string sanitizeName(const std::string& name);

/// DIR/<sanitized scene name>.
std::string caseImageDir(const std::string& dir, const Scene& scene);

/// Writes the reference's value images. Returns the paths written. Throws InputError
/// (naming the path) when a directory or file cannot be written.
std::vector<std::string> writeReferenceImages(const std::string& dir, const Scene& scene,
                                              const SampleSet& samples,
                                              const ref::SampleEvaluation<double>& ev,
                                              const ImageSet& set = {});

/// Writes one evaluator's value images and error heat maps against `ev`, with the
/// tolerances `tol`. `out.passes` must match ev.terms (mismatched passes are skipped).
std::vector<std::string> writeEvaluatorImages(const std::string& dir, const Scene& scene,
                                              const SampleSet& samples,
                                              const ref::SampleEvaluation<double>& ev,
                                              const CaseTolerance& tol, const RenderOutput& out,
                                              const std::string& backend_id, const ImageSet& set = {});

/// The check's observer that writes the images of every case under one directory:
/// DIR/<scene>/reference/..., DIR/<scene>/<evaluator>/... (caseImageDir). The reference's
/// images are written inside reference(), in the caller's thread. With `threads` > 0 the
/// evaluators' are written on threads of its own while the check goes on (each task with
/// copies of what it writes); finish() waits for them and rethrows the first error (InputError
/// naming the path). With 0 it writes inside each call. Callers whose threads fork GL
/// children meanwhile pass 0 where gl::forkSafeThreads() allows only one thread.
class ImageWriter : public CheckObserver {
 public:
  explicit ImageWriter(std::string dir, ImageSet set = {}, unsigned threads = 0);
  ~ImageWriter() override;
  std::string reference(const Scene& scene, const SampleSet& samples,
                        const ref::SampleEvaluation<double>& ev) override;
  void evaluator(const Scene& scene, const SampleSet& samples,
                 const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol,
                 const RenderOutput& out, const std::string& id) override;
  /// Returns once every image asked for is written; throws the first error.
  void finish();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  ImageSet set_;
  TaskQueue queue_;
};

}  // namespace glp
