// Choosing evaluators by name: ids, globs and planted GLSL bugs.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "core/backend.hpp"

namespace glp {

/// The evaluators selected by `spec`:
///   "" or "all"   every evaluator compiled in (an unavailable one is reported as skip);
///   otherwise     a comma-separated list of ids or globs ("ff-*", "glsl-vertex-llvmpipe"),
///                 where the 8-bit read-back evaluators ("ff-osmesa-llvmpipe-rgba8") are
///                 matched only by an item that names "rgba8" ("ff-*-rgba8", an id), and
///                 the OpenGL ES 1.1 ones ("ff-gles1-llvmpipe") only by one that names
///                 "gles1" ("ff-gles1-*", an id),
///                 where a GLSL id may carry a planted bug, for demonstrations and tests:
///                 "glsl-vertex-llvmpipe+bug-attenuation-off-ambient".
/// `explicit_request` is true when the user named evaluators: then one that cannot run
/// is an error of the run (exit code 3), not a skip.
/// Throws InputError("--backends", <item>, reason) for an item that matches nothing,
/// listing the known ids and bug names.
struct BackendSelection {
  std::vector<std::unique_ptr<Backend>> backends;
  bool explicit_request = false;
};
BackendSelection selectBackends(const std::string& spec);

/// One item of a sweep's --backends: an id or glob for selectBackends, a user's GLSL
/// ("user-glsl:<name>", a --user-glsl file; "user-gles2:<name>", a --user-gles2 one) or the fixed-function evaluator on a named
/// EGL device ("ff-egl-device:<device>", see `glparity devices`).
struct EvaluatorItem {
  enum class Kind { Selection, UserGlsl, UserGles2, EglDevice };
  Kind kind = Kind::Selection;
  std::string name;  // the user GLSL name or the EGL device; "" for a Selection
};
/// Which kind of item `item` is. Throws InputError("--backends", item, ...) for
/// "ff-egl-device:" without a device.
EvaluatorItem parseEvaluatorItem(const std::string& item);

/// The one evaluator grammar of every subcommand (run, sweep, explain, figure, run
/// --gl-errors): --backends items as selectBackends takes them, "ff-egl-device:<device>"
/// (the fixed-function evaluator on a named EGL device, see `glparity devices`) and
/// "user-glsl:<name>" (a --user-glsl file); `user_glsl` files are "FILE" (named after its
/// stem) or "NAME=FILE", each the evaluator user-glsl:<name>. An empty `spec` selects
/// `default_spec`, or only the user's GLSL when there is some. Throws InputError (an
/// unreadable file, a name given twice, an item that matches nothing).
/// `implementations` are --implementation arguments, NAME=KIND:PATH (gl/implementations.hpp):
/// each adds evaluators "<id>@NAME" that render with that library. An item holding '@'
/// names them ("ff-osmesa-llvmpipe@NAME", "*@NAME"; globs without '@' never match them);
/// the float evaluators of an implementation that no item names are added after the
/// others. Either way they count as named by the user. `user_gles2` are --user-gles2
/// arguments, "[NAME=]FILE[,map=MAP]", each the evaluator user-gles2:<name>
/// (backend_user_gles2.hpp), selected as the --user-glsl ones are.
struct EvaluatorSelection {
  std::vector<std::unique_ptr<Backend>> backends;
  /// Per backend: named by the user (its absence is exit code 3), or a default.
  std::vector<bool> requested;
};
EvaluatorSelection selectEvaluators(const std::string& spec, const std::vector<std::string>& user_glsl = {},
                                    const std::string& default_spec = "all",
                                    const std::vector<std::string>& implementations = {},
                                    const std::vector<std::string>& user_gles2 = {});

/// The opt-in evaluators, taken by exact id only (never by a glob): the uber-shader and
/// robust GLSL variants (backend_glsl.hpp).
std::vector<std::unique_ptr<Backend>> makeOptInBackends();

/// Every known planted-bug name ("specular-without-facing-test", ...).
std::vector<std::string> plantedBugNames();

namespace gl {
/// A GLSL evaluator with a planted bug that the ordinary selection does not list
/// ("glsl-vertex-llvmpipe+bug-unguarded-pow", also on the robust variant), or null.
std::unique_ptr<Backend> plantedGlsl(const std::string& item);
/// The plain evaluator of a robust GLSL one ("glsl-vertex-robust-llvmpipe" ->
/// "glsl-vertex-llvmpipe"); "" when `id` is not a robust GLSL evaluator.
std::string plainVariantOf(const std::string& id);
}  // namespace gl

}  // namespace glp
