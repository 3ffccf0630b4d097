// The case tree of `glparity list` and `glparity sweep`: dotted lowercase names such as
// `lighting.spot.cutoff_edge.exp128`, each a Scene (read from a scene file or built).
//
//   corpus.<file stem>[.<variant>]   the shipped scenes (tests/scenes/, scenes/)
//   lighting.<feature>.<level>       one feature of the lighting state at one level, the
//                                    others at the baseline (plus a few edge scenarios)
//   pairwise.<nnn>                   every feature crossed pairwise: each pair of levels of
//                                    each two features appears together in some case
//   random.s<seed>.<nnnnn>           --random N --seed S: states drawn over the whole valid
//                                    state space, the same for the same seed
//
// The generated scenes are 64 x 64 (CatalogueOptions::image) so that a sweep is fast.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "core/format.hpp"
#include "core/scene.hpp"

namespace glp::cases {

struct Case {
  std::string name;       // dotted, lowercase: [a-z0-9_-] components
  Scene scene;            // what the evaluators get (read once from `origin`, or built)
  nlohmann::json mesh;    // the "mesh" object that builds scene.mesh, as a reproducer names
                          // it (sceneToJson): a built-in mesh, or a file path made absolute
  std::string origin;     // the scene file it came from ("" = generated)
};

/// The summary group of a case: its name without the last component, at most
/// `depth` components ("lighting.spot.cutoff.c15" -> "lighting.spot" at depth 2).
std::string groupOf(const std::string& name, int depth = 2);

struct CatalogueOptions {
  /// Scene corpus directories (every *.json directly inside, sorted); empty = the
  /// source tree's tests/scenes and scenes.
  std::vector<std::string> corpus_dirs;
  bool corpus = true;
  bool families = true;   // lighting.* and pairwise.*
  size_t random = 0;      // random.* states
  uint64_t seed = 1;
  int image = 64;         // width and height of the generated cases
};

/// Every case, in tree order (corpus, lighting, pairwise, random). Throws InputError
/// for an unreadable corpus file.
std::vector<Case> buildCatalogue(const CatalogueOptions& options);

/// The cases of scene files given by name: "<prefix>.<stem>[.<variant>]" (a stem used
/// twice gets "_2", ...). Throws InputError for an unreadable file.
std::vector<Case> sceneFileCases(const std::vector<std::string>& paths, const std::string& prefix = "file");

/// The scene of a case (its name set to the case name).
Scene materialize(const Case& c);

/// Which cases run: names matching any include glob (all when none) and no exclude
/// glob, plus those a case-list file names (one name or glob per line, '#' comments;
/// with a list and no include, only the list). Keeps tree order. Throws InputError for
/// an unreadable list or a list entry that matches nothing.
std::vector<Case> selectCases(std::vector<Case> all, const std::vector<std::string>& include,
                              const std::vector<std::string>& exclude, const std::string& list_file);

/// Shard `index` of `count` (0 <= index < count): the cases at positions index,
/// index + count, ... of `cases`. Every case is in exactly one shard.
std::vector<Case> shardCases(const std::vector<Case>& cases, size_t index, size_t count);

/// A lowercase name component: [a-z0-9_-], anything else becomes '_'.
using fmt::nameComponent;

// ---- the generated families (cases_features.cpp, cases_pairwise.cpp, cases_random.cpp) --

/// One level of one feature: a change to a generated scene object.
struct Level {
  std::string name;  // "c15", "on", "directional"
};
struct Feature {
  std::string name;  // dotted: "spot.cutoff"
  std::vector<Level> levels;  // levels[0] is the baseline
};

/// The features of the lighting state the families vary.
const std::vector<Feature>& features();

/// The levels of the case lighting.<feature>.<level>: the baseline (levels[0]) but for
/// that feature, and for the companion that makes it matter where it would do nothing
/// at the baseline (a spot exponent needs a cone: spot.cutoff c45, and a spot direction
/// an exponent too: e20; a colour-material
/// face needs a mode; GL_RESCALE_NORMAL needs long normals and a scale; two-sided
/// lighting needs visible back faces: the hemisphere).
std::vector<int> oneFeatureLevels(size_t feature, size_t level);

/// Which modelview is current when a generated scene's lights are placed (a scene
/// file's "light_space").
enum class LightSpace { World, Eye, Object };

/// A generated scene before its geometry is derived: the built-in mesh, the object's
/// transform (worldFromObject = R * S), the camera (unset parts frame the mesh as a
/// scene file's defaults do: docs/scene-format.md) and the lighting state. Every number
/// in `state` that the generator sets is already the float GL receives (glFloat); the
/// ones it leaves are GL's defaults, as a scene file that omits them gets.
struct GeneratedScene {
  nlohmann::json mesh;                     // a built-in mesh object (sphere or plane)
  int image = 64;                          // width and height
  std::optional<glm::dvec3> scale;         // as given (rounded to float when built)
  std::optional<glm::dvec4> rotate_deg;    // axis x, y, z, angle in degrees
  std::optional<glm::dvec3> eye, target, up;
  LightSpace light_space = LightSpace::World;
  LightingState state = defaultLightingState();
  bool sample_at_center = false;           // "sample_at": "center"
};

/// The value GL receives for `x` (glLightfv and friends take floats), as a double.
/// Out of line and through a volatile float: inlined into the generators, GCC 12 at -O2
/// was seen to store a dvec3's x and y unrounded.
double glFloat(double x);
inline glm::dvec4 glFloat(const glm::dvec4& v) { return {glFloat(v.x), glFloat(v.y), glFloat(v.z), glFloat(v.w)}; }
inline glm::dvec3 glFloat(const glm::dvec3& v) { return {glFloat(v.x), glFloat(v.y), glFloat(v.z)}; }

/// The Scene of `g` (named `name`): the mesh built by the scene reader from `g.mesh`,
/// the matrices derived as the reader derives them from the same transform and camera.
/// Throws InputError for a mesh object the reader refuses.
Scene buildScene(const GeneratedScene& g, const std::string& name);

/// A colour-material mode or face by its scene-file name ("ambient_and_diffuse",
/// "front_and_back", ...).
ColorMaterialMode colorMaterialModeOf(const std::string& name);
Face faceOf(const std::string& name);

/// The generated scene for one level index per feature (levels[k] for features()[k]).
GeneratedScene generatedScene(const std::vector<int>& levels, int image);

/// A covering array of strength 2: rows of level indices (row[k] < level_counts[k])
/// such that every pair of levels of every two features is in at least one row.
/// Greedy (AETG-style), deterministic.
std::vector<std::vector<int>> pairwiseRows(const std::vector<int>& level_counts);

/// `count` random states for `seed`: valid GL lighting states over the whole state
/// space (1 to 8 lights at any indices, directional / positional / any w, spots,
/// attenuation, every colour-material mode and face, two-sided, local viewer,
/// separate specular, normalize / rescale with non-unit normals and non-uniform
/// scales, out-of-range colours), with the edge values (shininess and exponents 0 and
/// 128, cutoff 90 and 180) drawn often. Case k depends only on (seed, k).
std::vector<Case> randomCases(uint64_t seed, size_t count, int image);

/// Small deterministic generator (SplitMix64): the same numbers on every platform.
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return double(next() >> 11) * 0x1p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n).
  size_t below(size_t n) { return size_t(next() % n); }
  bool chance(double p) { return uniform() < p; }

 private:
  uint64_t s_;
};

}  // namespace glp::cases
