// Another OpenGL implementation, given by path beside the system's, checked in the same
// run: `--implementation NAME=KIND:PATH` (docs/implementations.md).
//
// KIND osmesa: a libOSMesa; egl: a libEGL; egl-vendor: a glvnd EGL vendor JSON file;
// egl-gles1: a libEGL for OpenGL ES 1.1, with the libGLESv1_CM beside it. The
// implementation adds the evaluators of its kind with the id suffix "@NAME"
// ("ff-osmesa-llvmpipe@mesa-branch", "glsl-vertex-softpipe@other", "ff-gles1-fixed@angle"):
// those pinned to one of Mesa's software drivers, and those without a driver in their id
// ("ff-egl@nv", "glsl-vertex@nv", "ff-gles1@angle"), which render on whatever renderer the
// library gives (a GPU vendor's included).
//
// The library is never opened in this process: the evaluator's rendering child (a
// per-render child or a persistent worker, common_isolate.hpp / common_worker.hpp) gets
// the environment of childEnvironment() and opens it there, and so does the child that
// probes whether the evaluator can run. OSMesa reads GLP_OSMESA_LIBRARY (osmesa_context.cpp),
// the EGL entry points read GLP_EGL_LIBRARY (egl_dispatch.hpp), glvnd reads
// __EGL_VENDOR_LIBRARY_FILENAMES, the GLES 1.1 context GLP_GLES1_LIBRARY (gles1_context.hpp). Every GL entry point then comes from that library's
// OSMesaGetProcAddress or eglGetProcAddress (gl_api.hpp).
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>
#include "core/backend.hpp"

namespace glp::gl {

struct Implementation {
  enum class Kind { Osmesa, Egl, EglVendor, EglGles1 };
  std::string name;  // [a-z0-9_-]+: the evaluators' id suffix "@name"
  Kind kind = Kind::Osmesa;
  std::string path;  // as given
  /// "osmesa", "egl", "egl-vendor", "egl-gles1".
  std::string kindName() const;
  /// What its rendering child gets, set after the evaluator's own environment:
  /// GLP_OSMESA_LIBRARY=path, GLP_EGL_LIBRARY=path or __EGL_VENDOR_LIBRARY_FILENAMES=path;
  /// egl-gles1: GLP_EGL_LIBRARY=path and GLP_GLES1_LIBRARY=gles1Library() ("" unsets it).
  std::vector<std::pair<std::string, std::string>> childEnvironment() const;
  /// For descriptions: "libOSMesa /path (implementation NAME)", ...
  std::string describe() const;
  /// egl-gles1: the GLES 1.1 library beside the libEGL, the first of libGLESv1_CM.so.1 and
  /// libGLESv1_CM.so in the directory of `path` (then in that of its real path) that
  /// exists; "" when there is none (then only the libEGL's eglGetProcAddress is asked).
  std::string gles1Library() const;
};

/// One --implementation argument, NAME=KIND:PATH. Throws InputError("--implementation",
/// arg, reason) for a missing '=' or ':', an unknown KIND, an empty NAME or PATH, a NAME
/// with characters outside [a-z0-9_-]; InputError(PATH, "", ...) for a path that does
/// not exist.
Implementation parseImplementation(const std::string& arg);

/// The evaluators a set of --implementation arguments adds, for the evaluator grammar
/// (selection.hpp selectEvaluators). An item naming one holds '@': an id or a glob,
/// "ff-osmesa-llvmpipe@again", "*@again", "glsl-*@*"; as for the system evaluators, the
/// 8-bit read-back ones ("ff-osmesa-llvmpipe-rgba8@again") match only an item that
/// names "rgba8".
class ImplementationEvaluators {
 public:
  /// Parses every argument (parseImplementation); also throws InputError for a NAME
  /// given twice. Making evaluators of an implementation turns off the parent's preload
  /// of the system libOSMesa (setOsmesaPreload), so that no child inherits a mapping of
  /// another libOSMesa and its dependencies.
  explicit ImplementationEvaluators(const std::vector<std::string>& args);
  bool empty() const { return impls_.empty(); }
  const std::vector<Implementation>& implementations() const { return impls_; }
  /// True for an item of the grammar that names an implementation's evaluator.
  static bool names(const std::string& item);
  /// The evaluators `item` matches (each once over the calls), and marks their
  /// implementations as named. An id matches any evaluator of the implementation; a glob
  /// (an item holding '*', '?' or '[') only those of its renderer (rendererIsMesaSoftware).
  /// Throws InputError("--backends", item, ...) when it matches none, naming the
  /// implementations and their ids.
  std::vector<std::unique_ptr<Backend>> take(const std::string& item);
  /// The float evaluators of its renderer (rendererIsMesaSoftware) of each implementation
  /// that no take() named.
  std::vector<std::unique_ptr<Backend>> unnamed();
  /// Whether implementation `i` renders with one of Mesa's software drivers: a child asks
  /// its library for a context with GALLIUM_DRIVER=llvmpipe (once, cached) and reads
  /// GL_RENDERER. True when that names llvmpipe or softpipe, or when no context can be made
  /// (its driver-pinned evaluators then say why, as skips); false for any other renderer (a
  /// GPU vendor's): its evaluators are then the driver-free ones. osmesa: always true. The
  /// answer is kept for the process, by kind and path.
  bool rendererIsMesaSoftware(size_t i);
  /// The 8-bit read-back evaluators of each implementation's renderer (for listings).
  std::vector<std::unique_ptr<Backend>> rgba8Backends();
  /// Every id of every implementation (the 8-bit ones with `rgba8`).
  std::vector<std::string> ids(bool rgba8) const;

 private:
  std::vector<Implementation> impls_;
  std::vector<bool> named_;
  std::vector<std::string> taken_;  // ids already handed out
};

/// Which evaluators of an implementation: those pinned to Mesa's llvmpipe or softpipe, those
/// that take the library's own renderer (no driver in the id), or both.
enum class RendererSet { MesaSoftware, Own, Both };

/// The evaluators of one implementation. Pinned to a Mesa driver: osmesa:
/// ff-osmesa-{llvmpipe,softpipe}@NAME; egl, egl-vendor: ff-egl-{llvmpipe,softpipe}@NAME and
/// glsl-{vertex,fragment}-{llvmpipe,softpipe}@NAME; egl-gles1: ff-gles1-{llvmpipe,softpipe}@NAME
/// and ff-gles1-fixed-{llvmpipe,softpipe}@NAME. On the library's own renderer: egl,
/// egl-vendor: ff-egl@NAME, glsl-vertex@NAME, glsl-fragment@NAME; egl-gles1: ff-gles1@NAME,
/// ff-gles1-fixed@NAME; osmesa: none. With `rgba8` instead the 8-bit desktop fixed-function
/// ones (…-rgba8@NAME, ff-egl-rgba8@NAME; none for egl-gles1, 8-bit already). Empty where
/// this build lacks the platform (OSMesa or EGL).
std::vector<std::unique_ptr<Backend>> implementationBackends(const Implementation& impl, bool rgba8,
                                                             RendererSet set = RendererSet::Both);

/// Whether preloadOsmesa (common_context.hpp) opens the system libOSMesa in this
/// process; on by default, off once evaluators of an implementation exist.
void setOsmesaPreload(bool on);
bool osmesaPreloadEnabled();

}  // namespace glp::gl
