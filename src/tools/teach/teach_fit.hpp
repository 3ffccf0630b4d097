// `glparity fit-blinn`: the Blinn exponent whose highlight best matches a Phong
// highlight, by least squares over a scene's samples.
//
// The specular term of light i at a sample is C_i · x_i^s (GL 2.1 §2.14.1), with
// C_i = att_i spot_i f_i s_cm s_cli (RGB) and x_i = n ⊙ ĥ_i (Blinn) or R ⊙ VP_e (the
// article's Phong). For a target highlight t (RGB per sample) the fit minimises
//   S(s) = Σ_samples Σ_RGB (Σ_i C_i x_i^s − t)²
// over the Blinn exponent s: a log-spaced scan of [kMinExponent, kMaxExponent]
// brackets the minimum, golden-section search refines it to ~1e-9 relative.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <vector>
#include "reference/samples.hpp"
#include "core/scene.hpp"

namespace glp::teach {

inline constexpr double kMinExponent = 1.0 / 64;
inline constexpr double kMaxExponent = 2048;
inline constexpr double kGlMaxShininess = 128;  // GL 2.1 §2.14.2

/// The Blinn highlight of a scene as (sample, light) pairs: value(sample) =
/// Σ over its pairs coef · x^s. Pairs with coef = 0 (light behind, no specular) are left out.
struct HighlightBasis {
  size_t sample_count = 0;
  std::vector<size_t> sample;                 // owning sample
  std::vector<double> x;                      // n ⊙ ĥ_i (clamped to >= 0)
  std::vector<std::array<double, 3>> coef;    // att spot f s_cm s_cli
};

/// The basis of `scene`'s Blinn highlight (whatever its own model and shininess).
HighlightBasis blinnHighlightBasis(const Scene& scene, const SampleSet& samples);

/// The scene's specular highlight (Σ over lights of the specular term, RGB, 3 floats per
/// sample) with `model` and shininess `exponent` on both faces, from the double reference.
std::vector<double> specularHighlight(const Scene& scene, const SampleSet& samples, SpecularModel model,
                                      double exponent);

struct BlinnFit {
  double exponent = 0;      // the least-squares Blinn exponent
  double rms = 0;           // sqrt(S / (3 · counted)): RMS residual per channel
  double max_abs = 0;       // max |residual|
  size_t worst_sample = 0;  // where max_abs is
  double target_rms = 0;    // RMS of the target over the same samples
  size_t counted = 0;       // samples with a highlight (some coef or target non-zero)
  bool at_bound = false;    // the minimum lies on the scan's edge
};

/// Residual statistics of Blinn exponent `s` against `target` (3 per sample).
BlinnFit blinnResidual(const HighlightBasis& basis, const std::vector<double>& target, double s);

/// The least-squares Blinn exponent for `target`. Throws std::invalid_argument when
/// the sizes disagree or nothing is lit.
BlinnFit fitBlinnExponent(const HighlightBasis& basis, const std::vector<double>& target);

/// fit-blinn's whole answer for one scene.
struct PhongFitReport {
  std::string scene_name, scene_path;
  double phong_exponent = 0;
  size_t samples = 0;
  BlinnFit fit;               // the fitted exponent
  BlinnFit same_exponent;     // Blinn with the Phong exponent
  BlinnFit article;           // Blinn 6.94, the article's partner of Phong 23
};

/// Fits Blinn to the scene's Phong highlight with exponent `phong_exponent`. Throws
/// InputError when the scene has no specular term or the exponent is out of [0,128].
PhongFitReport fitBlinnToPhong(const Scene& scene, const SampleSet& samples, double phong_exponent);

/// The article's Blinn exponent for Phong 23.
inline constexpr double kArticleBlinn = 6.94;
inline constexpr double kArticlePhong = 23;

/// The text `glparity fit-blinn` prints.
std::string formatFitReport(const PhongFitReport& r, const SampleSet& samples);

}  // namespace glp::teach
