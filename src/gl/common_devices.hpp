// EGL devices by name (EGL_EXT_device_enumeration), for `glparity devices` and the
// fixed-function evaluators on a chosen device ("ff-egl-device:<name>").
//
// A device is named by its DRM device file's base name ("renderD128", "card0"), or
// "software" for Mesa's software device (EGL_MESA_device_software), or "device<i>";
// a name taken twice gets "-<i>" appended. The index (as listEglDevices() numbers
// them) is accepted as a name too.
#pragma once
#include <string>
#include <vector>

namespace glp::gl {

struct EglDeviceInfo {
  std::string name;
  int index = 0;
  std::string drm_file;    // "" when the device has none
  std::string extensions;  // the device's EGL extensions
};

/// Every EGL device. Initializes EGL in the calling process: call it in a child
/// (runIsolatedText) when this process will make contexts later.
std::vector<EglDeviceInfo> eglDeviceList();

/// The EglOptions::device string (the index) of the device named `name`. Throws
/// BackendUnavailable listing the names when there is none. Initializes EGL.
std::string eglDeviceSelector(const std::string& name);

}  // namespace glp::gl
