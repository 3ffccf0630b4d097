#include "core/provenance.hpp"

#include <unistd.h>

#include <ctime>

#include "core/shell_word.hpp"

#ifndef GLP_TOOL_VERSION
#define GLP_TOOL_VERSION "unknown"
#endif

namespace glp {
namespace {
std::string& storedCommandLine() {
  static std::string line;
  return line;
}
}  // namespace

std::string toolVersion() { return GLP_TOOL_VERSION; }

const std::string& commandLine() { return storedCommandLine(); }

void setCommandLine(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) line += (i ? " " : "") + shellWord(argv[i]);
  storedCommandLine() = line;
}

std::string utcTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

std::string mesaVersionOf(const std::string& gl_version) {
  const size_t at = gl_version.find("Mesa ");
  if (at == std::string::npos) return "";
  size_t end = at + 5;
  // "4.5 (Core Profile) Mesa 22.3.6, GLSL 4.50": the version ends at a space, ')' or ','.
  while (end < gl_version.size() && gl_version[end] != ' ' && gl_version[end] != ')' && gl_version[end] != ',') ++end;
  return gl_version.substr(at + 5, end - at - 5);
}

}  // namespace glp
