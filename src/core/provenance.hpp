// Where a machine-readable output came from: the tool's version, the output's schema
// version, when and on which host it was made, and the command line that made it.
#pragma once
#include <string>

namespace glp {

/// "0.1.0" and, when the build was configured in a git checkout, its `git describe`
/// ("0.1.0+g1b79438", "0.1.0+g1b79438-dirty").
std::string toolVersion();

/// The command line of this process as a POSIX shell would re-run it; set once by the
/// executable (setCommandLine), "" before.
const std::string& commandLine();
void setCommandLine(int argc, const char* const* argv);

/// The current UTC time as ISO 8601 ("2026-12-18T15:31:26Z").
std::string utcTimestamp();

/// The Mesa version in a GL_VERSION string ("4.5 (Compatibility Profile) Mesa 22.3.6" ->
/// "22.3.6"); "" when the string names no Mesa.
std::string mesaVersionOf(const std::string& gl_version);

/// The host name ("" when it cannot be read).
std::string hostName();

}  // namespace glp
