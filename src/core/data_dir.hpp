// Where glparity's data lives: the shipped scenes (scenes/default.json, the bunny mesh
// scenes/bunny.json, the stability scenes) and the scene corpus `sweep` reads
// (tests/scenes/).
#pragma once
#include <string>

namespace glp {

/// The data directory, the first of:
///   - $GLP_DATA_DIR, when set (used as given);
///   - <prefix>/share/glparity, for an installed executable <prefix>/bin/glparity
///     (`cmake --install`), when it holds scenes/default.json;
///   - the source tree the executable was built from (a build tree's executable).
/// Returns "" when none holds scenes/default.json and GLP_DATA_DIR is unset.
std::string dataDir();

/// The folder of the running executable (/proc/self/exe), "" when it cannot be read.
/// What the install layout is found relative to (the data here, the image module in
/// report/image_module.hpp).
std::string executableDir();

}  // namespace glp
